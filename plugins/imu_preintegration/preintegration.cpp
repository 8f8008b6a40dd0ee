#include "preintegration.hpp"

#include <atomic>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "kestrel/so3.hpp"

namespace kestrel::imu {
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

bool PositiveFinite(double v) { return std::isfinite(v) && v > 0.0; }


// (sin t)/t, (1 - cos t)/t^2 and (t - sin t)/t^3 of t = |phi|, from one sincos;
// series below 1e-2 rad where the closed forms cancel (the series' first
// neglected terms are below 1e-16 there).
struct RodriguesCoefficients {
  double a, b, c;
  explicit RodriguesCoefficients(double t2) {
    if (t2 < 1e-4) {
      // Multiplications by the reciprocals (divisions cost ten times as much).
      a = 1.0 - t2 * (1.0 / 6.0) * (1.0 - t2 * (1.0 / 20.0));
      b = 0.5 - t2 * (1.0 / 24.0) * (1.0 - t2 * (1.0 / 30.0));
      c = 1.0 / 6.0 - t2 * (1.0 / 120.0) * (1.0 - t2 * (1.0 / 42.0));
    } else {
      const double t = std::sqrt(t2);
      const double s = std::sin(t), co = std::cos(t);
      a = s / t;
      b = (1.0 - co) / t2;
      c = (t - s) / (t2 * t);
    }
  }
};

// [s]x B (18 multiplications instead of 27).
inline Matrix3d SkewTimes(const Vector3d& s, const Matrix3d& B) {
  Matrix3d out;
  out.row(0) = s.y() * B.row(2) - s.z() * B.row(1);
  out.row(1) = s.z() * B.row(0) - s.x() * B.row(2);
  out.row(2) = s.x() * B.row(1) - s.y() * B.row(0);
  return out;
}

// B [s]x.
inline Matrix3d TimesSkew(const Matrix3d& B, const Vector3d& s) {
  Matrix3d out;
  out.col(0) = s.z() * B.col(1) - s.y() * B.col(2);
  out.col(1) = s.x() * B.col(2) - s.z() * B.col(0);
  out.col(2) = s.y() * B.col(0) - s.x() * B.col(1);
  return out;
}

// Averages the off-diagonal pairs: exactly symmetric.
inline void Symmetrize(Matrix3d* B) {
  Matrix3d& m = *B;
  m(0, 1) = m(1, 0) = 0.5 * (m(0, 1) + m(1, 0));
  m(0, 2) = m(2, 0) = 0.5 * (m(0, 2) + m(2, 0));
  m(1, 2) = m(2, 1) = 0.5 * (m(1, 2) + m(2, 1));
}

}  // namespace

bool ImuNoise::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = std::string(what) + " must be finite and > 0";
    return false;
  };
  if (!PositiveFinite(accel_noise_density)) return fail("accel_noise_density");
  if (!PositiveFinite(gyro_noise_density)) return fail("gyro_noise_density");
  if (!PositiveFinite(accel_bias_rw)) return fail("accel_bias_rw");
  if (!PositiveFinite(gyro_bias_rw)) return fail("gyro_bias_rw");
  if (!gravity_W.allFinite()) {
    if (error) *error = "gravity_W must be finite";
    return false;
  }
  return true;
}

namespace {
std::uint64_t NextRevision() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

Preintegration::Preintegration(const ImuNoise& noise, const Vector3d& ba_bar,
                               const Vector3d& bg_bar)
    : noise_(noise), revision_(NextRevision()), ba_bar_(ba_bar), bg_bar_(bg_bar) {}

void Preintegration::Integrate(const Vector3d& a_m, const Vector3d& w_m, double dt) {
  if (dt == 0.0) return;
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    std::fprintf(stderr, "%s:%d: Preintegration::Integrate: dt must be finite and >= 0, got %g\n",
                 __FILE__, __LINE__, dt);
    std::abort();
  }
  revision_ = NextRevision();
  // The update of docs/math.md, carried in the "start frame" form described in
  // preintegration.hpp: the rotation error and J_R_bg are kept premultiplied by
  // dR (theta = dR dphi), which makes the rotation rows of the transition the
  // identity and every other rotation-dependent block a cross product with
  // s = dR a. Covariance() and J_R_bg() map back to docs/math.md's right form.
  const Vector3d a = a_m - ba_bar_;
  const Vector3d phi = (w_m - bg_bar_) * dt;
  const RodriguesCoefficients k(phi.squaredNorm());
  // Exp(phi) = I + a S + b S^2 and Jl(phi) = Exp(phi) Jr(phi) = I + b S + c S^2,
  // S = [phi]x; premultiplied by dR through P1 = dR S, P2 = dR S^2.
  const Matrix3d P1 = TimesSkew(dR_, phi);
  const Matrix3d P2 = TimesSkew(P1, phi);
  const Matrix3d dR_next = dR_ + k.a * P1 + k.b * P2;
  const Matrix3d G = dR_ + k.b * P1 + k.c * P2;  // dR Jl(phi) = dR_next Jr(phi)
  const Vector3d s = dR_ * a;
  const double dt2 = dt * dt;

