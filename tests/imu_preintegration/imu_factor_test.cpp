// ImuFactor, BiasRandomWalkFactor, the predictor and ImuMotionModel; and the
// Jacobian-check helpers they are tested with.
#include "imu_preintegration/imu_factor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "imu_preintegration/imu_motion_model.hpp"
#include "motion_test_support.hpp"
#include "imu_preintegration/preintegration.hpp"
#include "kestrel/error.hpp"
#include "kestrel/so3.hpp"
#include "kestrel/testing/jacobian_check.hpp"
#include "kestrel/testing/scenario.hpp"

namespace kestrel::imu {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using kestrel::testing::CheckJacobians;
using kestrel::testing::CheckPredictorJacobian;
using kestrel::testing::RandomState;
using kestrel::testing::SmoothScenario;

const Vector3d kGravity(0.0, 0.0, -9.81);

ImuNoise Noise() {
  ImuNoise n;
  n.gravity_W = kGravity;
  return n;
}

/// Samples of the figure-of-eight over [t0, t0 + T) at rate_hz, with biases
/// ba, bg added to the measurements.
std::vector<ImuSample> ScenarioSamples(double t0, double T, double rate_hz,
                                       const Vector3d& ba = Vector3d::Zero(),
                                       const Vector3d& bg = Vector3d::Zero()) {
  const SmoothScenario s = SmoothScenario::Figure8();
  std::vector<ImuSample> out;
  const int n = static_cast<int>(std::lround(T * rate_hz));
  for (int k = 0; k < n; ++k) {
    const double t = t0 + k / rate_hz;
    const Eigen::Matrix<double, 6, 1> m = s.Imu(t, kGravity);
    out.push_back({FromSeconds(t), m.head<3>() + ba, m.tail<3>() + bg});
  }
  return out;
}

/// A preintegration of 0.5 s of the figure-of-eight at 200 Hz, linearised at
/// (ba_bar, bg_bar).
std::shared_ptr<Preintegration> MakePim(const Vector3d& ba_bar, const Vector3d& bg_bar,
                                        double t0 = 4.0) {
  auto pim = std::make_shared<Preintegration>(Noise(), ba_bar, bg_bar);
  for (const ImuSample& s : ScenarioSamples(t0, 0.5, 200.0)) pim->Integrate(s.a_m, s.w_m, 0.005);
  return pim;
}

NavState::Tangent RandomTangent(unsigned seed, double scale) {
  std::mt19937 gen(seed);
  NavState::Tangent d;
  for (int i = 0; i < NavState::kTangentDim; ++i)
    d(i) = scale * (static_cast<double>(gen()) / 4294967296.0 - 0.5);
  return d;
}

// ---- the helpers themselves ----

/// r = [p_0 - p_1 ; 2 * R_0^T v_1], with an optional deliberate slip in one entry.
class ToyResidual final : public StateResidual {
 public:
  explicit ToyResidual(bool wrong) : wrong_(wrong) {}
  int Dimension() const override { return 6; }
  int NumStates() const override { return 2; }
  bool Evaluate(const NavState* const* x, double* r, double* const* J) const override {
    const Matrix3d R0 = x[0]->R_WB();
    Eigen::Map<Eigen::Matrix<double, 6, 1>> res(r);
    res.head<3>() = x[0]->p_W - x[1]->p_W;
    res.tail<3>() = 2.0 * R0.transpose() * x[1]->v_W;
    if (!J) return true;
    using M = Eigen::Matrix<double, 6, 15, Eigen::RowMajor>;
    if (J[0]) {
      Eigen::Map<M> J0(J[0]);
      J0.setZero();
      J0.block<3, 3>(0, NavState::kP).setIdentity();
      J0.block<3, 3>(3, NavState::kPhi) = 2.0 * so3::Skew(R0.transpose() * x[1]->v_W);
    }
    if (J[1]) {
      Eigen::Map<M> J1(J[1]);
      J1.setZero();
      J1.block<3, 3>(0, NavState::kP) = -Matrix3d::Identity();
      J1.block<3, 3>(3, NavState::kV) = 2.0 * R0.transpose();
      if (wrong_) J1(4, NavState::kV + 2) += 0.5;  // the slip: row 4, column dv_z
    }
    return true;
  }

