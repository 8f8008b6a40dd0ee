#include "imu_factor.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "kestrel/so3.hpp"

namespace kestrel::imu {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using so3::Skew;
using Jacobian9 = Eigen::Matrix<double, 9, 15, Eigen::RowMajor>;
using Jacobian6 = Eigen::Matrix<double, 6, 15, Eigen::RowMajor>;

/// Relative jitter added to the diagonal of a degenerate covariance (see
/// ImuFactor in the header).
constexpr double kJitter = 1e-6;
/// A covariance is degenerate when some component's variance conditional on
/// the ones before it is below this fraction of its marginal variance.
constexpr double kDegenerate = 1e-9;

/// Lower Cholesky factor L of `Sigma` (L L^T = Sigma), regularised when
/// degenerate. Factorises the correlation matrix C = D^-1/2 Sigma D^-1/2
/// (D = diag(Sigma)), whose pivots L_C(i,i)^2 are the conditional-to-marginal
/// variance ratios independently of units, then L = D^1/2 L_C. False when
/// Sigma has a non-positive or non-finite diagonal or cannot be factorised.
bool Factorize(const Matrix9d& Sigma, Matrix9d* L) {
  const Vector9d d = Sigma.diagonal();
  if (!(d.minCoeff() > 0.0) || !Sigma.allFinite()) return false;
  const Vector9d s = d.cwiseSqrt();
  const Vector9d s_inv = s.cwiseInverse();
  Matrix9d C = s_inv.asDiagonal() * Sigma * s_inv.asDiagonal();
  Eigen::LLT<Matrix9d> llt(C);
  bool ok = llt.info() == Eigen::Success;
  for (int i = 0; i < 9 && ok; ++i) {
    const double pivot = llt.matrixLLT()(i, i);
    ok = pivot * pivot >= kDegenerate;
  }
  if (!ok) {
    C.diagonal().array() += kJitter;
    llt.compute(C);
    if (llt.info() != Eigen::Success) return false;
  }
  *L = s.asDiagonal() * Matrix9d(llt.matrixL());
  return L->allFinite();
}

}  // namespace

ImuFactor::ImuFactor(std::shared_ptr<const Preintegration> pim) : pim_(std::move(pim)) {
  if (!pim_) {
    std::fprintf(stderr, "%s:%d: ImuFactor: null preintegration\n", __FILE__, __LINE__);
    std::abort();
  }
}

void ImuFactor::Compute(const NavState& x_i, const NavState& x_j, Vector9d* r, Jacobian9* J_i,
                        Jacobian9* J_j) const {
  const Preintegration& pim = *pim_;
  const double dt = pim.dt_total();
  const Vector3d& g = pim.noise().gravity_W;
  const Matrix3d R_i = x_i.R_WB();
  const Matrix3d R_j = x_j.R_WB();
  const Vector3d dbg = x_i.bg - pim.bg_bar();
  const Matrix3d J_R_bg = pim.J_R_bg();
  const Vector3d phi_c = J_R_bg * dbg;
  const Matrix3d Rc = pim.dR() * so3::Exp(phi_c);
  const Matrix3d E = Rc.transpose() * R_i.transpose() * R_j;
  const Vector3d r_R = so3::Log(Eigen::Quaterniond(E));
  const Vector3d w_v = R_i.transpose() * (x_j.v_W - x_i.v_W - g * dt);
  const Vector3d w_p = R_i.transpose() * (x_j.p_W - x_i.p_W - x_i.v_W * dt - 0.5 * g * dt * dt);
  r->segment<3>(0) = r_R;
  r->segment<3>(3) = w_v - pim.CorrectedDeltaV(x_i.ba, x_i.bg);
  r->segment<3>(6) = w_p - pim.CorrectedDeltaP(x_i.ba, x_i.bg);

  if (!J_i && !J_j) return;
  constexpr int kPhi = NavState::kPhi, kP = NavState::kP, kV = NavState::kV, kBa = NavState::kBa,
                kBg = NavState::kBg;
  const Matrix3d Jinv = so3::RightJacobianInverse(r_R);
  const Matrix3d RiT = R_i.transpose();
  if (J_i) {
    Jacobian9& J = *J_i;
    J.setZero();
    // R_i Exp(d): E -> E Exp(-R_j^T R_i d).
    J.block<3, 3>(0, kPhi) = -Jinv * R_j.transpose() * R_i;
    // bg_i + d: Rc -> Rc Exp(Jr(phi_c) J_R_bg d), E -> E Exp(-E^T Jr(phi_c) J_R_bg d).
    J.block<3, 3>(0, kBg) = -Jinv * E.transpose() * so3::RightJacobian(phi_c) * J_R_bg;
    // (R_i Exp(d))^T w = R_i^T w + [R_i^T w]x d.
    J.block<3, 3>(3, kPhi) = Skew(w_v);
    J.block<3, 3>(3, kV) = -RiT;
    J.block<3, 3>(3, kBa) = -pim.J_v_ba();
    J.block<3, 3>(3, kBg) = -pim.J_v_bg();
    J.block<3, 3>(6, kPhi) = Skew(w_p);
    J.block<3, 3>(6, kP) = -RiT;
    J.block<3, 3>(6, kV) = -RiT * dt;
    J.block<3, 3>(6, kBa) = -pim.J_p_ba();
    J.block<3, 3>(6, kBg) = -pim.J_p_bg();
  }
  if (J_j) {
    Jacobian9& J = *J_j;
    J.setZero();
    J.block<3, 3>(0, kPhi) = Jinv;  // R_j Exp(d): E -> E Exp(d)
    J.block<3, 3>(3, kV) = RiT;
    J.block<3, 3>(6, kP) = RiT;
  }
}

