// The IMU factor between two consecutive states of a body, and the bias
// random-walk factor (docs/math.md "IMU factor between i and j").
#pragma once

#include <Eigen/Core>
#include <memory>
#include <mutex>

#include "kestrel/nav_state.hpp"
#include "kestrel/state_residual.hpp"
#include "preintegration.hpp"

namespace kestrel::imu {

/// Preintegrated IMU factor on states (i, j) = (states[0], states[1]).
///
/// Residual (9), before whitening, with dt = pim.dt_total(), dba = ba_i - ba_bar,
/// dbg = bg_i - bg_bar:
///   r_R = Log( (dR*Exp(J_R_bg*dbg))^T * R_i^T * R_j )                       rows 0..2, rad
///   r_v = R_i^T*(v_j - v_i - g_W*dt) - (dV + J_v_ba*dba + J_v_bg*dbg)       rows 3..5, m/s
///   r_p = R_i^T*(p_j - p_i - v_i*dt - 0.5*g_W*dt^2) - (dP + J_p_ba*dba + J_p_bg*dbg)
///                                                                           rows 6..8, m
/// Whitened: r_w = L^-1 * r with L L^T = pim.Covariance() (lower Cholesky
/// factor), so |r_w|^2 = r^T Sigma^-1 r. The residual does not depend on the
/// biases of state j (the bias random walk is BiasRandomWalkFactor).
///
/// Degenerate covariance: an interval integrated in a single piece (both
/// states within one IMU sample period) has a singular Sigma, since docs/math.md's
/// discrete model draws one accelerometer noise for both dv and dp
/// (dp = dt/2 * dv). When some component's variance conditional on the
/// preceding ones is below 1e-9 of its marginal variance, the factor whitens
/// with Sigma + 1e-6 * diag(Sigma) instead, i.e. it treats that combination as
/// a very stiff but finite constraint.
///
/// Jacobians are 9 x 15 row-major per state, in NavState's tangent order
/// (dphi, dp, dv, dba, dbg), R = R_bar Exp(dphi), p, v additive in W.
///
/// The preintegration is shared, not copied: the motion model re-preintegrates
/// it in place at a new bias between solves (never during one), and the factor
/// whitens with the covariance it holds at evaluation time. Evaluate returns
/// false when the covariance is not positive definite (e.g. nothing was
/// integrated) or the result is not finite.
class ImuFactor final : public StateResidual {
 public:
  explicit ImuFactor(std::shared_ptr<const Preintegration> pim);

  int Dimension() const override { return 9; }
  int NumStates() const override { return 2; }
  bool Evaluate(const NavState* const* states, double* residual,
                double* const* jacobians) const override;

  /// The residual before whitening, (r_R, r_v, r_p) as above.
  Vector9d UnwhitenedResidual(const NavState& x_i, const NavState& x_j) const;

  const Preintegration& preintegration() const { return *pim_; }

 private:
  /// Unwhitened residual and, when J_i / J_j are not nullptr, its Jacobians.
  void Compute(const NavState& x_i, const NavState& x_j, Vector9d* r,
               Eigen::Matrix<double, 9, 15, Eigen::RowMajor>* J_i,
               Eigen::Matrix<double, 9, 15, Eigen::RowMajor>* J_j) const;

  /// L^-1 for the preintegration as it is now: from the cache when the
  /// preintegration's revision() is the one the cache was filled at (nothing
  /// integrated or re-preintegrated since), else factorised anew. False when
  /// the covariance cannot be factorised.
  bool Whitening(Matrix9d* L_inv) const;

  std::shared_ptr<const Preintegration> pim_;
  struct WhiteningCache {
    bool valid = false;
    std::uint64_t revision = 0;
    Matrix9d L_inv;
  };
  mutable std::mutex cache_mutex_;  ///< evaluations may run on several threads (Ceres num_threads)
  mutable WhiteningCache cache_;
};

/// Bias random walk between states (i, j) = (states[0], states[1]), dt seconds
/// apart (docs/math.md: b_j - b_i ~ N(0, sigma_b^2 dt I)). Residual (6):
///   rows 0..2: (ba_j - ba_i) / (sigma_ba * sqrt(dt))
///   rows 3..5: (bg_j - bg_i) / (sigma_bg * sqrt(dt))
/// sigma_ba in m/s^3/sqrt(Hz), sigma_bg in rad/s^2/sqrt(Hz); dt > 0 in s.
/// Jacobians 6 x 15 row-major per state (only the bias columns are non-zero).
class BiasRandomWalkFactor final : public StateResidual {
 public:
  BiasRandomWalkFactor(double dt, double sigma_ba, double sigma_bg);

  int Dimension() const override { return 6; }
  int NumStates() const override { return 2; }
  bool Evaluate(const NavState* const* states, double* residual,
                double* const* jacobians) const override;

 private:
  double inv_sigma_a_;  ///< 1 / (sigma_ba sqrt(dt)), s^2/m
  double inv_sigma_g_;  ///< 1 / (sigma_bg sqrt(dt)), s/rad
};

}  // namespace kestrel::imu