 private:
  bool wrong_;
};

TEST(JacobianCheck, PassesACorrectResidual) {
  ToyResidual toy(false);
  const auto check = CheckJacobians(toy, {RandomState(1), RandomState(2)});
  EXPECT_TRUE(check.ok) << check.report;
  EXPECT_LT(check.max_relative_error, 1e-8);
}

TEST(JacobianCheck, ReportsTheWrongStateAndElement) {
  ToyResidual toy(true);
  const auto check = CheckJacobians(toy, {RandomState(1), RandomState(2)});
  EXPECT_FALSE(check.ok);
  EXPECT_GT(check.max_relative_error, 0.1);
  EXPECT_NE(check.report.find("state 1: max relative error"), std::string::npos) << check.report;
  EXPECT_NE(check.report.find("row 4, col 8 (dv_z)"), std::string::npos) << check.report;
  EXPECT_NE(check.report.find("analytic:"), std::string::npos) << check.report;
  EXPECT_NE(check.report.find("numeric:"), std::string::npos) << check.report;
}

TEST(JacobianCheck, WrongNumberOfStates) {
  ToyResidual toy(false);
  const auto check = CheckJacobians(toy, {RandomState(1)});
  EXPECT_FALSE(check.ok);
  EXPECT_NE(check.report.find("2 states"), std::string::npos) << check.report;
}

TEST(JacobianCheck, RandomStateIsDeterministicAndTypical) {
  const NavState a = RandomState(7), b = RandomState(7), c = RandomState(8);
  EXPECT_EQ(a.Minus(b).norm(), 0.0);
  EXPECT_GT(a.Minus(c).norm(), 0.1);
  for (unsigned seed = 0; seed < 50; ++seed) {
    const NavState x = RandomState(seed);
    EXPECT_NEAR(x.q_WB.norm(), 1.0, 1e-12);
    EXPECT_LE(x.p_W.cwiseAbs().maxCoeff(), 3.0);
    EXPECT_GE(x.v_W.norm(), 1.0 - 1e-12);
    EXPECT_LE(x.v_W.norm(), 2.0);
    EXPECT_LE(x.ba.cwiseAbs().maxCoeff(), 0.1);
    EXPECT_LE(x.bg.cwiseAbs().maxCoeff(), 0.01);
    EXPECT_LE(so3::Log(x.q_WB).norm(), std::sqrt(3.0) + 1e-9);
  }
}

// ---- ImuFactor ----

TEST(ImuFactor, ResidualIsSmallAtTheTruth) {
  const SmoothScenario s = SmoothScenario::Figure8();
  auto pim = std::make_shared<Preintegration>(Noise(), Vector3d::Zero(), Vector3d::Zero());
  for (const ImuSample& m : ScenarioSamples(4.0, 0.5, 2000.0)) pim->Integrate(m.a_m, m.w_m, 5e-4);
  ImuFactor factor(pim);
  const NavState x_i = s.State(4.0), x_j = s.State(4.5);
  const Vector9d r = factor.UnwhitenedResidual(x_i, x_j);
  EXPECT_LT(r.segment<3>(0).norm(), 1e-4);  // rad
  EXPECT_LT(r.segment<3>(3).norm(), 1e-3);  // m/s
  EXPECT_LT(r.segment<3>(6).norm(), 1e-4);  // m
  // Whitened, the ZOH discretisation error is well below one sigma.
  Vector9d rw;
  const NavState* states[] = {&x_i, &x_j};
  ASSERT_TRUE(factor.Evaluate(states, rw.data(), nullptr));
  EXPECT_LT(rw.norm(), 0.5);
  // And the whitening is the inverse Cholesky factor: |r_w|^2 = r^T Sigma^-1 r.
  EXPECT_NEAR(rw.squaredNorm(), r.dot(pim->Covariance().ldlt().solve(r)), 1e-9 * rw.squaredNorm());
}

TEST(ImuFactor, JacobiansAtRandomStates) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const NavState x_i = RandomState(seed);
    // Linearisation point away from x_i's biases, so the correction terms count.
    const Vector3d ba_bar = x_i.ba + Vector3d(0.03, -0.05, 0.02);
    const Vector3d bg_bar = x_i.bg + Vector3d(-0.004, 0.006, 0.003);
    ImuFactor factor(MakePim(ba_bar, bg_bar, 2.0 + seed));
    // (a) state j anywhere; (b) state j near its prediction (small residual).
    NavState x_pred;
    ASSERT_TRUE(factor.preintegration().Predict(x_i, &x_pred, nullptr));
    const NavState candidates[] = {RandomState(1000 + seed),
                                   x_pred.Plus(RandomTangent(seed, 0.05))};
    for (const NavState& x_j : candidates) {
      const auto check = CheckJacobians(factor, {x_i, x_j});
      EXPECT_TRUE(check.ok) << "seed " << seed << "\n" << check.report;
      EXPECT_LT(check.max_relative_error, 1e-6);
    }
  }
}

