// Costs that give their Jacobians directly in the tangent space of each
// parameter block (q [+] d = q * Exp(d) for the quaternion blocks, x + d for
// the others), without the detour through the ambient Jacobians that
// ceres::CostFunction::Evaluate produces and a manifold's PlusJacobian undoes.
// The engine's own linearisation (estimation/marginalization.hpp) uses it when
// a cost has it; Ceres never sees it.
#pragma once

namespace kestrel {

class TangentCost {
 public:
  virtual ~TangentCost() = default;
  /// As ceres::CostFunction::Evaluate, except that jacobians[k] (nullptr: not
  /// wanted) receives the row-major num_residuals x tangent-size Jacobian of
  /// block k with respect to its tangent perturbation.
  virtual bool EvaluateTangent(double const* const* parameters, double* residuals,
                               double** jacobians) const = 0;
};

}  // namespace kestrel