Vector9d ImuFactor::UnwhitenedResidual(const NavState& x_i, const NavState& x_j) const {
  Vector9d r;
  Compute(x_i, x_j, &r, nullptr, nullptr);
  return r;
}

bool ImuFactor::Whitening(Matrix9d* L_inv) const {
  const Preintegration& pim = *pim_;
  std::lock_guard<std::mutex> lock(cache_mutex_);
  if (!cache_.valid || cache_.revision != pim.revision()) {
    Matrix9d L;
    cache_.valid = false;
    if (!Factorize(pim.Covariance(), &L)) return false;
    cache_.L_inv = L.triangularView<Eigen::Lower>().solve(Matrix9d::Identity());
    if (!cache_.L_inv.allFinite()) return false;
    cache_.revision = pim.revision();
    cache_.valid = true;
  }
  *L_inv = cache_.L_inv;
  return true;
}

bool ImuFactor::Evaluate(const NavState* const* states, double* residual,
                         double* const* jacobians) const {
  Matrix9d L_inv;  // lower triangular; as a dense matrix its fixed-size products unroll
  if (!Whitening(&L_inv)) return false;

  const bool want_i = jacobians && jacobians[0];
  const bool want_j = jacobians && jacobians[1];
  Vector9d r;
  Jacobian9 J_i, J_j;
  Compute(*states[0], *states[1], &r, want_i ? &J_i : nullptr, want_j ? &J_j : nullptr);

  Eigen::Map<Vector9d> out(residual);
  out.noalias() = L_inv * r;
  if (!out.allFinite()) return false;
  if (want_i) {
    Eigen::Map<Jacobian9> J(jacobians[0]);
    J.noalias() = L_inv.lazyProduct(J_i);
    if (!J.allFinite()) return false;
  }
  if (want_j) {
    Eigen::Map<Jacobian9> J(jacobians[1]);
    J.noalias() = L_inv.lazyProduct(J_j);
    if (!J.allFinite()) return false;
  }
  return true;
}

BiasRandomWalkFactor::BiasRandomWalkFactor(double dt, double sigma_ba, double sigma_bg) {
  if (!(dt > 0.0) || !(sigma_ba > 0.0) || !(sigma_bg > 0.0)) {
    std::fprintf(
        stderr,
        "%s:%d: BiasRandomWalkFactor: dt (%g s), sigma_ba (%g), sigma_bg (%g) must be > 0\n",
        __FILE__, __LINE__, dt, sigma_ba, sigma_bg);
    std::abort();
  }
  inv_sigma_a_ = 1.0 / (sigma_ba * std::sqrt(dt));
  inv_sigma_g_ = 1.0 / (sigma_bg * std::sqrt(dt));
}

bool BiasRandomWalkFactor::Evaluate(const NavState* const* states, double* residual,
                                    double* const* jacobians) const {
  const NavState& x_i = *states[0];
  const NavState& x_j = *states[1];
  Eigen::Map<Eigen::Matrix<double, 6, 1>> r(residual);
  r.head<3>() = (x_j.ba - x_i.ba) * inv_sigma_a_;
  r.tail<3>() = (x_j.bg - x_i.bg) * inv_sigma_g_;
  if (jacobians) {
    for (int k = 0; k < 2; ++k) {
      if (!jacobians[k]) continue;
      const double sign = k == 0 ? -1.0 : 1.0;
      Eigen::Map<Jacobian6> J(jacobians[k]);
      J.setZero();
      J.block<3, 3>(0, NavState::kBa).diagonal().setConstant(sign * inv_sigma_a_);
      J.block<3, 3>(3, NavState::kBg).diagonal().setConstant(sign * inv_sigma_g_);
    }
  }
  return r.allFinite();
}

}  // namespace kestrel::imu