TEST(ImuFactor, PartialJacobianRequests) {
  ImuFactor factor(MakePim(Vector3d::Zero(), Vector3d::Zero()));
  const NavState x_i = RandomState(5), x_j = RandomState(6);
  const NavState* states[] = {&x_i, &x_j};
  Vector9d r_all, r_some;
  Eigen::Matrix<double, 9, 15, Eigen::RowMajor> Ji, Jj, Jj2;
  double* both[] = {Ji.data(), Jj.data()};
  double* only_j[] = {nullptr, Jj2.data()};
  ASSERT_TRUE(factor.Evaluate(states, r_all.data(), both));
  ASSERT_TRUE(factor.Evaluate(states, r_some.data(), only_j));
  EXPECT_EQ((r_all - r_some).norm(), 0.0);
  EXPECT_EQ((Jj - Jj2).norm(), 0.0);
  // No dependence on the biases of state j.
  EXPECT_EQ(Jj.rightCols<6>().norm(), 0.0);
}

TEST(ImuFactor, FailsWithoutIntegratedSamples) {
  ImuFactor factor(std::make_shared<Preintegration>(Noise(), Vector3d::Zero(), Vector3d::Zero()));
  const NavState x = RandomState(1);
  const NavState* states[] = {&x, &x};
  Vector9d r;
  EXPECT_FALSE(factor.Evaluate(states, r.data(), nullptr));
}

// Both states within one IMU period: one piece, singular Sigma (dp = dt/2 dv
// in the discrete model); the factor regularises instead of failing.
TEST(ImuFactor, SinglePieceIntervalIsRegularised) {
  for (double dt : {0.003, 0.0005}) {  // 333 Hz and 2 kHz IMUs
    auto pim = std::make_shared<Preintegration>(Noise(), Vector3d::Zero(), Vector3d::Zero());
    pim->Integrate(Vector3d(0.3, -0.2, 9.7), Vector3d(0.1, 0.2, -0.3), dt);
    ImuFactor factor(pim);
    const NavState x_i = RandomState(41);
    NavState x_j;
    ASSERT_TRUE(pim->Predict(x_i, &x_j, nullptr));
    x_j = x_j.Plus(RandomTangent(41, 1e-4));
    const NavState* states[] = {&x_i, &x_j};
    Vector9d r;
    ASSERT_TRUE(factor.Evaluate(states, r.data(), nullptr));
    // Whitened with Sigma + 1e-6 diag(Sigma).
    Matrix9d S = pim->Covariance();
    S.diagonal() *= 1.0 + 1e-6;
    const Vector9d u = factor.UnwhitenedResidual(x_i, x_j);
    EXPECT_NEAR(r.squaredNorm(), u.dot(S.ldlt().solve(u)), 1e-6 * r.squaredNorm()) << dt;
    const auto check = CheckJacobians(factor, {x_i, x_j});
    EXPECT_TRUE(check.ok) << check.report;
  }
}

