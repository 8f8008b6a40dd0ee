// Long fixed-lag runs hold no history: the trajectories are written as their
// states become final (io/trajectory_archive.hpp), the truth is kept only
// around the states still to be compared, and the graph lets its oldest
// states and factors go. Each of these must give exactly what holding
// everything gave.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "evaluation/trajectory_metrics.hpp"
#include "graph/graph.hpp"
#include "io/trajectory_archive.hpp"
#include "kestrel/so3.hpp"
#include "truth_pose.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

using test::TruthPose;

/// A curved path sampled at 100 Hz, and estimates at 10 Hz off it by noise.
struct Path {
  std::vector<Measurement> truth;
  std::vector<RecordedState> estimates;
  Path() {
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 0.05);
    for (int k = 0; k <= 2000; ++k) {
      const double s = 0.01 * k;
      truth.push_back(TruthPose(FromSeconds(s), Eigen::Vector3d(std::sin(s), std::cos(0.5 * s), 0.1 * s),
                           Eigen::Quaterniond(so3::Exp(Eigen::Vector3d(0.1 * s, 0.0, 0.3 * s)))));
    }
    for (int k = 0; k <= 200; ++k) {
      const double s = 0.1 * k + 0.003;  // between truth samples
      RecordedState r;
      r.stamp = FromSeconds(s);
      r.x.p_W = Eigen::Vector3d(std::sin(s) + n(rng), std::cos(0.5 * s) + n(rng), 0.1 * s + n(rng));
      r.x.v_W = Eigen::Vector3d(n(rng), n(rng), n(rng));
      r.x.q_WB = Eigen::Quaterniond(so3::Exp(Eigen::Vector3d(0.1 * s + n(rng), n(rng), 0.3 * s + n(rng))));
      r.sigma = NavState::Tangent::Constant(0.05);
      r.pose_cov = Eigen::MatrixXd::Identity(6, 6) * 0.0025;
      estimates.push_back(r);
    }
  }
};

TEST(TruthTrack, DroppingOldSamplesChangesNoLaterInterpolation) {
  Path path;
  TruthTrack full, trimmed;
  for (const auto& m : path.truth) {
    full.Add(m);
    trimmed.Add(m);
  }
  trimmed.DropBefore(FromSeconds(7.004));
  EXPECT_LT(trimmed.size(), full.size() - 690);
  for (double s : {7.004, 7.01, 7.015, 9.999, 19.995, 20.0}) {
    auto a = full.At(FromSeconds(s)), b = trimmed.At(FromSeconds(s));
    ASSERT_TRUE(a && b) << s;
    EXPECT_EQ(a->p_W, b->p_W) << s;
    EXPECT_EQ(a->v_W, b->v_W) << s;
    EXPECT_EQ(a->q_WB.coeffs(), b->q_WB.coeffs()) << s;
  }
}

TEST(TruthTrack, SettledOnceTwoLaterSamplesExist) {
  TruthTrack t;
  for (int k = 0; k < 3; ++k) t.Add(TruthPose(FromSeconds(k), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()));
  EXPECT_TRUE(t.Settled(FromSeconds(0.5)));
  EXPECT_FALSE(t.Settled(FromSeconds(1.0)));  // At(1) reads sample 2 for its velocity; sample 3 may come
  EXPECT_FALSE(t.Settled(FromSeconds(2.5)));
}

/// Feeds the estimates and the truth interleaved in time, as a run delivers
/// them, with the truth trimmed behind the recorder as the session does.
void Record(const Path& path, TrajectoryRecorder& rec) {
  TruthTrack truth;
  std::size_t next = 0;
  for (const auto& e : path.estimates) {
    while (next < path.truth.size() && path.truth[next].stamp <= e.stamp) truth.Add(path.truth[next++]);
    rec.Add(e);
    rec.Settle(truth, false);
    truth.DropBefore(rec.OldestPending());
  }
  while (next < path.truth.size()) truth.Add(path.truth[next++]);
  rec.Settle(truth, true);
}

TEST(TrajectoryRecorder, StreamedMetricsAndNeesEqualThoseAgainstTheWholeTruth) {
  Path path;
  TrajectoryRecorder rec({"uav", true, true, true, true, true}, "");
  Record(path, rec);
  TruthTrack truth;
  for (const auto& m : path.truth) truth.Add(m);
  std::vector<EstimatedState> est;
  double nees = 0;
  for (const auto& e : path.estimates) {
    est.push_back({e.stamp, e.x});
    auto xt = truth.At(e.stamp);
    if (!xt) continue;  // the last estimate is after the truth's end
    Eigen::Matrix<double, 6, 1> d;
    d << so3::Log(e.x.q_WB.conjugate() * xt->q_WB), xt->p_W - e.x.p_W;
    nees += d.squaredNorm() / 0.0025;
  }
  const TrajectoryMetrics a = ComputeMetrics(est, truth), b = rec.metrics().Get();
  EXPECT_EQ(a.samples, 200);
  EXPECT_EQ(b.samples, a.samples);
  EXPECT_DOUBLE_EQ(b.position_3d.rms, a.position_3d.rms);
  EXPECT_DOUBLE_EQ(b.position_3d.max, a.position_3d.max);
  EXPECT_DOUBLE_EQ(b.velocity_3d.rms, a.velocity_3d.rms);  // the velocity's central differences
  EXPECT_DOUBLE_EQ(b.attitude_rpy[2].rms, a.attitude_rpy[2].rms);
  EXPECT_EQ(rec.nees_samples(), 200);
  EXPECT_EQ(rec.nees_dimension(), 6);
  EXPECT_NEAR(rec.nees_sum(), nees, 1e-9 * nees);
}

