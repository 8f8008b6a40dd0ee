#include <gtest/gtest.h>

#include "evaluation/trajectory_metrics.hpp"
#include "kestrel/error.hpp"
#include "kestrel/so3.hpp"
#include "truth_pose.hpp"

namespace kestrel {
namespace {

using test::TruthPose;

TEST(TruthTrack, InterpolatesPositionAttitudeAndVelocity) {
  TruthTrack t;
  for (int k = 0; k <= 10; ++k) {
    double s = 0.1 * k;
    t.Add(TruthPose(FromSeconds(s), Eigen::Vector3d(2 * s, 0, 1), Eigen::Quaterniond(so3::Exp(Eigen::Vector3d(0, 0, s)))));
  }
  auto x = t.At(FromSeconds(0.55));
  ASSERT_TRUE(x);
  EXPECT_NEAR(x->p_W.x(), 1.1, 1e-12);
  EXPECT_NEAR(x->v_W.x(), 2.0, 1e-9);
  EXPECT_NEAR(so3::Log(x->q_WB).z(), 0.55, 1e-9);
  EXPECT_FALSE(t.At(FromSeconds(1.01)));
  EXPECT_FALSE(t.At(FromSeconds(-0.01)));
}

TEST(TruthTrack, RejectsBadPoses) {
  TruthTrack t;
  t.Add(TruthPose(10, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()));
  EXPECT_THROW(t.Add(TruthPose(10, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity())), DataError);
  Measurement bad = TruthPose(20, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  bad.values[6] = 2.0;
  EXPECT_THROW(t.Add(bad), DataError);
}

TEST(TrajectoryMetrics, ClosedFormRmsAndMax) {
  TruthTrack t;
  for (int k = 0; k <= 4; ++k) t.Add(TruthPose(FromSeconds(k), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()));
  std::vector<EstimatedState> est;
  const double ex[] = {1, -1, 1, -1, 3};
  for (int k = 0; k <= 4; ++k) {
    NavState x;
    x.p_W = Eigen::Vector3d(ex[k], 0, 0);
    x.q_WB = Eigen::Quaterniond(so3::Exp(Eigen::Vector3d(0, 0, 0.1)));
    est.push_back({FromSeconds(k), x});
  }
  TrajectoryMetrics m = ComputeMetrics(est, t);
  EXPECT_EQ(m.samples, 5);
  EXPECT_NEAR(m.position_axes[0].rms, std::sqrt(13.0 / 5.0), 1e-12);
  EXPECT_NEAR(m.position_axes[0].max, 3.0, 1e-12);
  EXPECT_NEAR(m.position_3d.rms, std::sqrt(13.0 / 5.0), 1e-12);
  EXPECT_NEAR(m.attitude_rpy[2].rms, 0.1, 1e-9);
  EXPECT_NEAR(m.attitude_rpy[0].rms, 0.0, 1e-9);
  EXPECT_NEAR(m.attitude_angle.max, 0.1, 1e-9);
}

Measurement TruthPosition(Time t, const Eigen::Vector3d& p) {
  Measurement m;
  m.stamp = t;
  m.type = "position";
  m.topic = "/rtk";
  m.values = p;
  m.origin = "rtk.csv";
  return m;
}

TEST(TruthTrack, PositionOnlyTruthHasNoAttitude) {
  TruthTrack t;
  for (int k = 0; k <= 10; ++k) t.Add(TruthPosition(FromSeconds(0.1 * k), Eigen::Vector3d(0.2 * k, 0, 1)));
  EXPECT_FALSE(t.has_attitude());
  auto x = t.At(FromSeconds(0.55));
  ASSERT_TRUE(x);
  EXPECT_NEAR(x->p_W.x(), 1.1, 1e-12);
  EXPECT_NEAR(x->v_W.x(), 2.0, 1e-9);
  // One kind per track.
  EXPECT_THROW(t.Add(TruthPose(FromSeconds(2), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity())), DataError);
  // Attitude metrics are left out, position ones are as with a pose truth.
  std::vector<EstimatedState> est;
  for (int k = 0; k <= 10; ++k) {
    NavState e;
    e.p_W = Eigen::Vector3d(0.2 * k + 0.1, 0, 1);
    e.q_WB = Eigen::Quaterniond(so3::Exp(Eigen::Vector3d(0, 0, 1.0)));
    est.push_back({FromSeconds(0.1 * k), e});
  }
  const TrajectoryMetrics m = ComputeMetrics(est, t);
  EXPECT_FALSE(m.attitude);
  EXPECT_NEAR(m.position_3d.rms, 0.1, 1e-12);
  EXPECT_EQ(m.attitude_angle.max, 0.0);
}

/// A trajectory, and the same moved by p' = s R p + t (what an estimate in another frame looks like).
struct Moved {
  std::vector<NavState> truth, estimate;
};
Moved MakeMoved(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double s) {
  Moved out;
  for (int k = 0; k < 50; ++k) {
    NavState x;
    x.p_W = Eigen::Vector3d(std::cos(0.3 * k) * 5, std::sin(0.2 * k) * 3, 0.5 * std::sin(0.7 * k));
    x.v_W = Eigen::Vector3d(0.1 * k, -0.2, 0.3);
    x.q_WB = Eigen::Quaterniond(so3::Exp(Eigen::Vector3d(0.1, -0.2, 0.05 * k)));
    out.truth.push_back(x);
    NavState e = x;  // truth = s R e + t  =>  e = R^T (truth - t) / s
    e.p_W = R.transpose() * (x.p_W - t) / s;
    e.v_W = R.transpose() * x.v_W / s;
    e.q_WB = Eigen::Quaterniond(R.transpose()) * x.q_WB;
    out.estimate.push_back(e);
  }
  return out;
}

TEST(TrajectoryMetrics, AlignmentsRecoverTheTransformAndRemoveIt) {
  const Eigen::Matrix3d R = so3::FromRollPitchYaw(0.2, -0.1, 1.3);
  const Eigen::Matrix3d Rz = so3::FromRollPitchYaw(0, 0, 1.3);
  const Eigen::Vector3d t(4, -2, 0.7);
  struct Case {
    Alignment a;
    Eigen::Matrix3d R;
    double s;
  } cases[] = {{Alignment::kSe3, R, 1.0}, {Alignment::kSim3, R, 1.7}, {Alignment::kPosYaw, Rz, 1.0}};
  for (const auto& c : cases) {
    const Moved m = MakeMoved(c.R, t, c.s);
    MetricsAccumulator acc(c.a), none;
    for (std::size_t i = 0; i < m.truth.size(); ++i) {
      acc.Add(m.estimate[i], m.truth[i]);
      none.Add(m.estimate[i], m.truth[i]);
    }
    const TrajectoryMetrics g = acc.Get();
    EXPECT_EQ(g.alignment, c.a);
    EXPECT_LT(g.position_3d.max, 1e-9) << AlignmentName(c.a);
    EXPECT_LT(g.velocity_3d.max, 1e-9) << AlignmentName(c.a);
    EXPECT_LT(g.attitude_angle.max, 1e-9) << AlignmentName(c.a);
    EXPECT_LT((g.R_align - c.R).norm(), 1e-9) << AlignmentName(c.a);
    EXPECT_LT((g.t_align - t).norm(), 1e-9) << AlignmentName(c.a);
    EXPECT_NEAR(g.scale, c.s, 1e-9) << AlignmentName(c.a);
    EXPECT_GT(none.Get().position_3d.rms, 1.0);  // without it the frames differ
  }
  // SE(3) does not absorb a scale: the residual stays.
  const Moved scaled = MakeMoved(R, t, 1.2);
  MetricsAccumulator se3(Alignment::kSe3);
  for (std::size_t i = 0; i < scaled.truth.size(); ++i) se3.Add(scaled.estimate[i], scaled.truth[i]);
  EXPECT_GT(se3.Get().position_3d.rms, 0.1);
}

}  // namespace
}  // namespace kestrel