TEST(ImuFactor, SeesInPlaceRepreintegration) {
  auto pim = MakePim(Vector3d::Zero(), Vector3d::Zero());
  ImuFactor factor(pim);
  const NavState x_i = RandomState(3), x_j = RandomState(4);
  const Vector9d before = factor.UnwhitenedResidual(x_i, x_j);
  const NavState* states[] = {&x_i, &x_j};
  Vector9d whitened_before;
  ASSERT_TRUE(factor.Evaluate(states, whitened_before.data(), nullptr));  // fills the whitening cache
  // Another stretch of data (a re-linearisation alone changes the residual
  // only to second order, the bias correction being first-order exact).
  *pim = *MakePim(Vector3d(0.1, 0, 0), Vector3d(0, 0.02, 0), 9.0);
  EXPECT_GT((factor.UnwhitenedResidual(x_i, x_j) - before).norm(), 1e-2);
  EXPECT_EQ(factor.preintegration().bg_bar(), Vector3d(0, 0.02, 0));
  // Whitened with the new covariance, as a factor made on the new one is.
  ImuFactor fresh(std::make_shared<Preintegration>(*pim));
  Vector9d whitened, expected;
  ASSERT_TRUE(factor.Evaluate(states, whitened.data(), nullptr));
  ASSERT_TRUE(fresh.Evaluate(states, expected.data(), nullptr));
  EXPECT_EQ(whitened, expected);
  EXPECT_GT((whitened - whitened_before).norm(), 1e-2);
  // A re-preintegration at another bias point only (same data, same length),
  // and one at the same bias point and length over other data: each whitens
  // with its own covariance.
  for (const double t0 : {9.0, 11.0}) {
    *pim = *MakePim(Vector3d(0.3, 0, 0), Vector3d(0, 0.02, 0), t0);
    ImuFactor fresh2(std::make_shared<Preintegration>(*pim));
    ASSERT_TRUE(factor.Evaluate(states, whitened.data(), nullptr));
    ASSERT_TRUE(fresh2.Evaluate(states, expected.data(), nullptr));
    EXPECT_EQ(whitened, expected) << t0;
  }
  // One more sample changes the revision too.
  const auto before_sample = pim->revision();
  pim->Integrate(Vector3d(0.1, 0.2, 9.8), Vector3d(0.01, 0, 0), 0.005);
  EXPECT_NE(pim->revision(), before_sample);
  ImuFactor fresh3(std::make_shared<Preintegration>(*pim));
  EXPECT_EQ(fresh3.preintegration().revision(), pim->revision());  // a copy: the same contents, the same revision
  ASSERT_TRUE(factor.Evaluate(states, whitened.data(), nullptr));
  ASSERT_TRUE(fresh3.Evaluate(states, expected.data(), nullptr));
  EXPECT_EQ(whitened, expected);
  // Two copies that go on with different samples differ from each other, and
  // assigning one in place is seen as a change.
  Preintegration a = *pim, b = *pim;
  a.Integrate(Vector3d(0.1, 0.2, 9.8), Vector3d(0.01, 0, 0), 0.005);
  b.Integrate(Vector3d(-0.4, 0.3, 9.7), Vector3d(0, 0.03, 0), 0.005);
  EXPECT_NE(a.revision(), b.revision());
  *pim = a;
  ASSERT_TRUE(factor.Evaluate(states, whitened.data(), nullptr));  // fills the cache at a's revision
  *pim = b;
  ImuFactor fresh4(std::make_shared<Preintegration>(b));
  ASSERT_TRUE(factor.Evaluate(states, whitened.data(), nullptr));
  ASSERT_TRUE(fresh4.Evaluate(states, expected.data(), nullptr));
  EXPECT_EQ(whitened, expected);
}

// ---- BiasRandomWalkFactor ----

TEST(BiasRandomWalkFactor, ValuesAndJacobians) {
  const double dt = 0.25, sa = 2e-3, sg = 3e-4;
  BiasRandomWalkFactor factor(dt, sa, sg);
  EXPECT_EQ(factor.Dimension(), 6);
  EXPECT_EQ(factor.NumStates(), 2);
  const NavState x_i = RandomState(11), x_j = RandomState(12);
  const NavState* states[] = {&x_i, &x_j};
  Eigen::Matrix<double, 6, 1> r;
  ASSERT_TRUE(factor.Evaluate(states, r.data(), nullptr));
  EXPECT_LT((r.head<3>() - (x_j.ba - x_i.ba) / (sa * std::sqrt(dt))).norm(), 1e-9);
  EXPECT_LT((r.tail<3>() - (x_j.bg - x_i.bg) / (sg * std::sqrt(dt))).norm(), 1e-9);
  for (unsigned seed = 20; seed < 25; ++seed) {
    const auto check = CheckJacobians(factor, {RandomState(seed), RandomState(seed + 50)});
    EXPECT_TRUE(check.ok) << check.report;
    EXPECT_LT(check.max_relative_error, 1e-6);
  }
}

// ---- predictor ----

TEST(PreintegrationPredictor, JacobianAtRandomStates) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const NavState x_a = RandomState(seed);
    const Vector3d ba_bar = x_a.ba - Vector3d(0.02, 0.04, -0.03);
    const Vector3d bg_bar = x_a.bg - Vector3d(0.005, -0.002, 0.004);
    PreintegrationPredictor predictor(*MakePim(ba_bar, bg_bar, 1.0 + seed));
    const auto check = CheckPredictorJacobian(predictor, x_a);
    EXPECT_TRUE(check.ok) << "seed " << seed << "\n" << check.report;
    EXPECT_LT(check.max_relative_error, 1e-6);
  }
}

