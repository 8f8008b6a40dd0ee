// IMU preintegration: the accumulator (after GTSAM's PreintegratedImuMeasurements),
// its noise parameters, and the zero-order-hold integration of timestamped samples.
//
// Reference: Forster, Carlone, Dellaert, Scaramuzza, "On-Manifold Preintegration
// for Real-Time Visual-Inertial Odometry", IEEE T-RO 2017; conventions and
// equations exactly as in docs/math.md ("Preintegration from state i to j",
// "A state at a measurement's own time").
//
// Frames: W world (gravity g_W), B body = IMU frame. Measurements are body-frame
// specific force a_m (m/s^2) and angular rate w_m (rad/s):
//   w_m = w_B + bg + n_g,   a_m = R_WB^T (a_W - g_W) + ba + n_a.
// The preintegrated deltas dR, dV, dP are gravity-free and expressed in the body
// frame of state i; gravity enters only in Predict and in the factor.
//
// Example:
//   ImuNoise noise;                       // defaults of the plugin schema
//   Preintegration pim(noise, ba_bar, bg_bar);
//   for (each sample k) pim.Integrate(a_m_k, w_m_k, dt_k);
//   NavState x_j;
//   pim.Predict(x_i, &x_j, nullptr);
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "kestrel/nav_state.hpp"
#include "kestrel/time.hpp"

namespace kestrel::imu {

using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Vector9d = Eigen::Matrix<double, 9, 1>;

/// Continuous-time IMU noise model and gravity.
struct ImuNoise {
  double accel_noise_density = 0.02;           ///< sigma_a, m/s^2/sqrt(Hz)
  double gyro_noise_density = 0.002;           ///< sigma_g, rad/s/sqrt(Hz)
  double accel_bias_rw = 1e-4;                 ///< sigma_ba, m/s^3/sqrt(Hz) (= m/s^2/sqrt(s))
  double gyro_bias_rw = 1e-5;                  ///< sigma_bg, rad/s^2/sqrt(Hz) (= rad/s/sqrt(s))
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};  ///< g_W, m/s^2, world frame

  /// False (with a message naming the field) when a density is not finite and
  /// > 0 or gravity is not finite.
  bool IsValid(std::string* error) const;
};

/// One IMU sample: body-frame specific force and angular rate at `stamp`.
struct ImuSample {
  Time stamp = 0;                                 ///< ns
  Eigen::Vector3d a_m = Eigen::Vector3d::Zero();  ///< m/s^2, body frame
  Eigen::Vector3d w_m = Eigen::Vector3d::Zero();  ///< rad/s, body frame
};

/// Preintegrated IMU measurements between two times, with the biases held at
/// the linearisation point (ba_bar, bg_bar), their first-order Jacobians, and
/// the covariance of the 9-vector (dphi, dv, dp) due to sensor white noise.
///
/// Deltas and Jacobians (all in the body frame of the start state i):
///   dR (SO(3)), dV (m/s), dP (m),
///   J_R_bg = d dphi/d bg (s),   J_v_ba = d dV/d ba (s),  J_v_bg = d dV/d bg (m/rad),
///   J_p_ba = d dP/d ba (s^2),   J_p_bg = d dP/d bg (m s/rad),
/// so that at biases (ba, bg) = (ba_bar + dba, bg_bar + dbg), to first order,
///   dR(bg) = dR * Exp(J_R_bg*dbg), dV(b) = dV + J_v_ba*dba + J_v_bg*dbg,
///   dP(b) = dP + J_p_ba*dba + J_p_bg*dbg.
/// Covariance() orders its 9 rows as [dphi (0..2) | dv (3..5) | dp (6..8)], with
/// dphi a right perturbation of dR (dR_noisy = dR * Exp(dphi)).
///
/// A value type: copy it to keep a snapshot; assign a fresh one to
/// re-preintegrate in place (factors sharing it through a shared_ptr see it).
class Preintegration {
 public:
  /// Starts an empty integration (dR = I, dV = dP = 0, dt_total = 0) at the bias
  /// linearisation point ba_bar (m/s^2), bg_bar (rad/s).
  Preintegration(const ImuNoise& noise, const Eigen::Vector3d& ba_bar,
                 const Eigen::Vector3d& bg_bar);

  /// Adds one sample held over dt seconds, exactly in the update order and with
  /// the covariance propagation of docs/math.md. dt == 0 does nothing; dt must not be
  /// negative or non-finite (programmer error: aborts).
  void Integrate(const Eigen::Vector3d& a_m, const Eigen::Vector3d& w_m, double dt);

