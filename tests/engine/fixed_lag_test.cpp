// The fixed-lag smoother and its marginalisation against closed forms:
// - Marginalize() reproduces the Schur complement of a linear problem;
// - MarginalPrior's Jacobian matches numeric differentiation (quaternions too);
// - on a linear-Gaussian chain, the fixed-lag estimate and marginal covariance
//   of the newest state equal the batch ones (to 1e-9).
#include <gtest/gtest.h>

#include <ceres/sized_cost_function.h>

#include <Eigen/Dense>
#include <cstdlib>
#include <map>
#include <random>

#include "config/validate.hpp"
#include "estimation/batch_smoother.hpp"
#include "estimation/fixed_lag_smoother.hpp"
#include "estimation/marginalization.hpp"
#include "estimation/state_prior.hpp"
#include "graph/right_quaternion_manifold.hpp"
#include "graph/graph.hpp"
#include "kestrel/so3.hpp"
#include "pipeline/pipeline.hpp"

namespace kestrel {
namespace {

/// Tight tolerances: both estimators must reach the minimum of the quadratic.
Params TightSolver() {
  DiagnosticSink sink;
  config::Node node = config::ParseYaml(
      "function_tolerance: 1.0e-16\ngradient_tolerance: 1.0e-16\nparameter_tolerance: 1.0e-16\n"
      "initial_trust_region_radius: 1.0e12\n",
      "<test>");
  Params p = config::Validate(node, SolverSchema(), "solver", sink);
  sink.ThrowIfAny();
  return p;
}

/// A linear cost on two 3-vectors: r = A x1 + B x2 - c.
class LinearCost final : public ceres::SizedCostFunction<4, 3, 3> {
 public:
  LinearCost(Eigen::Matrix<double, 4, 3> A, Eigen::Matrix<double, 4, 3> B, Eigen::Vector4d c) : A_(A), B_(B), c_(c) {}
  bool Evaluate(double const* const* p, double* out, double** J) const override {
    Eigen::Map<const Eigen::Vector3d> x1(p[0]), x2(p[1]);
    Eigen::Map<Eigen::Vector4d> r(out);
    r = A_ * x1 + B_ * x2 - c_;
    using M43 = Eigen::Matrix<double, 4, 3, Eigen::RowMajor>;
    if (J && J[0]) {
      Eigen::Map<M43> j0(J[0]);
      j0 = A_;
    }
    if (J && J[1]) {
      Eigen::Map<M43> j1(J[1]);
      j1 = B_;
    }
    return true;
  }