// ---- ImuMotionModel ----

ImuMotionOptions Options() {
  ImuMotionOptions o;
  o.noise = Noise();
  o.body = "uav";
  o.topic = "/uav/imu";
  return o;
}

/// Feeds the figure-of-eight's IMU at 200 Hz over [0, 2) s.
void Feed(ImuMotionModel& model, const Vector3d& ba = Vector3d::Zero(),
          const Vector3d& bg = Vector3d::Zero()) {
  for (const ImuSample& s : ScenarioSamples(0.0, 2.0, 200.0, ba, bg))
    model.OnMeasurement(ImuMeasurement(s.stamp, s.a_m, s.w_m));
}

TEST(ImuMotionModel, RejectsBadSamples) {
  ImuMotionModel model(Options());
  model.OnMeasurement(ImuMeasurement(1000, Vector3d(0, 0, 9.81), Vector3d::Zero()));
  try {
    Measurement m = ImuMeasurement(1000, Vector3d(0, 0, 9.81), Vector3d::Zero());
    m.origin = "imu.csv:17";
    model.OnMeasurement(m);
    FAIL() << "a repeated stamp was accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("imu.csv:17"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not after"), std::string::npos) << e.what();
  }
  EXPECT_THROW(model.OnMeasurement(ImuMeasurement(900, Vector3d::Zero(), Vector3d::Zero())),
               DataError);
  try {
    Measurement m = ImuMeasurement(2000, Vector3d(0, std::nan(""), 9.81), Vector3d::Zero());
    m.origin = "imu.csv:18";
    model.OnMeasurement(m);
    FAIL() << "a NaN was accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("imu.csv:18"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ay"), std::string::npos) << e.what();
  }
  Measurement inf = ImuMeasurement(3000, Vector3d::Zero(), Vector3d(0, 0, INFINITY));
  EXPECT_THROW(model.OnMeasurement(inf), DataError);
  Measurement short_one = ImuMeasurement(4000, Vector3d::Zero(), Vector3d::Zero());
  short_one.values.resize(5);
  EXPECT_THROW(model.OnMeasurement(short_one), DataError);
  EXPECT_EQ(model.samples().size(), 1u);
  // Still accepts a good, later sample.
  model.OnMeasurement(ImuMeasurement(5000, Vector3d(0, 0, 9.81), Vector3d::Zero()));
  EXPECT_EQ(model.samples().size(), 2u);
}

TEST(ImuMotionModel, OptionsFromParams) {
  const ImuMotionOptions defaults = OptionsFromParams(Params());
  EXPECT_EQ(defaults.noise.accel_noise_density, 0.02);
  EXPECT_EQ(defaults.noise.gyro_noise_density, 0.002);
  EXPECT_EQ(defaults.noise.accel_bias_rw, 1e-4);
  EXPECT_EQ(defaults.noise.gyro_bias_rw, 1e-5);
  EXPECT_EQ(defaults.noise.gravity_W, Vector3d(0, 0, -9.81));
  EXPECT_EQ(defaults.relinearize_accel_bias, 0.1);
  EXPECT_EQ(defaults.relinearize_gyro_bias, 0.01);

  Params p("motion.uav", {});
  auto noise = std::make_shared<Params>("motion.uav.noise", SourceLocation{});
  noise->Set("accel", ParamValue::Double(0.05));
  noise->Set("gyro", ParamValue::Double(0.004));
  ParamValue sv;
  sv.type = ParamType::kStruct;
  sv.sub = noise;
  p.Set("noise", sv);
  p.Set("gravity", ParamValue::Vector({0, 0, 9.8}));
  const ImuMotionOptions o = OptionsFromParams(p);
  EXPECT_EQ(o.noise.accel_noise_density, 0.05);
  EXPECT_EQ(o.noise.gyro_noise_density, 0.004);
  EXPECT_EQ(o.noise.accel_bias_rw, 1e-4);
  EXPECT_EQ(o.noise.gravity_W, Vector3d(0, 0, 9.8));

  noise->Set("gyro_bias_rw", ParamValue::Double(-1.0));
  try {
    OptionsFromParams(p);
    FAIL() << "a negative density was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("motion.uav.noise.gyro_bias_rw"), std::string::npos)
        << e.what();
  }
}

