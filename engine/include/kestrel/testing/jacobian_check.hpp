// Numeric-differentiation checks for plugin authors (and every Kestrel plugin).
//
//   kestrel::testing::JacobianCheck check = kestrel::testing::CheckJacobians(residual, {x0});
//   EXPECT_TRUE(check.ok) << check.report;
//
// Central differences on NavState's tangent space ([+] as NavState::Plus).
#pragma once

#include <string>
#include <vector>

#include "kestrel/motion_model.hpp"
#include "kestrel/nav_state.hpp"
#include "kestrel/state_residual.hpp"
#include "kestrel/variable.hpp"

namespace kestrel::testing {

struct JacobianCheck {
  bool ok = false;
  /// max over the Jacobian's elements of |analytic - numeric| / max(1, max|numeric|),
  /// i.e. the error relative to the matrix's scale (whichever state is worst).
  double max_relative_error = 0.0;
  std::string report;  ///< which state and element is worst, with both matrices when not ok
};

/// Checks every Jacobian of `residual` at `states` (one NavState per state of
/// the residual) against central differences with step `step`.
JacobianCheck CheckJacobians(const StateResidual& residual, const std::vector<NavState>& states,
                             double tolerance = 1e-6, double step = 1e-6);

/// A variable's value for CheckJacobians: a vector's values, or a rotation's
/// unit quaternion x y z w.
struct TestVariable {
  VariableKind kind = VariableKind::kVector;
  std::vector<double> value;
};

/// The same for a residual on states and variables (VariableResidual): its state
/// Jacobians, and each variable's against central differences on the variable's
/// tangent space (a vector's values; a rotation's right perturbation q * Exp(d)).
JacobianCheck CheckJacobians(const VariableResidual& residual, const std::vector<NavState>& states,
                             const std::vector<TestVariable>& variables, double tolerance = 1e-6,
                             double step = 1e-6);

/// Checks a predictor's 15 x 15 Jacobian at x_a.
JacobianCheck CheckPredictorJacobian(const StatePredictor& predictor, const NavState& x_a,
                                     double tolerance = 1e-6, double step = 1e-6);

/// A random state (seeded, deterministic): rotation angles within +-1 rad,
/// position within +-3 m, |v| 1-2 m/s, ba within +-0.1 m/s^2, bg within +-0.01 rad/s.
NavState RandomState(unsigned seed);

}  // namespace kestrel::testing
