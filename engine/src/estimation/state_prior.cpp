#include "estimation/state_prior.hpp"

#include "kestrel/so3.hpp"

namespace kestrel {

StatePrior::StatePrior(const NavState& x0, const NavState::Tangent& sigmas)
    : x0_(x0), sigmas_(sigmas) {
  for (int i = 0; i < NavState::kTangentDim; ++i)
    if (sigmas[i] > 0) rows_.push_back(i);
}

bool StatePrior::Evaluate(const NavState* const* states, double* residual,
                          double* const* jacobians) const {
  const NavState& x = *states[0];
  const NavState::Tangent d = x.Minus(x0_);
  for (std::size_t r = 0; r < rows_.size(); ++r) residual[r] = d[rows_[r]] / sigmas_[rows_[r]];
  if (jacobians && jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, NavState::kTangentDim, Eigen::RowMajor>> J(
        jacobians[0], rows_.size(), NavState::kTangentDim);
    J.setZero();
    // d Log(R0^T R Exp(e)) / de = JrInv(Log(R0^T R)); the rest is identity.
    const Eigen::Matrix3d Jphi = so3::RightJacobianInverse(d.segment<3>(NavState::kPhi));
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const int c = rows_[r];
      if (c < 3) J.row(r).segment<3>(0) = Jphi.row(c) / sigmas_[c];
      else J(r, c) = 1.0 / sigmas_[c];
    }
  }
  return true;
}

}  // namespace kestrel