TEST(ImuMotionModel, OnNewStateAddsBothFactors) {
  const SmoothScenario s = SmoothScenario::Figure8();
  ImuMotionModel model(Options());
  Feed(model);
  FakeContext ctx;
  const Time t_a = FromSeconds(0.3025), t_b = FromSeconds(0.7013);  // not on sample stamps
  ctx.estimates[0] = s.State(ToSeconds(t_a));
  ctx.estimates[1] = s.State(ToSeconds(t_b));
  const StateInfo a{{0, 0}, t_a}, b{{0, 1}, t_b};
  model.OnNewState(a, b, ctx);
  ASSERT_EQ(ctx.added.size(), 2u);
  for (const auto& f : ctx.added) {
    ASSERT_EQ(f.states.size(), 2u);
    EXPECT_TRUE(f.states[0] == a.ref);
    EXPECT_TRUE(f.states[1] == b.ref);
  }
  const auto* imu = dynamic_cast<const ImuFactor*>(ctx.added[0].residual.get());
  ASSERT_NE(imu, nullptr);
  EXPECT_NE(dynamic_cast<const BiasRandomWalkFactor*>(ctx.added[1].residual.get()), nullptr);
  EXPECT_NEAR(imu->preintegration().dt_total(), ToSeconds(t_b - t_a), 1e-12);
  // Noise-free data, true states: the residual is the ZOH error only.
  const Vector9d r = imu->UnwhitenedResidual(ctx.estimates[0], ctx.estimates[1]);
  EXPECT_LT(r.segment<3>(0).norm(), 2e-3);
  EXPECT_LT(r.segment<3>(3).norm(), 5e-3);
  EXPECT_LT(r.segment<3>(6).norm(), 1e-3);
  // The bias factor is zero for equal biases.
  const NavState* states[] = {&ctx.estimates[0], &ctx.estimates[1]};
  Eigen::Matrix<double, 6, 1> rb;
  ASSERT_TRUE(ctx.added[1].residual->Evaluate(states, rb.data(), nullptr));
  EXPECT_EQ(rb.norm(), 0.0);
}

TEST(ImuMotionModel, OnNewStateBeforeTheImuStarts) {
  ImuMotionModel model(Options());
  FakeContext ctx;
  ctx.estimates[0] = NavState();
  ctx.estimates[1] = NavState();
  EXPECT_THROW(model.OnNewState({{0, 0}, 0}, {{0, 1}, 1000}, ctx), DataError);
  model.OnMeasurement(ImuMeasurement(500, Vector3d(0, 0, 9.81), Vector3d::Zero()));
  // The first sample is held back to the first state.
  model.OnNewState({{0, 0}, 0}, {{0, 1}, 1000}, ctx);
  ASSERT_EQ(ctx.added.size(), 2u);
  const auto& imu = dynamic_cast<const ImuFactor&>(*ctx.added[0].residual);
  EXPECT_NEAR(imu.preintegration().dt_total(), 1e-6, 1e-18);
  EXPECT_THROW(model.OnNewState({{0, 1}, 1000}, {{0, 2}, 1000}, ctx), Error);
}

TEST(ImuMotionModel, PredictorMatchesTruthAndItsJacobian) {
  const SmoothScenario s = SmoothScenario::Figure8();
  ImuMotionModel model(Options());
  Feed(model);
  const Time t_a = FromSeconds(0.5), t = FromSeconds(0.8237);
  std::unique_ptr<StatePredictor> pred = model.Predictor(t_a, t, s.State(0.5));
  ASSERT_NE(pred, nullptr);
  NavState x_t;
  ASSERT_TRUE(pred->Predict(s.State(0.5), &x_t, nullptr));
  EXPECT_LT(x_t.Minus(s.State(ToSeconds(t))).norm(), 5e-3);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    NavState x_a = RandomState(seed);
    std::unique_ptr<StatePredictor> p = model.Predictor(t_a, t, x_a);
    ASSERT_NE(p, nullptr);
    // Evaluated away from the linearisation point, so the bias terms count.
    const NavState x_eval = x_a.Plus(RandomTangent(seed, 0.1));
    const auto check = CheckPredictorJacobian(*p, x_eval);
    EXPECT_TRUE(check.ok) << check.report;
  }
  // t == t_a: identity.
  std::unique_ptr<StatePredictor> same = model.Predictor(t_a, t_a, s.State(0.5));
  ASSERT_NE(same, nullptr);
  NavState y;
  NavState::Jacobian J;
  ASSERT_TRUE(same->Predict(s.State(0.5), &y, J.data()));
  EXPECT_LT(y.Minus(s.State(0.5)).norm(), 1e-12);
  EXPECT_TRUE(J.isIdentity(1e-12));
  // Not covered: before the first sample, or backwards.
  EXPECT_EQ(model.Predictor(-1, t, s.State(0.0)), nullptr);
  EXPECT_EQ(model.Predictor(t, t_a, s.State(0.0)), nullptr);
  // The predictor keeps its own copy: later samples do not change it.
  NavState before;
  ASSERT_TRUE(pred->Predict(s.State(0.5), &before, nullptr));
  model.OnMeasurement(ImuMeasurement(FromSeconds(5.0), Vector3d(1, 2, 3), Vector3d(1, 1, 1)));
  NavState after;
  ASSERT_TRUE(pred->Predict(s.State(0.5), &after, nullptr));
  EXPECT_EQ(before.Minus(after).norm(), 0.0);
}

