// Preintegration: closed-form cases, scenario truth, bias Jacobians, the
// covariance recursion, and zero-order-hold interval integration.
#include "imu_preintegration/preintegration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

#include "imu_preintegration/imu_factor.hpp"
#include "kestrel/so3.hpp"
#include "kestrel/testing/jacobian_check.hpp"
#include "kestrel/testing/scenario.hpp"

namespace kestrel::imu {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using kestrel::testing::SmoothScenario;

const Vector3d kGravity(0.0, 0.0, -9.81);

ImuNoise Noise() {
  ImuNoise n;
  n.gravity_W = kGravity;
  return n;
}

double RotationError(const Matrix3d& R_true, const Matrix3d& R) {
  return so3::Log(Matrix3d(R_true.transpose() * R)).norm();
}

/// Noise-free samples of `s` at `rate_hz` over [t0, t0 + duration], each held
/// for one period (zero-order hold), integrated with biases (ba, bg) added to
/// the measurements and used as the linearisation point.
Preintegration IntegrateScenario(const SmoothScenario& s, double t0, double duration,
                                 double rate_hz, const Vector3d& ba = Vector3d::Zero(),
                                 const Vector3d& bg = Vector3d::Zero(),
                                 const Vector3d& ba_bar = Vector3d::Zero(),
                                 const Vector3d& bg_bar = Vector3d::Zero()) {
  Preintegration pim(Noise(), ba_bar, bg_bar);
  const int n = static_cast<int>(std::lround(duration * rate_hz));
  const double dt = 1.0 / rate_hz;
  for (int k = 0; k < n; ++k) {
    const Eigen::Matrix<double, 6, 1> m = s.Imu(t0 + k * dt, kGravity);
    pim.Integrate(m.head<3>() + ba, m.tail<3>() + bg, dt);
  }
  return pim;
}

NavState StateAt(const Matrix3d& R, const Vector3d& p, const Vector3d& v,
                 const Vector3d& ba = Vector3d::Zero(), const Vector3d& bg = Vector3d::Zero()) {
  NavState x;
  x.q_WB = Eigen::Quaterniond(R);
  x.p_W = p;
  x.v_W = v;
  x.ba = ba;
  x.bg = bg;
  return x;
}

TEST(ImuNoise, Validation) {
  std::string error;
  EXPECT_TRUE(Noise().IsValid(&error));
  ImuNoise n = Noise();
  n.gyro_noise_density = 0.0;
  EXPECT_FALSE(n.IsValid(&error));
  EXPECT_NE(error.find("gyro_noise_density"), std::string::npos);
  n = Noise();
  n.accel_bias_rw = std::nan("");
  EXPECT_FALSE(n.IsValid(&error));
  EXPECT_NE(error.find("accel_bias_rw"), std::string::npos);
}

TEST(Preintegration, StartsEmptyAndIgnoresZeroDt) {
  Preintegration pim(Noise(), Vector3d(0.1, 0, 0), Vector3d(0, 0.01, 0));
  pim.Integrate(Vector3d(1, 2, 3), Vector3d(0.1, 0.2, 0.3), 0.0);
  EXPECT_EQ(pim.dt_total(), 0.0);
  EXPECT_TRUE(pim.dR().isIdentity(0.0));
  EXPECT_TRUE(pim.dV().isZero(0.0));
  EXPECT_TRUE(pim.dP().isZero(0.0));
  EXPECT_TRUE(pim.Covariance().isZero(0.0));
  EXPECT_TRUE(pim.J_R_bg().isZero(0.0));
  // Predicting over nothing is the identity.
  const NavState x = kestrel::testing::RandomState(3);
  NavState y;
  NavState::Jacobian J;
  ASSERT_TRUE(pim.Predict(x, &y, J.data()));
  EXPECT_LT(y.Minus(x).norm(), 1e-12);
  EXPECT_TRUE(J.isIdentity(1e-12));
}

// At rest: a_m = R^T (0 - g) + ba, w_m = bg. The deltas are gravity-free and in
// the body frame, so dV = -R^T g T and dP = -0.5 R^T g T^2 (not zero); the
// residual with the true (identical) states is zero and Predict keeps the state.
TEST(Preintegration, AtRest) {
  const Matrix3d R = so3::FromRollPitchYaw(0.2, -0.3, 1.0);
  const Vector3d ba(0.05, -0.02, 0.08), bg(0.003, -0.004, 0.002);
  Preintegration pim(Noise(), ba, bg);
  const double dt = 0.005;
  const int n = 200;
  for (int k = 0; k < n; ++k) pim.Integrate(-R.transpose() * kGravity + ba, bg, dt);
  const double T = n * dt;
  EXPECT_NEAR(pim.dt_total(), T, 1e-12);
  EXPECT_LT(RotationError(Matrix3d::Identity(), pim.dR()), 1e-12);
  EXPECT_LT((pim.dV() - (-R.transpose() * kGravity * T)).norm(), 1e-11);
  EXPECT_LT((pim.dP() - (-0.5 * R.transpose() * kGravity * T * T)).norm(), 1e-11);

  const NavState x = StateAt(R, Vector3d(1, 2, 3), Vector3d::Zero(), ba, bg);
  ImuFactor factor(std::make_shared<Preintegration>(pim));
  EXPECT_LT(factor.UnwhitenedResidual(x, x).norm(), 1e-11);
  NavState y;
  ASSERT_TRUE(pim.Predict(x, &y, nullptr));
  EXPECT_LT(y.Minus(x).norm(), 1e-11);
}

// Constant world acceleration, fixed attitude: ZOH is exact.
TEST(Preintegration, ConstantAcceleration) {
  const Matrix3d R = so3::FromRollPitchYaw(-0.4, 0.1, 2.0);
  const Vector3d a_W(0.5, -0.2, 0.3), p0(1, -1, 2), v0(0.3, 0.4, -0.1);
  const Vector3d a_m = R.transpose() * (a_W - kGravity);
  Preintegration pim(Noise(), Vector3d::Zero(), Vector3d::Zero());
  const double dt = 0.01, T = 1.5;
  for (int k = 0; k < 150; ++k) pim.Integrate(a_m, Vector3d::Zero(), dt);
  EXPECT_LT(RotationError(Matrix3d::Identity(), pim.dR()), 1e-12);
  EXPECT_LT((pim.dV() - a_m * T).norm(), 1e-11);
  EXPECT_LT((pim.dP() - 0.5 * a_m * T * T).norm(), 1e-11);

  const NavState x_i = StateAt(R, p0, v0);
  const NavState x_j = StateAt(R, p0 + v0 * T + 0.5 * a_W * T * T, v0 + a_W * T);
  NavState y;
  ASSERT_TRUE(pim.Predict(x_i, &y, nullptr));
  EXPECT_LT(y.Minus(x_j).norm(), 1e-10);
  ImuFactor factor(std::make_shared<Preintegration>(pim));
  EXPECT_LT(factor.UnwhitenedResidual(x_i, x_j).norm(), 1e-10);
}

// Constant body rate, free fall (a_m = 0): dR = Exp(w T) exactly.
TEST(Preintegration, ConstantRate) {
  const Vector3d w(0.3, -0.5, 0.8);
  Preintegration pim(Noise(), Vector3d::Zero(), Vector3d::Zero());
  const double dt = 0.004, T = 2.0;
  for (int k = 0; k < 500; ++k) pim.Integrate(Vector3d::Zero(), w, dt);
  EXPECT_LT(RotationError(so3::Exp(w * T), pim.dR()), 1e-12);
  EXPECT_LT(pim.dV().norm(), 1e-15);
  EXPECT_LT(pim.dP().norm(), 1e-15);

  const Matrix3d R0 = so3::FromRollPitchYaw(0.1, 0.2, 0.3);
  const Vector3d p0(1, 2, 3), v0(1, 0, 0);
  const NavState x_i = StateAt(R0, p0, v0);
  const NavState x_j =
      StateAt(R0 * so3::Exp(w * T), p0 + v0 * T + 0.5 * kGravity * T * T, v0 + kGravity * T);
  NavState y;
  ASSERT_TRUE(pim.Predict(x_i, &y, nullptr));
  EXPECT_LT(y.Minus(x_j).norm(), 1e-10);
}

// Constant body rate w and constant body-frame specific force a. Continuous
// solution, with n = w/|w|, K = [n]x, s = |w|:
//   dR(t) = Exp(w t),
//   dV(T) = int_0^T Exp(w u) a du = T * Jl(w T) a,  Jl(phi) = Jr(phi)^T,
//   dP(T) = int_0^T (T-u) Exp(w u) a du
//         = [T^2/2 I + (T/s - sin(sT)/s^2) K + (T^2/2 - (1-cos(sT))/s^2) K^2] a.
// ZOH integration converges to it with first order in dt.
TEST(Preintegration, ConstantRateAndAcceleration) {
  const Vector3d w(0.4, -0.3, 0.9), a(1.0, -2.0, 9.0);
  const double T = 1.0;
  const double s = w.norm();
  const Matrix3d K = so3::Skew(w / s);
  const Vector3d dV_true = T * so3::RightJacobian(w * T).transpose() * a;
  const Vector3d dP_true =
      (0.5 * T * T * Matrix3d::Identity() + (T / s - std::sin(s * T) / (s * s)) * K +
       (0.5 * T * T - (1.0 - std::cos(s * T)) / (s * s)) * K * K) *
      a;
  double prev_v = 0, prev_p = 0;
  for (int n : {250, 500, 1000, 2000}) {
    Preintegration pim(Noise(), Vector3d::Zero(), Vector3d::Zero());
    for (int k = 0; k < n; ++k) pim.Integrate(a, w, T / n);
    EXPECT_LT(RotationError(so3::Exp(w * T), pim.dR()), 1e-12);
    const double ev = (pim.dV() - dV_true).norm(), ep = (pim.dP() - dP_true).norm();
    // Leading error of ZOH: ~0.5 * dt * |w| * |a| (velocity), half that (position).
    EXPECT_LT(ev, 0.6 * (T / n) * s * a.norm()) << "n = " << n;
    EXPECT_LT(ep, 0.6 * (T / n) * s * a.norm()) << "n = " << n;
    if (prev_v > 0) {
      EXPECT_NEAR(prev_v / ev, 2.0, 0.1) << "n = " << n;
      EXPECT_NEAR(prev_p / ep, 2.0, 0.1) << "n = " << n;
    }
    prev_v = ev;
    prev_p = ep;
  }
}

// Predict from the true state at t0 with noise-free samples reproduces the
// scenario's truth at t0 + T; the error is first order in the sample period.
TEST(Preintegration, PredictReproducesScenarioTruth) {
  const SmoothScenario s = SmoothScenario::Figure8();
  const double t0 = 5.0, T = 1.0;
  const NavState x_i = s.State(t0), truth = s.State(t0 + T);
  double prev[3] = {0, 0, 0};
  for (double rate : {100.0, 200.0, 400.0, 800.0}) {
    const Preintegration pim = IntegrateScenario(s, t0, T, rate);
    NavState y;
    ASSERT_TRUE(pim.Predict(x_i, &y, nullptr));
    const double err[3] = {RotationError(truth.R_WB(), y.R_WB()), (y.p_W - truth.p_W).norm(),
                           (y.v_W - truth.v_W).norm()};
    EXPECT_LT(err[0], 0.2 / rate) << rate << " Hz";  // rad
    EXPECT_LT(err[1], 1.0 / rate) << rate << " Hz";  // m
    EXPECT_LT(err[2], 2.0 / rate) << rate << " Hz";  // m/s
    if (rate > 100.0) {
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(prev[i] / err[i], 2.0, 0.25) << rate << " Hz";
    }
    for (int i = 0; i < 3; ++i) prev[i] = err[i];
  }
}

// With biases on the measurements and the same linearisation point the truth
// is reproduced as well (the bias is removed before integration).
TEST(Preintegration, PredictWithBiasAtLinearisationPoint) {
  const SmoothScenario s = SmoothScenario::Figure8();
  const Vector3d ba(0.08, -0.05, 0.1), bg(0.004, 0.006, -0.003);
  const Preintegration pim = IntegrateScenario(s, 2.0, 1.0, 1000.0, ba, bg, ba, bg);
  NavState x_i = s.State(2.0);
  x_i.ba = ba;
  x_i.bg = bg;
  NavState y;
  ASSERT_TRUE(pim.Predict(x_i, &y, nullptr));
  NavState truth = s.State(3.0);
  truth.ba = ba;
  truth.bg = bg;
  EXPECT_LT(y.Minus(truth).norm(), 2e-3);
}

// ---- bias Jacobians ----

/// max |A - N| / max |N|.
double RelativeError(const Matrix3d& analytic, const Matrix3d& numeric) {
  return (analytic - numeric).cwiseAbs().maxCoeff() / numeric.cwiseAbs().maxCoeff();
}

struct Deltas {
  Matrix3d dR;
  Vector3d dV, dP;
};

Deltas Reintegrate(const Vector3d& ba_bar, const Vector3d& bg_bar) {
  const SmoothScenario s = SmoothScenario::Figure8();
  // Measurements carry a bias different from both linearisation points.
  const Preintegration pim = IntegrateScenario(s, 7.0, 1.0, 200.0, Vector3d(0.1, -0.2, 0.05),
                                               Vector3d(0.01, 0.02, -0.01), ba_bar, bg_bar);
  return {pim.dR(), pim.dV(), pim.dP()};
}

const Vector3d kBaBar(0.05, -0.1, 0.02), kBgBar(0.004, 0.01, -0.02);

TEST(Preintegration, AccelBiasJacobiansAreExact) {
  const Preintegration pim =
      IntegrateScenario(SmoothScenario::Figure8(), 7.0, 1.0, 200.0, Vector3d(0.1, -0.2, 0.05),
                        Vector3d(0.01, 0.02, -0.01), kBaBar, kBgBar);
  // dV and dP are exactly linear in ba (dRij does not depend on it): any step
  // gives the derivative up to rounding (~1e-16 * |dV| / h ~ 1e-13 here).
  const double h = 1e-2;
  Matrix3d Jv, Jp, JR;
  for (int k = 0; k < 3; ++k) {
    const Deltas plus = Reintegrate(kBaBar + h * Vector3d::Unit(k), kBgBar);
    const Deltas minus = Reintegrate(kBaBar - h * Vector3d::Unit(k), kBgBar);
    Jv.col(k) = (plus.dV - minus.dV) / (2 * h);
    Jp.col(k) = (plus.dP - minus.dP) / (2 * h);
    JR.col(k) = (so3::Log(Matrix3d(pim.dR().transpose() * plus.dR)) -
                 so3::Log(Matrix3d(pim.dR().transpose() * minus.dR))) /
                (2 * h);
  }
  EXPECT_LT(RelativeError(pim.J_v_ba(), Jv), 1e-6) << "J_v_ba\n" << pim.J_v_ba() << "\n" << Jv;
  EXPECT_LT(RelativeError(pim.J_p_ba(), Jp), 1e-6) << "J_p_ba\n" << pim.J_p_ba() << "\n" << Jp;
  EXPECT_LT(JR.norm(), 1e-14);  // the rotation does not depend on ba
}

TEST(Preintegration, GyroBiasJacobiansMatchCentralDifferences) {
  const Preintegration pim =
      IntegrateScenario(SmoothScenario::Figure8(), 7.0, 1.0, 200.0, Vector3d(0.1, -0.2, 0.05),
                        Vector3d(0.01, 0.02, -0.01), kBaBar, kBgBar);
  // dR, dV, dP are non-linear in bg, and J_R_bg, J_v_bg, J_p_bg are their
  // exact first derivatives at bg_bar (each recursion step differentiates the
  // update exactly), so only first-order accurate as a correction (see
  // BiasCorrectionErrorIsSecondOrder) but exact as derivatives. Central
  // differences with step h err by
  //   truncation ~ h^2/6 * |d^3 f/dbg^3| ~ h^2 * T^3 * |a| ~ 1e-13 (h = 1e-7, T = 1 s),
  //   rounding   ~ eps * |f| / h ~ 1e-16 * 10 / 1e-7 = 1e-8
  // against entries of size ~1 (J_R_bg, s) to ~5 (J_v_bg, m/rad); observed
  // 3e-10 .. 2e-8. The bound 1e-6 leaves a margin of 50 over rounding.
  const double h = 1e-7;
  Matrix3d JR, Jv, Jp;
  for (int k = 0; k < 3; ++k) {
    const Deltas plus = Reintegrate(kBaBar, kBgBar + h * Vector3d::Unit(k));
    const Deltas minus = Reintegrate(kBaBar, kBgBar - h * Vector3d::Unit(k));
    JR.col(k) = (so3::Log(Matrix3d(pim.dR().transpose() * plus.dR)) -
                 so3::Log(Matrix3d(pim.dR().transpose() * minus.dR))) /
                (2 * h);
    Jv.col(k) = (plus.dV - minus.dV) / (2 * h);
    Jp.col(k) = (plus.dP - minus.dP) / (2 * h);
  }
  EXPECT_LT(RelativeError(pim.J_R_bg(), JR), 1e-6) << "J_R_bg\n" << pim.J_R_bg() << "\n" << JR;
  EXPECT_LT(RelativeError(pim.J_v_bg(), Jv), 1e-6) << "J_v_bg\n" << pim.J_v_bg() << "\n" << Jv;
  EXPECT_LT(RelativeError(pim.J_p_bg(), Jp), 1e-6) << "J_p_bg\n" << pim.J_p_bg() << "\n" << Jp;
}

// The first-order bias correction's error is quadratic in the bias change.
TEST(Preintegration, BiasCorrectionErrorIsSecondOrder) {
  const Preintegration pim =
      IntegrateScenario(SmoothScenario::Figure8(), 7.0, 1.0, 200.0, Vector3d(0.1, -0.2, 0.05),
                        Vector3d(0.01, 0.02, -0.01), kBaBar, kBgBar);
  const Vector3d dir_g = Vector3d(1, -2, 0.5).normalized();
  const Vector3d dir_a = Vector3d(-0.3, 1, 2).normalized();
  double prev[3] = {0, 0, 0};
  for (double d : {4e-3, 2e-3, 1e-3}) {
    const Vector3d ba = kBaBar + 10 * d * dir_a, bg = kBgBar + d * dir_g;
    const Deltas exact = Reintegrate(ba, bg);
    const double err[3] = {RotationError(exact.dR, pim.CorrectedDeltaR(bg)),
                           (exact.dV - pim.CorrectedDeltaV(ba, bg)).norm(),
                           (exact.dP - pim.CorrectedDeltaP(ba, bg)).norm()};
    if (prev[0] > 0) {
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(prev[i] / err[i], 4.0, 0.3) << "d = " << d;
    }
    for (int i = 0; i < 3; ++i) prev[i] = err[i];
  }
}

// The blockwise covariance update equals docs/math.md's dense A Sigma A^T + B Qg B^T + C Qa C^T.
TEST(Preintegration, CovarianceMatchesDenseRecursion) {
  const SmoothScenario s = SmoothScenario::Figure8();
  ImuNoise noise = Noise();
  noise.accel_noise_density = 0.05;
  noise.gyro_noise_density = 0.004;
  const Vector3d ba_bar(0.02, 0.01, -0.03), bg_bar(0.001, -0.002, 0.003);
  Preintegration pim(noise, ba_bar, bg_bar);
  Matrix9d Sigma = Matrix9d::Zero();
  Matrix3d dRij = Matrix3d::Identity();
  const double dt = 0.005;
  for (int k = 0; k < 300; ++k) {
    const Eigen::Matrix<double, 6, 1> m = s.Imu(3.0 + k * dt, kGravity);
    const Vector3d a = m.head<3>() - ba_bar, w = m.tail<3>() - bg_bar;
    Matrix9d A = Matrix9d::Zero();
    Eigen::Matrix<double, 9, 3> B = Eigen::Matrix<double, 9, 3>::Zero(), C = B;
    A.block<3, 3>(0, 0) = so3::Exp(w * dt).transpose();
    A.block<3, 3>(3, 0) = -dRij * so3::Skew(a) * dt;
    A.block<3, 3>(6, 0) = -0.5 * dRij * so3::Skew(a) * dt * dt;
    A.block<3, 3>(3, 3).setIdentity();
    A.block<3, 3>(6, 3) = Matrix3d::Identity() * dt;
    A.block<3, 3>(6, 6).setIdentity();
    B.block<3, 3>(0, 0) = so3::RightJacobian(w * dt) * dt;
    C.block<3, 3>(3, 0) = dRij * dt;
    C.block<3, 3>(6, 0) = 0.5 * dRij * dt * dt;
    const double qg = noise.gyro_noise_density * noise.gyro_noise_density / dt;
    const double qa = noise.accel_noise_density * noise.accel_noise_density / dt;
    Sigma = A * Sigma * A.transpose() + qg * B * B.transpose() + qa * C * C.transpose();
    dRij = dRij * so3::Exp(w * dt);
    pim.Integrate(m.head<3>(), m.tail<3>(), dt);
  }
  EXPECT_LT((pim.Covariance() - Sigma).cwiseAbs().maxCoeff(), 1e-12 * Sigma.cwiseAbs().maxCoeff());
  EXPECT_EQ((pim.Covariance() - pim.Covariance().transpose()).norm(), 0.0);
  Eigen::LLT<Matrix9d> llt(pim.Covariance());
  EXPECT_EQ(llt.info(), Eigen::Success);
}

// ---- zero-order-hold interval integration ----

std::vector<ImuSample> FourSamples() {
  std::vector<ImuSample> v(4);
  for (int k = 0; k < 4; ++k) {
    v[k].stamp = 1'000'000'000 + k * 10'000'000;  // 1 s + k * 10 ms
    v[k].a_m = Vector3d(0.1 * k, 1.0 - 0.2 * k, 9.8 + 0.05 * k);
    v[k].w_m = Vector3d(0.01 * k, -0.02 * k, 0.3 - 0.1 * k);
  }
  return v;
}

void ExpectSame(const Preintegration& a, const Preintegration& b) {
  EXPECT_NEAR(a.dt_total(), b.dt_total(), 1e-15);
  EXPECT_LT((a.dR() - b.dR()).norm(), 1e-15);
  EXPECT_LT((a.dV() - b.dV()).norm(), 1e-15);
  EXPECT_LT((a.dP() - b.dP()).norm(), 1e-15);
  EXPECT_LT((a.J_p_bg() - b.J_p_bg()).norm(), 1e-15);
  EXPECT_LT((a.Covariance() - b.Covariance()).norm(), 1e-18);
}

TEST(IntegrateSamples, SplitsStraddlingSamples) {
  const std::vector<ImuSample> v = FourSamples();
  const Time t0 = v[0].stamp, ms = 1'000'000;
  Preintegration pim(Noise(), Vector3d::Zero(), Vector3d::Zero());
  ASSERT_TRUE(IntegrateSamples(v, t0 + 5 * ms, t0 + 25 * ms, &pim));
  Preintegration expected(Noise(), Vector3d::Zero(), Vector3d::Zero());
  expected.Integrate(v[0].a_m, v[0].w_m, 0.005);  // [5, 10) ms
  expected.Integrate(v[1].a_m, v[1].w_m, 0.010);  // [10, 20) ms
  expected.Integrate(v[2].a_m, v[2].w_m, 0.005);  // [20, 25) ms
  ExpectSame(pim, expected);
  EXPECT_NEAR(pim.dt_total(), 0.020, 1e-15);
}

TEST(IntegrateSamples, StartsAtAStampAndHoldsTheLastSample) {
  const std::vector<ImuSample> v = FourSamples();
  const Time t0 = v[0].stamp, ms = 1'000'000;
  Preintegration pim(Noise(), Vector3d::Zero(), Vector3d::Zero());
  ASSERT_TRUE(IntegrateSamples(v, t0 + 10 * ms, t0 + 42 * ms, &pim));
  Preintegration expected(Noise(), Vector3d::Zero(), Vector3d::Zero());
  expected.Integrate(v[1].a_m, v[1].w_m, 0.010);
  expected.Integrate(v[2].a_m, v[2].w_m, 0.010);
  expected.Integrate(v[3].a_m, v[3].w_m, 0.012);  // last sample held to t_b
  ExpectSame(pim, expected);
}

// Splitting an interval at a sample stamp composes exactly:
//   dR = dR1 dR2, dV = dV1 + dR1 dV2, dP = dP1 + dV1 dt2 + dR1 dP2.
// Splitting inside a sample does not quite: each piece freezes dRij at its own
// start (docs/math.md's discretisation), so the second piece already sees the
// rotation of the first; the difference is O(|w| |a| dt_sample^2).
TEST(IntegrateSamples, ConsecutiveIntervalsComposeToTheWhole) {
  const std::vector<ImuSample> v = FourSamples();
  const Time t0 = v[0].stamp, ms = 1'000'000;
  for (Time split : {t0 + 20 * ms, t0 + 17 * ms}) {
    Preintegration whole(Noise(), Vector3d::Zero(), Vector3d::Zero());
    Preintegration first(Noise(), Vector3d::Zero(), Vector3d::Zero());
    Preintegration second(Noise(), Vector3d::Zero(), Vector3d::Zero());
    ASSERT_TRUE(IntegrateSamples(v, t0 + 3 * ms, t0 + 33 * ms, &whole));
    ASSERT_TRUE(IntegrateSamples(v, t0 + 3 * ms, split, &first));
    ASSERT_TRUE(IntegrateSamples(v, split, t0 + 33 * ms, &second));
    const bool at_stamp = split == v[2].stamp;
    const double tol_v = at_stamp ? 1e-13 : 0.3 * 10.0 * 1e-4;  // |w| |a| dt^2
    const double tol_p = at_stamp ? 1e-13 : tol_v * 0.03;       // times the duration
    EXPECT_NEAR(first.dt_total() + second.dt_total(), whole.dt_total(), 1e-15);
    EXPECT_LT((first.dR() * second.dR() - whole.dR()).norm(), 1e-14);
    EXPECT_LT((first.dV() + first.dR() * second.dV() - whole.dV()).norm(), tol_v);
    EXPECT_LT((first.dP() + first.dV() * second.dt_total() + first.dR() * second.dP() - whole.dP())
                  .norm(),
              tol_p);
  }
}

TEST(IntegrateSamples, BeforeTheFirstSample) {
  const std::vector<ImuSample> v = FourSamples();
  const Time t0 = v[0].stamp, ms = 1'000'000;
  Preintegration pim(Noise(), Vector3d::Zero(), Vector3d::Zero());
  EXPECT_FALSE(IntegrateSamples(v, t0 - 4 * ms, t0 + 15 * ms, &pim));
  EXPECT_EQ(pim.dt_total(), 0.0);  // untouched
  EXPECT_FALSE(IntegrateSamples({}, t0, t0 + ms, &pim));
  EXPECT_FALSE(IntegrateSamples(v, t0 + 2 * ms, t0 + ms, &pim));  // t_b < t_a

  ASSERT_TRUE(IntegrateSamples(v, t0 - 4 * ms, t0 + 15 * ms, &pim, BeforeFirstSample::kHoldFirst));
  Preintegration expected(Noise(), Vector3d::Zero(), Vector3d::Zero());
  expected.Integrate(v[0].a_m, v[0].w_m, 0.014);  // held back to t_a, up to v[1]
  expected.Integrate(v[1].a_m, v[1].w_m, 0.005);
  ExpectSame(pim, expected);
}

TEST(IntegrateSamples, EmptyInterval) {
  const std::vector<ImuSample> v = FourSamples();
  Preintegration pim(Noise(), Vector3d::Zero(), Vector3d::Zero());
  EXPECT_TRUE(IntegrateSamples(v, v[1].stamp + 7, v[1].stamp + 7, &pim));
  EXPECT_EQ(pim.dt_total(), 0.0);
}

}  // namespace
}  // namespace kestrel::imu