 private:
  Eigen::Matrix<double, 4, 3> A_, B_;
  Eigen::Vector4d c_;
};

TEST(Marginalize, EqualsTheSchurComplementOfALinearProblem) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1);
  auto rnd = [&](auto& m) {
    for (int i = 0; i < m.rows(); ++i)
      for (int j = 0; j < m.cols(); ++j) m(i, j) = n(rng);
  };
  double x1[3] = {0.3, -0.2, 0.5}, x2[3] = {1.0, 2.0, -1.0}, x3[3] = {0.1, 0.1, 0.1};
  Eigen::Matrix<double, 4, 3> A, B, C, D;
  Eigen::Vector4d c1, c2;
  rnd(A), rnd(B), rnd(C), rnd(D), rnd(c1), rnd(c2);
  LinearCost f12(A, B, c1), f13(C, D, c2);  // x1 is removed; x2 and x3 are kept
  std::vector<LinearTerm> terms = {{&f12, nullptr, {x1, x2}}, {&f13, nullptr, {x1, x3}}};
  auto info = [](double* b) { return BlockInfo{b, 3, 3, false}; };
  MarginalizationResult m = Marginalize(terms, {x1}, info);
  ASSERT_TRUE(m.prior);
  EXPECT_EQ(m.marginalized_dims, 3);
  EXPECT_EQ(m.kept_dims, 6);
  // Closed form over [x1 | x2 x3].
  Eigen::Matrix<double, 8, 9> J = Eigen::Matrix<double, 8, 9>::Zero();
  J.block<4, 3>(0, 0) = A, J.block<4, 3>(0, 3) = B;
  J.block<4, 3>(4, 0) = C, J.block<4, 3>(4, 6) = D;
  Eigen::Matrix<double, 9, 1> x;
  x << x1[0], x1[1], x1[2], x2[0], x2[1], x2[2], x3[0], x3[1], x3[2];
  Eigen::Matrix<double, 8, 1> r;
  r << A * x.segment<3>(0) + B * x.segment<3>(3) - c1, C * x.segment<3>(0) + D * x.segment<3>(6) - c2;
  const Eigen::Matrix<double, 9, 9> H = J.transpose() * J;
  const Eigen::Matrix<double, 9, 1> b = -J.transpose() * r;
  const Eigen::Matrix3d Hmm_inv = H.topLeftCorner<3, 3>().inverse();
  const Eigen::Matrix<double, 6, 6> Hs = H.bottomRightCorner<6, 6>() - H.bottomLeftCorner<6, 3>() * Hmm_inv * H.topRightCorner<3, 6>();
  const Eigen::Matrix<double, 6, 1> bs = b.tail<6>() - H.bottomLeftCorner<6, 3>() * Hmm_inv * b.head<3>();
  const Eigen::MatrixXd& S = m.prior->S();
  const Eigen::VectorXd& r0 = m.prior->r0();
  EXPECT_LT((S.transpose() * S - Hs).norm(), 1e-9 * Hs.norm());
  EXPECT_LT((S.transpose() * r0 + bs).norm(), 1e-9 * (1 + bs.norm()));  // gradient of the prior = -b*
  // The prior's residual at its linearisation point is r0, and it is linear around it.
  std::vector<double*> params = m.prior->BlockPointers();
  Eigen::VectorXd res(m.prior->num_residuals());
  ASSERT_TRUE(m.prior->Evaluate(params.data(), res.data(), nullptr));
  EXPECT_LT((res - r0).norm(), 1e-12);
}

