#include "preintegration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "kestrel/so3.hpp"

namespace kestrel::imu {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using so3::Skew;

bool PositiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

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

Preintegration::Preintegration(const ImuNoise& noise, const Vector3d& ba_bar,
                               const Vector3d& bg_bar)
    : noise_(noise), ba_bar_(ba_bar), bg_bar_(bg_bar) {}

void Preintegration::Integrate(const Vector3d& a_m, const Vector3d& w_m, double dt) {
  if (dt == 0.0) return;
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    std::fprintf(stderr, "%s:%d: Preintegration::Integrate: dt must be finite and >= 0, got %g\n",
                 __FILE__, __LINE__, dt);
    std::abort();
  }
  const Vector3d a = a_m - ba_bar_;
  const Vector3d w = w_m - bg_bar_;
  const Vector3d phi = w * dt;
  const Matrix3d dR = so3::Exp(phi);
  const Matrix3d Jr = so3::RightJacobian(phi);
  const Matrix3d a_x = Skew(a);
  const double dt2 = dt * dt;

  // ---- Covariance, with the values before this sample (docs/math.md) ----
  //   A = [ dR^T 0 0 ; Mv I 0 ; Mp I*dt I ],  Mv = -dRij[a]x dt,  Mp = 0.5*dt*Mv.
  // Sigma' = A Sigma A^T + B_g Qg B_g^T + C_a Qa C_a^T, evaluated blockwise
  // (A is sparse; the dense product costs three times as much).
  {
    const Matrix3d Ar = dR.transpose();
    const Matrix3d Mv = -dR_ * a_x * dt;
    const Matrix3d Mp = 0.5 * dt * Mv;
    const Matrix9d& S = covariance_;
    Matrix9d T;  // A * Sigma
    T.topRows<3>() = Ar * S.topRows<3>();
    T.middleRows<3>(3) = Mv * S.topRows<3>() + S.middleRows<3>(3);
    T.bottomRows<3>() = Mp * S.topRows<3>() + dt * S.middleRows<3>(3) + S.bottomRows<3>();
    Matrix9d N;  // T * A^T
    N.leftCols<3>() = T.leftCols<3>() * Ar.transpose();
    N.middleCols<3>(3) = T.leftCols<3>() * Mv.transpose() + T.middleCols<3>(3);
    N.rightCols<3>() =
        T.leftCols<3>() * Mp.transpose() + dt * T.middleCols<3>(3) + T.rightCols<3>();
    // B_g = [Jr dt; 0; 0], Qg = sigma_g^2/dt I  ->  sigma_g^2 dt Jr Jr^T.
    const double qg = noise_.gyro_noise_density * noise_.gyro_noise_density;
    N.topLeftCorner<3, 3>() += (qg * dt) * Jr * Jr.transpose();
    // C_a = [0; dRij dt; 0.5 dRij dt^2], Qa = sigma_a^2/dt I; dRij dRij^T = I.
    const double qa = noise_.accel_noise_density * noise_.accel_noise_density;
    N.block<3, 3>(3, 3).diagonal().array() += qa * dt;
    N.block<3, 3>(3, 6).diagonal().array() += 0.5 * qa * dt2;
    N.block<3, 3>(6, 3).diagonal().array() += 0.5 * qa * dt2;
    N.block<3, 3>(6, 6).diagonal().array() += 0.25 * qa * dt2 * dt;
    covariance_ = 0.5 * (N + N.transpose());  // keep it exactly symmetric
  }

  // ---- Deltas and bias Jacobians, in docs/math.md's order ----
  const Vector3d dRa = dR_ * a;
  const Matrix3d dRax_JRbg = dR_ * a_x * J_R_bg_;
  dP_ += dV_ * dt + 0.5 * dRa * dt2;
  dV_ += dRa * dt;
  J_p_ba_ += J_v_ba_ * dt - 0.5 * dR_ * dt2;
  J_p_bg_ += J_v_bg_ * dt - 0.5 * dRax_JRbg * dt2;
  J_v_ba_ += -dR_ * dt;
  J_v_bg_ += -dRax_JRbg * dt;
  J_R_bg_ = dR.transpose() * J_R_bg_ - Jr * dt;
  dR_ = dR_ * dR;
  dt_total_ += dt;
}

Matrix3d Preintegration::CorrectedDeltaR(const Vector3d& bg) const {
  return dR_ * so3::Exp(J_R_bg_ * (bg - bg_bar_));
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
  const Vector3d phi_c = J_R_bg_ * dbg;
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
    J.block<3, 3>(kPhi, kBg) = so3::RightJacobian(phi_c) * J_R_bg_;
    // R_i Exp(d) u ~ R_i u - R_i [u]x d.
    J.block<3, 3>(kP, kPhi) = -R_i * Skew(u_p);
    J.block<3, 3>(kP, kP).setIdentity();
    J.block<3, 3>(kP, kV) = Matrix3d::Identity() * dt;
    J.block<3, 3>(kP, kBa) = R_i * J_p_ba_;
    J.block<3, 3>(kP, kBg) = R_i * J_p_bg_;
    J.block<3, 3>(kV, kPhi) = -R_i * Skew(u_v);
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