  // ---- Covariance of (theta, dv, dp), with the values before this sample ----
  // A = [ I 0 0 ; M I 0 ; 0.5 dt M, dt I, I ],  M = -dt [s]x  (= -dR [a]x dR^T dt),
  // Sigma' = A Sigma A^T + qg dt G G^T (theta rows) + the accelerometer terms.
  {
    const Vector3d m = -dt * s;  // M B = SkewTimes(m, B)
    const Matrix3d W = SkewTimes(m, C_RR_).transpose();  // S_RR M^T (S_RR symmetric)
    const Matrix3d MW = SkewTimes(m, W);                  // M S_RR M^T
    const Matrix3d Z = SkewTimes(m, C_RV_);               // M S_RV
    const Matrix3d MS_RP = SkewTimes(m, C_RP_);
    const Matrix3d X = W + C_RV_;
    const Matrix3d Y = (0.5 * dt) * W + dt * C_RV_ + C_RP_;
    const Matrix3d MY = SkewTimes(m, Y);
    const double qg = noise_.gyro_noise_density * noise_.gyro_noise_density;
    const double qa = noise_.accel_noise_density * noise_.accel_noise_density;
    // Right-hand sides read the old blocks: P before V before R.
    C_PP_ += (0.5 * dt) * (MY.transpose() + MS_RP) + (0.5 * dt2) * Z + dt2 * C_VV_ +
             dt * (C_VP_ + C_VP_.transpose());
    C_PP_.diagonal().array() += 0.25 * qa * dt2 * dt;
    C_VP_ += (0.5 * dt) * (MW + Z.transpose()) + dt * (Z + C_VV_) + MS_RP;
    C_VP_.diagonal().array() += 0.5 * qa * dt2;
    C_VV_ += MW + Z + Z.transpose();
    C_VV_.diagonal().array() += qa * dt;
    C_RR_.noalias() += (qg * dt) * G * G.transpose();
    C_RV_ = X;
    C_RP_ = Y;
    // The diagonal blocks drift from symmetry by rounding only (1e-16 relative
    // per sample); Covariance() returns them exactly symmetric.
  }

  // ---- Deltas and bias Jacobians, in docs/math.md's order ----
  // dR [a]x J_R_bg = [s]x (dR J_R_bg) = [s]x J_theta_bg.
  const Matrix3d sx_J = SkewTimes(s, J_theta_bg_);
  dP_ += dV_ * dt + (0.5 * dt2) * s;
  dV_ += dt * s;
  J_p_ba_ += J_v_ba_ * dt - (0.5 * dt2) * dR_;
  J_p_bg_ += J_v_bg_ * dt - (0.5 * dt2) * sx_J;
  J_v_ba_ -= dt * dR_;
  J_v_bg_ -= dt * sx_J;
  // J_R_bg' = Exp(phi)^T J_R_bg - Jr(phi) dt, premultiplied by dR' = dR Exp(phi).
  J_theta_bg_ -= dt * G;
  dR_ = dR_next;
  dt_total_ += dt;
}

Matrix3d Preintegration::J_R_bg() const { return dR_.transpose() * J_theta_bg_; }

Matrix9d Preintegration::Covariance() const {
  // Sigma_right = T Sigma T^T with T = diag(dR^T, I, I) (dphi = dR^T theta).
  const Matrix3d Rt = dR_.transpose();
  Matrix3d RR = Rt * C_RR_ * dR_, VV = C_VV_, PP = C_PP_;
  Symmetrize(&RR);
  Symmetrize(&VV);
  Symmetrize(&PP);
  const Matrix3d RV = Rt * C_RV_, RP = Rt * C_RP_;
  Matrix9d out;
  out << RR, RV, RP,                         //
      RV.transpose(), VV, C_VP_,             //
      RP.transpose(), C_VP_.transpose(), PP;
  return out;
}

Matrix3d Preintegration::CorrectedDeltaR(const Vector3d& bg) const {
  return dR_ * so3::Exp(J_R_bg() * (bg - bg_bar_));
}