TEST(MarginalPrior, JacobianMatchesNumericOnQuaternionAndVectorBlocks) {
  double q[4], p[3] = {1, 2, 3};
  Eigen::Quaterniond q0 = so3::ExpQ(Eigen::Vector3d(0.3, -0.4, 0.2));
  q[0] = q0.x(), q[1] = q0.y(), q[2] = q0.z(), q[3] = q0.w();
  std::vector<BlockInfo> blocks = {{q, 4, 3, true}, {p, 3, 3, false}};
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  Eigen::MatrixXd S(6, 6);
  for (int i = 0; i < 36; ++i) S.data()[i] = n(rng);
  Eigen::VectorXd r0(6);
  for (int i = 0; i < 6; ++i) r0[i] = n(rng);
  MarginalPrior prior(blocks, S, r0);
  // Move away from the linearisation point, then differentiate in the tangent.
  Eigen::Quaterniond q1 = q0 * so3::ExpQ(Eigen::Vector3d(0.2, 0.1, -0.3));
  double qa[4] = {q1.x(), q1.y(), q1.z(), q1.w()}, pa[3] = {1.5, 1.0, 3.2};
  const double* params[2] = {qa, pa};
  Eigen::VectorXd r(6);
  Eigen::Matrix<double, 6, 4, Eigen::RowMajor> Jq;
  Eigen::Matrix<double, 6, 3, Eigen::RowMajor> Jp;
  double* jac[2] = {Jq.data(), Jp.data()};
  ASSERT_TRUE(prior.Evaluate(params, r.data(), jac));
  // The tangent path (graph/tangent_cost.hpp) gives the same residual and the
  // ambient Jacobian mapped to the tangent, without the lift.
  Eigen::VectorXd r_tangent(6);
  Eigen::Matrix<double, 6, 3, Eigen::RowMajor> Tq, Tp;
  double* tjac[2] = {Tq.data(), Tp.data()};
  ASSERT_TRUE(prior.EvaluateTangent(params, r_tangent.data(), tjac));
  EXPECT_EQ((r_tangent - r).norm(), 0.0);
  EXPECT_LT((Tp - Jp).norm(), 1e-14);
  RightQuaternionManifold manifold;
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> plus;
  manifold.PlusJacobian(qa, plus.data());
  const Eigen::Matrix<double, 6, 3> Jq_tangent = Jq * plus;
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[k] = h;
    Eigen::Quaterniond qp = q1 * so3::ExpQ(d), qm = q1 * so3::ExpQ(-d);
    double qpa[4] = {qp.x(), qp.y(), qp.z(), qp.w()}, qma[4] = {qm.x(), qm.y(), qm.z(), qm.w()};
    Eigen::VectorXd rp(6), rm(6);
    const double* pp[2] = {qpa, pa};
    const double* pm[2] = {qma, pa};
    prior.Evaluate(pp, rp.data(), nullptr);
    prior.Evaluate(pm, rm.data(), nullptr);
    EXPECT_LT(((rp - rm) / (2 * h) - Jq_tangent.col(k)).norm(), 1e-6) << "attitude column " << k;
    EXPECT_LT(((rp - rm) / (2 * h) - Tq.col(k)).norm(), 1e-6) << "tangent attitude column " << k;
    double ppa[3] = {pa[0], pa[1], pa[2]}, pma[3] = {pa[0], pa[1], pa[2]};
    ppa[k] += h, pma[k] -= h;
    const double* p2[2] = {qa, ppa};
    const double* m2[2] = {qa, pma};
    prior.Evaluate(p2, rp.data(), nullptr);
    prior.Evaluate(m2, rm.data(), nullptr);
    EXPECT_LT(((rp - rm) / (2 * h) - Jp.col(k)).norm(), 1e-6) << "position column " << k;
  }
}

/// Between consecutive states of a linear-Gaussian chain: constant velocity
/// p_j = p_i + v_i dt, v_j = v_i, constant biases and attitude.
class ChainFactor final : public StateResidual {
 public:
  explicit ChainFactor(double dt) : dt_(dt) {}
  int Dimension() const override { return 15; }
  int NumStates() const override { return 2; }
  bool Evaluate(const NavState* const* x, double* residual, double* const* J) const override {
    const NavState& a = *x[0];
    const NavState& b = *x[1];
    Eigen::Map<NavState::Tangent> r(residual);
    const Eigen::Vector3d dphi = so3::Log(a.q_WB.conjugate() * b.q_WB);
    r.segment<3>(0) = dphi / kSigmaR;
    r.segment<3>(3) = (b.p_W - a.p_W - a.v_W * dt_) / kSigmaP;
    r.segment<3>(6) = (b.v_W - a.v_W) / kSigmaV;
    r.segment<3>(9) = (b.ba - a.ba) / kSigmaB;
    r.segment<3>(12) = (b.bg - a.bg) / kSigmaB;
    if (!J) return true;
    const Eigen::Matrix3d Jr_inv = so3::RightJacobianInverse(dphi);
    const Eigen::Matrix3d Rab = (a.q_WB.conjugate() * b.q_WB).toRotationMatrix();
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    for (int k = 0; k < 2; ++k) {
      if (!J[k]) continue;
      Eigen::Map<NavState::Jacobian> M(J[k]);
      M.setZero();
      const double s = k == 0 ? -1.0 : 1.0;
      M.block<3, 3>(0, 0) = (k == 0 ? Eigen::Matrix3d(-Jr_inv * Rab.transpose()) : Jr_inv) / kSigmaR;
      M.block<3, 3>(3, 3) = s * I / kSigmaP;
      if (k == 0) M.block<3, 3>(3, 6) = -dt_ * I / kSigmaP;
      M.block<3, 3>(6, 6) = s * I / kSigmaV;
      M.block<3, 3>(9, 9) = s * I / kSigmaB;
      M.block<3, 3>(12, 12) = s * I / kSigmaB;
    }
    return true;
  }
  static constexpr double kSigmaR = 0.01, kSigmaP = 0.02, kSigmaV = 0.05, kSigmaB = 0.1;

