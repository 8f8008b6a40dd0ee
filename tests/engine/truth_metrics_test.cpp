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

}  // namespace
}  // namespace kestrel