Vector3d Preintegration::CorrectedDeltaV(const Vector3d& ba, const Vector3d& bg) const {
  return dV_ + J_v_ba_ * (ba - ba_bar_) + J_v_bg_ * (bg - bg_bar_);
}

Vector3d Preintegration::CorrectedDeltaP(const Vector3d& ba, const Vector3d& bg) const {
  return dP_ + J_p_ba_ * (ba - ba_bar_) + J_p_bg_ * (bg - bg_bar_);
}

bool Preintegration::Predict(const NavState& x_i, NavState* x_j, double* J_j_i) const {
  const double dt = dt_total_;
  const Matrix3d R_i = x_i.R_WB();
  const Vector3d& g = noise_.gravity_W;
  const Vector3d dbg = x_i.bg - bg_bar_;
  const Matrix3d J_R_bg = this->J_R_bg();
  const Vector3d phi_c = J_R_bg * dbg;
  const Matrix3d Rc = dR_ * so3::Exp(phi_c);
  const Vector3d u_v = CorrectedDeltaV(x_i.ba, x_i.bg);
  const Vector3d u_p = CorrectedDeltaP(x_i.ba, x_i.bg);

  NavState out;
  out.q_WB = (x_i.q_WB * Eigen::Quaterniond(Rc)).normalized();
  out.v_W = x_i.v_W + g * dt + R_i * u_v;
  out.p_W = x_i.p_W + x_i.v_W * dt + 0.5 * g * dt * dt + R_i * u_p;
  out.ba = x_i.ba;
  out.bg = x_i.bg;
  if (!out.q_WB.coeffs().allFinite() || !out.p_W.allFinite() || !out.v_W.allFinite()) return false;
  *x_j = out;

  if (J_j_i) {
    constexpr int kPhi = NavState::kPhi, kP = NavState::kP, kV = NavState::kV, kBa = NavState::kBa,
                  kBg = NavState::kBg;
    Eigen::Map<NavState::Jacobian> J(J_j_i);
    J.setZero();
    // R_j = R_i Rc: R_i Exp(d) Rc = R_i Rc Exp(Rc^T d); bias: Exp(phi_c + J d) ~
    // Exp(phi_c) Exp(Jr(phi_c) J d).
    J.block<3, 3>(kPhi, kPhi) = Rc.transpose();
    J.block<3, 3>(kPhi, kBg) = so3::RightJacobian(phi_c) * J_R_bg;
    // R_i Exp(d) u ~ R_i u - R_i [u]x d.
    J.block<3, 3>(kP, kPhi) = -R_i * so3::Skew(u_p);
    J.block<3, 3>(kP, kP).setIdentity();
    J.block<3, 3>(kP, kV) = Matrix3d::Identity() * dt;
    J.block<3, 3>(kP, kBa) = R_i * J_p_ba_;
    J.block<3, 3>(kP, kBg) = R_i * J_p_bg_;
    J.block<3, 3>(kV, kPhi) = -R_i * so3::Skew(u_v);
    J.block<3, 3>(kV, kV).setIdentity();
    J.block<3, 3>(kV, kBa) = R_i * J_v_ba_;
    J.block<3, 3>(kV, kBg) = R_i * J_v_bg_;
    J.block<3, 3>(kBa, kBa).setIdentity();
    J.block<3, 3>(kBg, kBg).setIdentity();
  }
  return true;
}

bool IntegrateSamples(const std::vector<ImuSample>& samples, Time t_a, Time t_b,
                      Preintegration* pim, BeforeFirstSample before) {
  if (t_b < t_a || samples.empty()) return false;
  // First sample with stamp > t_a; the one before it is active at t_a.
  auto it = std::upper_bound(samples.begin(), samples.end(), t_a,
                             [](Time t, const ImuSample& s) { return t < s.stamp; });
  std::size_t k;
  if (it == samples.begin()) {
    if (before == BeforeFirstSample::kFail) return false;
    k = 0;  // hold the first sample backwards over [t_a, t_0)
  } else {
    k = static_cast<std::size_t>(it - samples.begin()) - 1;
  }
  Time t = t_a;
  while (t < t_b) {
    // Sample k is held until the next sample's stamp, the last one until t_b.
    const Time end = k + 1 < samples.size() ? std::min(t_b, samples[k + 1].stamp) : t_b;
    pim->Integrate(samples[k].a_m, samples[k].w_m, ToSeconds(end - t));
    t = end;
    ++k;
  }
  return true;
}

}  // namespace kestrel::imu