 private:
  double dt_;
};

/// A position fix: r = (p - z) / sigma.
class PositionFix final : public StateResidual {
 public:
  PositionFix(Eigen::Vector3d z, double sigma) : z_(z), sigma_(sigma) {}
  int Dimension() const override { return 3; }
  int NumStates() const override { return 1; }
  bool Evaluate(const NavState* const* x, double* residual, double* const* J) const override {
    Eigen::Map<Eigen::Vector3d> r(residual);
    r = (x[0]->p_W - z_) / sigma_;
    if (J && J[0]) {
      Eigen::Map<Eigen::Matrix<double, 3, 15, Eigen::RowMajor>> M(J[0]);
      M.setZero();
      M.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity() / sigma_;
    }
    return true;
  }

 private:
  Eigen::Vector3d z_;
  double sigma_;
};

/// Dense joint information of every state (tangent, 15 per state) at the
/// current values, from the graph's factors.
Eigen::MatrixXd FullInformation(Graph& g) {
  const int n = static_cast<int>(g.States(0).size());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(15 * n, 15 * n);
  std::map<const double*, int> col;
  for (int i = 0; i < n; ++i) {
    StateBlocks& b = g.Blocks({0, i});
    for (int k = 0; k < 5; ++k) col[b.Block(k)] = 15 * i + 3 * k;
  }
  auto qinfo = [&](double* b) {
    const bool quaternion = col.at(b) % 15 == 0;
    return BlockInfo{b, quaternion ? 4 : 3, 3, quaternion};
  };
  for (auto& f : g.factors()) {
    LinearTerm t{f.cost.get(), nullptr, g.ParameterBlocks(f)};
    LinearizedTerm lt;
    EXPECT_TRUE(Linearize(t, qinfo, &lt));
    for (std::size_t a = 0; a < t.blocks.size(); ++a)
      for (std::size_t c = 0; c < t.blocks.size(); ++c)
        H.block<3, 3>(col.at(t.blocks[a]), col.at(t.blocks[c])) += lt.J[a].transpose() * lt.J[c];
  }
  return H;
}

/// A linear-Gaussian chain of 40 states 0.1 s apart: a prior on the first,
/// a ChainFactor between neighbours and a position fix on every third state.
/// The same factors go into the fixed-lag graph (in time order) and the batch.
struct Chain {
  static constexpr int kStates = 40;
  static constexpr double kDt = 0.1;
  struct Made {
    std::vector<int> states;
    std::shared_ptr<StateResidual> r;
    bool fix = false;
  };
  std::vector<Made> factors;
  std::vector<std::vector<int>> by_state;  ///< factor indices per newest state

