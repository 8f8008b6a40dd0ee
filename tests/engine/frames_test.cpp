// The pipeline's frames: section (pipeline/frames.*): the three ways to give a
// rotation agree, chains compose, and bad trees are errors that say where.
#include <gtest/gtest.h>

#include "config/config_node.hpp"
#include "kestrel/so3.hpp"
#include "pipeline/frames.hpp"

namespace kestrel {
namespace {

FrameTree Parse(const std::string& yaml, DiagnosticSink& sink, std::vector<std::string> bodies = {"base_link"}) {
  config::Node n = config::ParseYaml(yaml, "p.yaml");
  return FrameTree::Parse(n.Find("frames"), bodies, sink);
}

std::string Messages(const DiagnosticSink& sink) {
  std::string s;
  for (const auto& d : sink.diagnostics()) s += d.where.ToString() + ": " + d.key_path + ": " + d.message + "\n";
  return s;
}

TEST(Frames, RpyQuaternionAndMatrixAgree) {
  // The robot_localization test bag's IMU: static_transform_publisher 0 -0.3 0.52 -pi/2 0 pi/2 (yaw pitch roll).
  const Eigen::Matrix3d R = so3::FromRollPitchYaw(M_PI / 2, 0, -M_PI / 2);
  const Eigen::Quaterniond q(R);
  std::ostringstream y;
  y.precision(17);
  y << "frames:\n"
    << "  a: {parent: base_link, rotation_rpy_deg: [90, 0, -90], translation: [0, -0.3, 0.52]}\n"
    << "  b: {parent: base_link, rotation_quaternion: [" << q.x() << ", " << q.y() << ", " << q.z() << ", " << q.w()
    << "], translation: [0, -0.3, 0.52]}\n"
    << "  c: {parent: base_link, rotation_matrix: [" << R(0, 0) << ", " << R(0, 1) << ", " << R(0, 2) << ", " << R(1, 0)
    << ", " << R(1, 1) << ", " << R(1, 2) << ", " << R(2, 0) << ", " << R(2, 1) << ", " << R(2, 2)
    << "], translation: [0, -0.3, 0.52]}\n";
  DiagnosticSink sink;
  FrameTree tree = Parse(y.str(), sink);
  ASSERT_TRUE(sink.empty()) << Messages(sink);
  for (const char* f : {"a", "b", "c"}) {
    std::string why;
    auto sf = tree.Resolve(f, {"base_link"}, &why);
    ASSERT_TRUE(sf) << why;
    EXPECT_EQ(sf->body_frame, "base_link");
    EXPECT_LT((sf->R_BS() - R).norm(), 1e-12) << f;
    EXPECT_LT((sf->t_BS - Eigen::Vector3d(0, -0.3, 0.52)).norm(), 1e-15) << f;
  }
  // One axis by hand: Rz(-90) Rx(90) takes the IMU's x to base_link's -y.
  EXPECT_LT((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
}

TEST(Frames, ChainsCompose) {
  DiagnosticSink sink;
  FrameTree tree = Parse(
      "frames:\n"
      "  mount: {parent: base_link, rotation_rpy_deg: [0, 0, 90], translation: [1, 0, 0]}\n"
      "  gps:   {parent: mount, rotation_rpy_deg: [0, 0, 0], translation: [0, 2, 0.5]}\n"
      "  /imu:  {parent: mount, rotation_rpy_deg: [180, 0, 0]}\n",
      sink);
  ASSERT_TRUE(sink.empty()) << Messages(sink);
  std::string why;
  auto gps = tree.Resolve("gps", {"base_link"}, &why);
  ASSERT_TRUE(gps) << why;
  // mount's y is base_link's -x: (1, 0, 0) + Rz(90) (0, 2, 0.5) = (-1, 0, 0.5).
  EXPECT_LT((gps->t_BS - Eigen::Vector3d(-1, 0, 0.5)).norm(), 1e-12);
  auto imu = tree.Resolve("/imu", {"base_link"}, &why);  // tf1's leading slash is dropped
  ASSERT_TRUE(imu) << why;
  EXPECT_LT((imu->R_BS() - so3::FromRollPitchYaw(0, 0, M_PI / 2) * so3::FromRollPitchYaw(M_PI, 0, 0)).norm(), 1e-12);
  // A body frame is itself (identity); the second body of a between-instance is found.
  auto self = tree.Resolve("base_link", {"base_link"}, &why);
  ASSERT_TRUE(self);
  EXPECT_FALSE(self->HasRotation());
  EXPECT_FALSE(self->HasLeverArm());
  auto second = tree.Resolve("gps", {"other", "base_link"}, &why);
  ASSERT_TRUE(second) << why;
  EXPECT_EQ(second->body, 1);
}

TEST(Frames, UndeclaredFrameSaysWhatToDeclare) {
  DiagnosticSink sink;
  FrameTree tree = Parse("frames:\n  imu_link: {parent: base_link}\n", sink, {"base_link", "ugv"});
  std::string why;
  EXPECT_FALSE(tree.Resolve("imu_lnk", {"base_link"}, &why));
  EXPECT_NE(why.find("no frame named 'imu_lnk' (did you mean 'imu_link'?)"), std::string::npos) << why;
  EXPECT_NE(why.find("frames.imu_lnk: {parent: "), std::string::npos) << why;
  EXPECT_FALSE(tree.Resolve("imu_link", {"ugv"}, &why));
  EXPECT_NE(why.find("a body this instance does not act on"), std::string::npos) << why;
}

TEST(Frames, BadTreesAreErrorsWithTheirPlace) {
  DiagnosticSink sink;
  Parse(
      "frames:\n"
      "  a: {parent: b}\n"
      "  b: {parent: a}\n"
      "  c: {parent: base_lnk}\n"
      "  d: {parent: base_link, rotation_quaternion: [0, 0, 0, 2]}\n"
      "  e: {parent: base_link, rotation_matrix: [1, 0, 0, 0, 1, 0, 0, 0, -1]}\n"
      "  f: {parent: base_link, rotation_rpy_deg: [0, 0, 1], rotation_quaternion: [0, 0, 0, 1]}\n"
      "  base_link: {parent: c}\n"
      "  g: {parent: base_link, rotation_rpy_deg: [0, 0]}\n"
      "  h: {parent: base_link, translation_m: [0, 0, 1]}\n",
      sink);
  const std::string all = Messages(sink);
  EXPECT_NE(all.find("p.yaml:2:6: frames.a.parent: transform cycle: a -> b -> a"), std::string::npos) << all;
  EXPECT_NE(all.find("frames.c.parent: no frame named 'base_lnk' (did you mean 'base_link'?)"), std::string::npos) << all;
  EXPECT_NE(all.find("frames.d.rotation_quaternion: not a unit quaternion: its norm is 2"), std::string::npos) << all;
  EXPECT_NE(all.find("frames.e.rotation_matrix: not a rotation: its determinant is -1"), std::string::npos) << all;
  EXPECT_NE(all.find("frames.f: give one of rotation_rpy_deg, rotation_quaternion, rotation_matrix, not 2"),
            std::string::npos) << all;
  EXPECT_NE(all.find("frames.base_link: 'base_link' is a body's frame"), std::string::npos) << all;
  EXPECT_NE(all.find("frames.g.rotation_rpy_deg"), std::string::npos) << all;
  EXPECT_NE(all.find("frames.h.translation_m: unknown key"), std::string::npos) << all;
}

TEST(Frames, TypedQuaternionsAreNormalised) {
  DiagnosticSink sink;
  FrameTree tree = Parse("frames:\n  a: {parent: base_link, rotation_quaternion: [0, 0, 0.7071, 0.7071]}\n", sink);
  ASSERT_TRUE(sink.empty()) << Messages(sink);
  std::string why;
  auto a = tree.Resolve("a", {"base_link"}, &why);
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->q_BS.norm(), 1.0, 1e-15);
  EXPECT_LT((a->R_BS() - so3::FromRollPitchYaw(0, 0, M_PI / 2)).norm(), 1e-12);
}

}  // namespace
}  // namespace kestrel