  const Eigen::Matrix3d& dR() const { return dR_; }
  const Eigen::Vector3d& dV() const { return dV_; }
  const Eigen::Vector3d& dP() const { return dP_; }
  /// d dphi/d bg (computed: stored premultiplied by dR, see below).
  Eigen::Matrix3d J_R_bg() const;
  const Eigen::Matrix3d& J_v_ba() const { return J_v_ba_; }
  const Eigen::Matrix3d& J_v_bg() const { return J_v_bg_; }
  const Eigen::Matrix3d& J_p_ba() const { return J_p_ba_; }
  const Eigen::Matrix3d& J_p_bg() const { return J_p_bg_; }
  /// Covariance of (dphi, dv, dp); zero before the first sample. Computed from
  /// the stored start-frame covariance (a few 3x3 products): call it once.
  Matrix9d Covariance() const;
  /// Sum of the integrated dt, s.
  double dt_total() const { return dt_total_; }
  const Eigen::Vector3d& ba_bar() const { return ba_bar_; }
  const Eigen::Vector3d& bg_bar() const { return bg_bar_; }
  const ImuNoise& noise() const { return noise_; }
  /// Identifies what has been integrated: a number drawn from one process-wide
  /// counter when the accumulator is constructed and again at every integrated
  /// sample. A copy or an assignment takes the source's, so equal revisions mean
  /// equal contents; a re-preintegration (a new accumulator assigned in place),
  /// one more sample, or two copies that go on integrating different samples
  /// all get numbers never seen before. The IMU factor keys its whitening cache
  /// by it.
  std::uint64_t revision() const { return revision_; }

  /// dR * Exp(J_R_bg * (bg - bg_bar)): the bias-corrected rotation delta.
  Eigen::Matrix3d CorrectedDeltaR(const Eigen::Vector3d& bg) const;
  /// dV + J_v_ba*(ba - ba_bar) + J_v_bg*(bg - bg_bar).
  Eigen::Vector3d CorrectedDeltaV(const Eigen::Vector3d& ba, const Eigen::Vector3d& bg) const;
  /// dP + J_p_ba*(ba - ba_bar) + J_p_bg*(bg - bg_bar).
  Eigen::Vector3d CorrectedDeltaP(const Eigen::Vector3d& ba, const Eigen::Vector3d& bg) const;

  /// The state at the end of the integration from state x_i at its start
  /// (docs/math.md "A state at a measurement's own time", dt = dt_total()):
  ///   R_j = R_i * dR * Exp(J_R_bg*dbg)
  ///   v_j = v_i + g_W*dt + R_i*(dV + J_v_ba*dba + J_v_bg*dbg)
  ///   p_j = p_i + v_i*dt + 0.5*g_W*dt^2 + R_i*(dP + J_p_ba*dba + J_p_bg*dbg)
  ///   ba_j = ba_i, bg_j = bg_i
  /// with dba = ba_i - ba_bar, dbg = bg_i - bg_bar.
  /// J_j_i (nullptr: not wanted) receives the row-major 15 x 15
  /// d(tangent of x_j) / d(tangent of x_i) in NavState's tangent order.
  /// Returns false (x_j unspecified) when the result is not finite. Never throws.
  bool Predict(const NavState& x_i, NavState* x_j, double* J_j_i) const;

 private:
  ImuNoise noise_;
  std::uint64_t revision_;  ///< revision(): drawn anew at construction and at each integrated sample
  Eigen::Vector3d ba_bar_, bg_bar_;
  Eigen::Matrix3d dR_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d dV_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dP_ = Eigen::Vector3d::Zero();
  // Stored in the "start frame": the rotation error theta = dR * dphi (a left
  // perturbation, dR_noisy = Exp(theta) * dR) instead of docs/math.md's right
  // perturbation dphi. The two are the same quantity in other coordinates, and
  // in these the transition's rotation rows are the identity and its other
  // rotation blocks cross products, which is what makes Integrate cheap
  // (docs/performance.md, section 1). J_theta_bg = dR * J_R_bg; C_** are
  // the covariance of (theta, dv, dp), kept as its six distinct 3x3 blocks.
  Eigen::Matrix3d J_theta_bg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d J_v_ba_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d J_v_bg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d J_p_ba_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d J_p_bg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d C_RR_ = Eigen::Matrix3d::Zero(), C_RV_ = Eigen::Matrix3d::Zero(),
                  C_RP_ = Eigen::Matrix3d::Zero(), C_VV_ = Eigen::Matrix3d::Zero(),
                  C_VP_ = Eigen::Matrix3d::Zero(), C_PP_ = Eigen::Matrix3d::Zero();
  double dt_total_ = 0.0;
};

/// How IntegrateSamples treats an interval that starts before the first sample.
enum class BeforeFirstSample {
  kFail,       ///< no sample at or before t_a: nothing is integrated, returns false
  kHoldFirst,  ///< the first sample is also held over [t_a, its stamp)
};

/// Integrates `samples` (strictly increasing stamps) over [t_a, t_b] into `pim`
/// with zero-order hold: sample k is held over [t_k, t_{k+1}), the last one up
/// to t_b. The sample active at t_a is the last with stamp <= t_a; samples
/// straddling t_a or t_b are split, so exactly t_b - t_a seconds are
/// integrated (one Integrate call per piece, in order). t_a == t_b integrates
/// nothing. Returns false, leaving `pim` untouched, when t_b < t_a, when
/// `samples` is empty, or when no sample is at or before t_a and `before` is kFail.
bool IntegrateSamples(const std::vector<ImuSample>& samples, Time t_a, Time t_b,
                      Preintegration* pim, BeforeFirstSample before = BeforeFirstSample::kFail);

}  // namespace kestrel::imu