  explicit Chain(unsigned seed) : by_state(kStates) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0, 1);
    NavState::Tangent prior_sigma;
    prior_sigma << 0.01, 0.01, 0.01, 0.5, 0.5, 0.5, 0.3, 0.3, 0.3, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2;
    factors.push_back({{0}, std::make_shared<StatePrior>(NavState(), prior_sigma)});
    by_state[0].push_back(0);
    for (int i = 0; i < kStates; ++i) {
      if (i > 0) {
        by_state[i].push_back(static_cast<int>(factors.size()));
        factors.push_back({{i - 1, i}, std::make_shared<ChainFactor>(kDt)});
      }
      if (i % 3 == 0) {
        Eigen::Vector3d z(0.5 * i * kDt + 0.1 * noise(rng), 0.1 * noise(rng), 1 + 0.1 * noise(rng));
        by_state[i].push_back(static_cast<int>(factors.size()));
        factors.push_back({{i}, std::make_shared<PositionFix>(z, 0.1), true});
      }
    }
  }
  /// Adds factor k to g: instance 1 for fixes (0 otherwise), stamped at its newest state.
  void Add(Graph& g, int k) const {
    GraphFactor gf;
    gf.cost = std::make_unique<StateCost>(factors[k].r, std::vector<StateCost::Slot>(factors[k].states.size()));
    for (int s : factors[k].states) gf.states.push_back({0, s});
    gf.instance = factors[k].fix ? 1 : 0;
    gf.stamp = FromSeconds(factors[k].states.back() * kDt);
    g.AddFactor(std::move(gf));
  }
  /// The batch over every factor: its newest state's estimate and marginal
  /// must equal the fixed-lag smoother's (to 1e-9).
  void ExpectNewestEqualsBatch(const Graph& fl, const FixedLagSmoother& smoother, const Params& solver) const {
    Graph batch;
    batch.AddBody("chain", false);
    for (int i = 0; i < kStates; ++i) batch.AddState(0, FromSeconds(i * kDt), NavState());
    for (std::size_t k = 0; k < factors.size(); ++k) Add(batch, static_cast<int>(k));
    BatchSmoother bs(solver);
    ASSERT_TRUE(bs.Solve(batch).usable);
    const NavState a = fl.Get({0, kStates - 1});
    const NavState b = batch.Get({0, kStates - 1});
    EXPECT_LT((a.p_W - b.p_W).norm(), 1e-9);
    EXPECT_LT((a.v_W - b.v_W).norm(), 1e-9);
    EXPECT_LT(so3::Log(a.q_WB.conjugate() * b.q_WB).norm(), 1e-9);
    const Eigen::MatrixXd P_batch = FullInformation(batch).inverse().bottomRightCorner(15, 15);
    const Eigen::MatrixXd& P_fl = smoother.NewestCovariance();
    ASSERT_EQ(P_fl.rows(), 15);
    EXPECT_LT((P_fl - P_batch).norm(), 1e-9 * P_batch.norm()) << "fixed-lag\n" << P_fl.diagonal().transpose()
                                                              << "\nbatch\n" << P_batch.diagonal().transpose();
  }
};

TEST(FixedLagSmoother, NewestStateOfALinearGaussianChainEqualsTheBatchMarginal) {
  const Chain chain(11);
  constexpr double kDt = Chain::kDt;
  Params solver = TightSolver();
  // Fixed lag: one update per state, window 1 s (10 states), a tight budget that converges.
  Graph fl;
  fl.AddBody("chain", false);
  FixedLagOptions o;
  o.window_s = 1.0;
  o.max_iterations = 50;
  o.covariance = true;
  FixedLagSmoother smoother(solver, o);
  for (int i = 0; i < Chain::kStates; ++i) {
    fl.AddState(0, FromSeconds(i * kDt), i == 0 ? NavState() : fl.Get({0, i - 1}));
    for (int k : chain.by_state[i]) chain.Add(fl, k);
    SolveReport r = smoother.Update(fl, FromSeconds(i * kDt));
    ASSERT_TRUE(r.usable) << r.message;
  }
  EXPECT_GT(smoother.marginalized_states(), 25);
  chain.ExpectNewestEqualsBatch(fl, smoother, solver);
}