TEST(TrajectoryRecorder, StreamedFilesEqualTheInMemoryOnesAndAppearOnlyOnCommit) {
  Path path;
  test::TempDir dir;
  const std::string streamed = dir.File("streamed"), memory = dir.File("memory");
  std::filesystem::create_directories(streamed);
  test::WriteText(streamed + "/trajectory_uav.tum", "the run before\n");
  {
    TrajectoryRecorder s({"uav", true, true, true, true, true}, streamed);
    TrajectoryRecorder m({"uav", true, true, true, true, true}, "");
    Record(path, s);
    Record(path, m);
    // Before the commit the folder holds the run before's file and this run's pending ones.
    EXPECT_EQ(test::ReadText(streamed + "/trajectory_uav.tum"), "the run before\n");
    s.Commit(streamed);
    m.Commit(memory);
  }
  for (const char* f : {"/trajectory_uav.tum", "/states_uav.csv"}) {
    const std::string a = test::ReadText(streamed + f);
    EXPECT_EQ(a, test::ReadText(memory + f)) << f;
    EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), std::string(f).find(".csv") != std::string::npos ? 202 : 201);
  }
  for (const auto& e : std::filesystem::directory_iterator(streamed))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(TrajectoryRecorder, AFailedRunLeavesTheFilesBeforeItAndNoPendingOnes) {
  Path path;
  test::TempDir dir;
  const std::string out = dir.File("out");
  std::filesystem::create_directories(out);
  test::WriteText(out + "/trajectory_uav.tum", "the run before\n");
  {
    TrajectoryRecorder s({"uav", true, true, false, false, true}, out);
    Record(path, s);
  }  // destroyed without a commit: the run failed
  EXPECT_EQ(test::ReadText(out + "/trajectory_uav.tum"), "the run before\n");
  EXPECT_FALSE(std::filesystem::exists(out + "/states_uav.csv"));
  for (const auto& e : std::filesystem::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

class Between final : public StateResidual {
 public:
  int Dimension() const override { return 3; }
  int NumStates() const override { return 2; }
  bool Evaluate(const NavState* const* x, double* r, double* const*) const override {
    Eigen::Map<Eigen::Vector3d> out(r);
    out = x[1]->p_W - x[0]->p_W;
    return true;
  }
};

TEST(Graph, RetiredStatesAndFactorsLeaveButIndicesStay) {
  Graph g;
  const int b = g.AddBody("uav", false);
  for (int k = 0; k < 10; ++k) g.AddState(b, FromSeconds(k), NavState());
  for (int k = 0; k + 1 < 10; ++k) {
    GraphFactor f;
    f.cost = std::make_unique<StateCost>(std::make_shared<Between>(), std::vector<StateCost::Slot>(2));
    f.states = {StateRef{b, k}, StateRef{b, k + 1}};
    g.AddFactor(std::move(f));
  }
  g.Blocks(StateRef{b, 7}).p[0] = 7.0;
  g.RetireStates(b, 4);
  const StateList& st = g.States(b);
  EXPECT_EQ(st.size(), 10u);
  EXPECT_EQ(st.first(), 4u);
  EXPECT_EQ(st.front().ref.index, 4);
  EXPECT_EQ(std::distance(st.begin(), st.end()), 6);
  EXPECT_EQ(st[7].stamp, FromSeconds(7));
  EXPECT_THROW(st[3], std::out_of_range);
  EXPECT_THROW(g.Get(StateRef{b, 3}), std::out_of_range);
  EXPECT_EQ(g.Get(StateRef{b, 7}).p_W.x(), 7.0);
  EXPECT_EQ(g.TangentDimension(), 10 * NavState::kTangentDim);  // every state ever estimated
  // A time before the oldest state still here names a retired one.
  EXPECT_EQ(g.StateAtOrBefore(b, FromSeconds(2.5)), 3);
  EXPECT_EQ(g.StateAtOrBefore(b, FromSeconds(5.5)), 5);
  EXPECT_EQ(g.StateAtOrBefore(b, FromSeconds(-1)), -1);
  // Factors leave only once released, oldest first, and below the limit.
  for (int k = 0; k < 4; ++k) g.factor(k).cost.reset();
  g.factor(5).cost.reset();
  g.RetireFactors(3);
  EXPECT_EQ(g.FirstFactor(), 3u);
  g.RetireFactors(9);
  EXPECT_EQ(g.FirstFactor(), 4u);  // factor 4 is still in use
  EXPECT_EQ(g.NumFactors(), 9u);
  EXPECT_EQ(g.factor(4).states[0].index, 4);
  EXPECT_THROW(g.factor(2), std::out_of_range);
}

}  // namespace
}  // namespace kestrel
