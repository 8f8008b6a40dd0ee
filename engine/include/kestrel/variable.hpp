// Variables beyond the navigation state: a range bias, a mounting rotation, a
// lever arm, a clock offset. Declared under `variables:` in the pipeline (or
// by the engine for a plugin), estimated with the trajectory, and used by the
// residuals that name them (VariableResidual).
#pragma once

#include <string>
#include <vector>

#include "kestrel/params.hpp"
#include "kestrel/state_residual.hpp"

namespace kestrel {

enum class VariableKind {
  kVector,    ///< R^n, n = dim (1..3); values as they are
  kRotation,  ///< SO(3) as a unit quaternion (x y z w); tangent: the right perturbation, 3
};

/// "vector" or "rotation".
const char* VariableKindName(VariableKind kind);

/// A variable as a plugin sees it.
struct VariableInfo {
  std::string name;  ///< its key under variables:
  int id = -1;       ///< what VariableResidual::VariableIds() lists
  VariableKind kind = VariableKind::kVector;
  int dim = 0;       ///< tangent dimension: n for a vector, 3 for a rotation
  bool fixed = false;  ///< held at its initial value
};

/// A variable that a plugin declares for itself (FactorSetup::DeclareVariable),
/// e.g. an altimeter's unknown reference height: the user sets no `variables:`
/// entry, and the outputs name it "<instance>.<name>".
struct VariableRequest {
  std::string name;  ///< within the instance: lower case, digits and '_', e.g. "reference_height"
  VariableKind kind = VariableKind::kVector;
  int dim = 1;                     ///< a vector's dimension, 1..3 (a rotation: ignored, 3)
  std::vector<double> initial;     ///< ambient values (a rotation's quaternion x y z w); empty: zeros / identity
  std::vector<double> prior_sigma;  ///< a prior around `initial`, one sigma per tangent axis (a rotation's in rad); empty: none
};

/// Looks up the variable that the string parameter `key` of `params` names, and
/// checks its kind and dimension (dim 0: any). A name that is not declared, or a
/// variable of another kind or dimension, is a ConfigError at the key (with the
/// declared variables, and a did-you-mean).
const VariableInfo& FindVariable(const Params& params, const std::string& key, const std::vector<VariableInfo>& declared,
                                 VariableKind kind, int dim);

/// A residual on states and variables. Implement Evaluate below; the engine
/// never calls the states-only StateResidual::Evaluate of such a residual.
class VariableResidual : public StateResidual {
 public:
  explicit VariableResidual(std::vector<int> variable_ids) : variable_ids_(std::move(variable_ids)) {}

  const std::vector<int>& VariableIds() const final { return variable_ids_; }

  /// As StateResidual::Evaluate, with the variables: variables[k] points to the
  /// values of VariableIds()[k] (a vector's dim values; a rotation's quaternion
  /// x y z w). variable_jacobians is nullptr when no Jacobian is wanted;
  /// otherwise variable_jacobians[k] is nullptr or a row-major Dimension() x dim
  /// matrix to fill with d r / d (tangent of variable k): the values for a
  /// vector, the right perturbation q * Exp(d) for a rotation.
  virtual bool Evaluate(const NavState* const* states, const double* const* variables, double* residual,
                        double* const* jacobians, double* const* variable_jacobians) const = 0;

  bool Evaluate(const NavState* const* states, double* residual, double* const* jacobians) const final {
    (void)states, (void)residual, (void)jacobians;
    return false;  // not called: the engine passes the variables
  }

 private:
  std::vector<int> variable_ids_;
};

}  // namespace kestrel