// Sparse fixes stretch the window (FixedLagOptions::min_epochs): it reaches
// back to the third newest fix, so that updates every fourth state
// marginalise several states at once, one stamp at a time. The newest state's
// estimate and marginal must still equal the batch's, and the window must be
// exactly what the options say.
TEST(FixedLagSmoother, AWindowStretchedOverThreeFixesStillEqualsTheBatchMarginal) {
  const Chain chain(5);
  constexpr int kStates = Chain::kStates;
  constexpr double kDt = Chain::kDt;
  Params solver = TightSolver();
  Graph fl;
  fl.AddBody("chain", false);
  FixedLagOptions o;
  o.window_s = 0.15;  // alone: two states
  o.min_epochs = 3;
  o.max_window_s = 2.0;
  o.max_iterations = 50;
  o.covariance = true;
  FixedLagSmoother smoother(solver, o);
  smoother.SetEpochTest([](const GraphFactor& f) { return f.instance == 1; });
  std::vector<double> fixes_seen;
  for (int i = 0; i < kStates; ++i) {
    fl.AddState(0, FromSeconds(i * kDt), i == 0 ? NavState() : fl.Get({0, i - 1}));
    for (int k : chain.by_state[i]) {
      chain.Add(fl, k);
      if (chain.factors[k].fix) fixes_seen.push_back(i * kDt);
    }
    if (i % 4 != 3 && i != kStates - 1) continue;
    const Time t = FromSeconds(i * kDt);
    // The cutoff the options describe: t - window_s, moved back to the third
    // newest fix, not past t - max_window_s (until three fixes: t - max_window_s).
    const double reach = fixes_seen.size() >= 3 ? fixes_seen[fixes_seen.size() - 3] : i * kDt - 2.0;
    const double expected = std::min(i * kDt - 0.15, std::max(reach, i * kDt - 2.0));
    SolveReport r = smoother.Update(fl, t);
    ASSERT_TRUE(r.usable) << r.message;
    EXPECT_LE(std::llabs(static_cast<long long>(smoother.Cutoff(t) - FromSeconds(expected))), 2)  // ns rounding
        << "update at state " << i;
    // Every state before the cutoff has left (one stamp at a time), the rest are in the window.
    int first_live = 0;
    while (first_live * kDt < expected - 1e-9) ++first_live;
    EXPECT_EQ(smoother.window_states(), i - first_live + 1) << "update at state " << i;
  }
  EXPECT_GT(smoother.marginalized_states(), 25);
  chain.ExpectNewestEqualsBatch(fl, smoother, solver);
}

// A body without a motion model has its newest state held (FixedLagOptions::
// hold_newest) and each new state starts as a copy of the one before (as the
// Session initialises them). The held state must carry its predecessor's
// solved value: before, every new state copied an unsolved copy, back to the
// first state's value, and each update started 5 m (50 sigma) off.
TEST(FixedLagSmoother, AHeldNewestStateCarriesItsPredecessorsSolvedValue) {
  constexpr double kDt = 0.1;
  Graph g;
  g.AddBody("ugv", true);
  FixedLagOptions o;
  o.window_s = 1.0;
  o.hold_newest = {true};
  FixedLagSmoother smoother(TightSolver(), o);
  auto truth = [](int i) { return Eigen::Vector3d(5.0 + 0.05 * i, -3.0, 0.2); };
  for (int i = 0; i < 30; ++i) {
    g.AddState(0, FromSeconds(i * kDt), i == 0 ? NavState() : g.Get({0, i - 1}));
    GraphFactor gf;
    gf.cost = std::make_unique<StateCost>(std::make_shared<PositionFix>(truth(i), 0.1),
                                          std::vector<StateCost::Slot>(1));
    gf.states.push_back({0, i});
    g.AddFactor(std::move(gf));
    const SolveReport r = smoother.Update(g, FromSeconds(i * kDt));
    ASSERT_TRUE(r.usable) << r.message;
    if (i < 3) continue;
    // The only misfits at the start: the two states not yet solved lag the
    // motion by one and two steps (0.05 m, 0.1 m: cost 0.125 + 0.5).
    EXPECT_LT(r.initial_cost, 1.0) << "update " << i;
    EXPECT_LT((g.Get({0, i - 1}).p_W - truth(i - 1)).norm(), 1e-6) << "update " << i;
    EXPECT_EQ((g.Get({0, i}).p_W - g.Get({0, i - 1}).p_W).norm(), 0.0) << "update " << i;
  }
}

}  // namespace
}  // namespace kestrel