TEST(ImuMotionModel, RelinearizeWhenTheBiasMoves) {
  const SmoothScenario s = SmoothScenario::Figure8();
  const Vector3d ba_true(0.05, -0.03, 0.02), bg_true(0.02, -0.01, 0.015);
  ImuMotionModel model(Options());
  Feed(model, ba_true, bg_true);
  FakeContext ctx;
  const Time t[] = {FromSeconds(0.2), FromSeconds(0.6), FromSeconds(1.0)};
  for (int k = 0; k < 3; ++k) ctx.estimates[k] = s.State(ToSeconds(t[k]));  // zero biases
  model.OnNewState({{0, 0}, t[0]}, {{0, 1}, t[1]}, ctx);
  model.OnNewState({{0, 1}, t[1]}, {{0, 2}, t[2]}, ctx);
  ASSERT_EQ(ctx.added.size(), 4u);
  const auto& f01 = dynamic_cast<const ImuFactor&>(*ctx.added[0].residual);
  const auto& f12 = dynamic_cast<const ImuFactor&>(*ctx.added[2].residual);
  EXPECT_EQ(f01.preintegration().bg_bar(), Vector3d::Zero());

  // Nothing moved: nothing to do.
  EXPECT_FALSE(model.Relinearize(ctx));
  // A small move of state 0's gyro bias (below 0.01 rad/s) and of state 1's
  // accel bias (below 0.1 m/s^2): still nothing.
  ctx.estimates[0].bg = Vector3d(0.005, 0, 0);
  ctx.estimates[1].ba = Vector3d(0.05, 0, 0);
  EXPECT_FALSE(model.Relinearize(ctx));
  // The estimates reach the true biases: both intervals are re-preintegrated
  // in place, and the residual at the truth drops to the ZOH error.
  NavState truth[3];
  for (int k = 0; k < 3; ++k) {
    truth[k] = s.State(ToSeconds(t[k]));
    truth[k].ba = ba_true;
    truth[k].bg = bg_true;
  }
  ctx.estimates[0] = truth[0];
  ctx.estimates[1] = truth[1];
  EXPECT_TRUE(model.Relinearize(ctx));
  EXPECT_EQ(model.num_repreintegrations(), 2);
  EXPECT_EQ(f01.preintegration().bg_bar(), bg_true);
  EXPECT_EQ(f01.preintegration().ba_bar(), ba_true);
  EXPECT_EQ(f12.preintegration().bg_bar(), bg_true);
  EXPECT_LT(f01.UnwhitenedResidual(truth[0], truth[1]).norm(), 5e-3);
  // Exactly what a fresh preintegration at the new bias gives.
  Preintegration fresh(Options().noise, ba_true, bg_true);
  ASSERT_TRUE(IntegrateSamples(model.samples(), t[0], t[1], &fresh));
  EXPECT_EQ((fresh.dV() - f01.preintegration().dV()).norm(), 0.0);
  EXPECT_EQ((fresh.Covariance() - f01.preintegration().Covariance()).norm(), 0.0);
  EXPECT_FALSE(model.Relinearize(ctx));

  // Once the engine destroys a factor its interval is forgotten.
  ctx.added.erase(ctx.added.begin(), ctx.added.begin() + 2);
  ctx.estimates[0].bg = Vector3d(1, 1, 1);  // would trigger, but the factor is gone
  EXPECT_FALSE(model.Relinearize(ctx));
  EXPECT_EQ(model.num_repreintegrations(), 2);
  // ... and samples before the oldest live interval are dropped, keeping the
  // one active at its start.
  ASSERT_FALSE(model.samples().empty());
  EXPECT_LE(model.samples().front().stamp, t[1]);
  EXPECT_GT(model.samples().front().stamp, t[1] - FromSeconds(0.005));
  EXPECT_NE(model.Predictor(t[1], t[2], truth[1]), nullptr);
}

}  // namespace
}  // namespace kestrel::imu

namespace kestrel::imu {
namespace {

// An IMU mounted rotated and away from the body origin (the robot_localization
// bag's base_link -> imu_link) on a body turning at a constant rate (so the
// neglected angular-acceleration term is zero): with the sensor frame the
// factor on the true body states is as small as for an aligned IMU.
TEST(ImuMotionModel, SensorFrameTakesSamplesToTheBodyOrigin) {
  testing::SmoothScenario::Axis x{0, 3, 0.1, 0, 0, 0, 0, 0}, y{0, 2, 0.15, 0.5, 0, 0, 0, 0}, z{}, roll{}, pitch{},
      yaw{0, 0, 0, 0, 0, 0, 0, 0.8};
  const testing::SmoothScenario s(x, y, z, roll, pitch, yaw);
  SensorFrame f;
  f.name = "imu_link";
  f.q_BS = Eigen::Quaterniond(so3::FromRollPitchYaw(M_PI / 2, 0, -M_PI / 2));
  f.t_BS = Vector3d(0, -0.3, 0.52);
  const Eigen::Matrix3d R_SB = f.R_BS().transpose();
  auto run = [&](bool with_frame) {
    ImuMotionOptions o = Options();
    if (with_frame) o.sensor_frame = f;
    ImuMotionModel model(o);
    for (int k = 0; k < 400; ++k) {
      const double t = k / 200.0;
      const Eigen::Matrix<double, 6, 1> m = s.Imu(t, kGravity);
      const Vector3d w = m.tail<3>();
      model.OnMeasurement(ImuMeasurement(FromSeconds(t), R_SB * (m.head<3>() + w.cross(w.cross(f.t_BS))), R_SB * w));
    }
    FakeContext ctx;
    const Time t_a = FromSeconds(0.3), t_b = FromSeconds(1.4);
    ctx.estimates[0] = s.State(ToSeconds(t_a));
    ctx.estimates[1] = s.State(ToSeconds(t_b));
    model.OnNewState({{0, 0}, t_a}, {{0, 1}, t_b}, ctx);
    const auto& imu = dynamic_cast<const ImuFactor&>(*ctx.added.at(0).residual);
    const std::optional<Vector3d> rate = model.AngularRate(FromSeconds(1.0), ctx.estimates[0]);
    EXPECT_TRUE(rate);
    if (with_frame && rate) EXPECT_LT((*rate - Vector3d(0, 0, 0.8)).norm(), 1e-12);
    return Vector9d(imu.UnwhitenedResidual(ctx.estimates[0], ctx.estimates[1]));
  };
  const Vector9d r = run(true);
  EXPECT_LT(r.segment<3>(0).norm(), 1e-9);  // the rate is constant: no ZOH error in rotation
  EXPECT_LT(r.segment<3>(3).norm(), 5e-3);
  EXPECT_LT(r.segment<3>(6).norm(), 2e-3);
  const Vector9d wrong = run(false);
  EXPECT_GT(wrong.segment<3>(0).norm(), 0.5);
  EXPECT_GT(wrong.segment<3>(3).norm(), 5.0);
}

TEST(ImuMotionModel, AngularRateIsTheHeldSampleMinusTheBias) {
  ImuMotionModel model(Options());
  model.OnMeasurement(ImuMeasurement(1000, Vector3d(0, 0, 9.81), Vector3d(0.1, 0.2, 0.3)));
  model.OnMeasurement(ImuMeasurement(2000, Vector3d(0, 0, 9.81), Vector3d(0.4, 0.5, 0.6)));
  NavState x;
  x.bg = Vector3d(0.01, 0.02, 0.03);
  EXPECT_FALSE(model.AngularRate(999, x));
  EXPECT_LT((*model.AngularRate(1500, x) - Vector3d(0.09, 0.18, 0.27)).norm(), 1e-15);
  EXPECT_LT((*model.AngularRate(2000, x) - Vector3d(0.39, 0.48, 0.57)).norm(), 1e-15);
  EXPECT_FALSE(model.AngularRate(2001, x));
}

}  // namespace
}  // namespace kestrel::imu
