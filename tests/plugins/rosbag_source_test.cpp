// The rosbag data source: bags written here with rosbag::Bag (one topic per
// supported message type) read back through the plugin, ordering across topics,
// every error case, the real robot_localization test1.bag, and a figure-of-eight
// round trip through `kestrel run` (CSV pipeline vs the same data in a bag).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float32.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Int32.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <tuple>

#include "config/validate.hpp"
#include "plugins/plugin_registry.hpp"
#include "open_source.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

constexpr std::uint32_t kSec = 1432235498;  // a ROS-epoch stamp: every nanosecond must survive

ros::Time RT(std::uint32_t sec, std::uint32_t nsec) { return ros::Time(sec, nsec); }
Time Ns(std::uint32_t sec, std::uint32_t nsec) { return Time(sec) * kNanosPerSecond + nsec; }
ros::Time FromNs(Time t) {
  return ros::Time(static_cast<std::uint32_t>(t / kNanosPerSecond), static_cast<std::uint32_t>(t % kNanosPerSecond));
}

std_msgs::Header Hdr(ros::Time stamp, const std::string& frame) {
  std_msgs::Header h;
  h.stamp = stamp;
  h.frame_id = frame;
  return h;
}

class RosbagSourceTest : public ::testing::Test {
 protected:
  void SetUp() override { registry_.Scan({KESTREL_BUNDLED_PLUGIN_DIR}); }

  std::unique_ptr<DataSource> Open(const std::string& yaml) {
    return test::OpenSource(registry_, "rosbag", dir_.File("p.yaml"), yaml);
  }

  std::vector<Measurement> ReadAll(const std::string& yaml) {
    auto s = Open(yaml);
    std::vector<Measurement> out;
    while (auto m = s->Next()) out.push_back(std::move(*m));
    return out;
  }

  std::string ErrorOf(const std::string& yaml) {
    try {
      auto s = Open(yaml);
      while (s->Next()) {
      }
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }

  static std::map<std::string, std::vector<Measurement>> ByTopic(const std::vector<Measurement>& ms) {
    std::map<std::string, std::vector<Measurement>> out;
    for (const auto& m : ms) out[m.topic].push_back(m);
    return out;
  }

  // One topic per supported ROS type (and a NavSatFix and an Int32 topic).
  // Receive time = header stamp + 5 ms.
  void WriteAllTypesBag(const std::string& path) {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Write);
    for (std::uint32_t i = 0; i < 2; ++i) {
      const std::uint32_t ns = 123456789 + i * 10000000;  // 1432235498.123456789, .133456789
      const ros::Time h = RT(kSec, ns), r = RT(kSec, ns + 5000000);
      sensor_msgs::Imu imu;
      imu.header = Hdr(h, "imu_link");
      imu.linear_acceleration.x = 0.1 + i;
      imu.linear_acceleration.y = -0.2;
      imu.linear_acceleration.z = 9.80665;
      imu.angular_velocity.x = 1e-3;
      imu.angular_velocity.y = -2e-3;
      imu.angular_velocity.z = 0.3 + i;
      for (int k = 0; k < 9; ++k) {
        imu.linear_acceleration_covariance[k] = k % 4 == 0 ? 0.01 : 0.001 * k;
        imu.angular_velocity_covariance[k] = k % 4 == 0 ? 4e-4 : 1e-5 * k;
      }
      if (i == 1) imu.angular_velocity_covariance[0] = -1;  // "not given": no covariance
      bag.write("/imu", r, imu);

      geometry_msgs::PointStamped pt;
      pt.header = Hdr(h, "map");
      pt.point.x = 1.25 + i;
      pt.point.y = -3.5;
      pt.point.z = 1e-7;
      bag.write("/point", r, pt);

      geometry_msgs::PoseStamped ps;
      ps.header = Hdr(h, "map");
      ps.pose.position.x = 10.1;
      ps.pose.position.y = 20.2 + i;
      ps.pose.position.z = -0.3;
      ps.pose.orientation.x = 0.0;
      ps.pose.orientation.y = 0.0;
      ps.pose.orientation.z = std::sin(0.3);
      ps.pose.orientation.w = std::cos(0.3);
      bag.write("/pose", r, ps);

      geometry_msgs::PoseWithCovarianceStamped pc;
      pc.header = Hdr(h, "map");
      pc.pose.pose = ps.pose;
      pc.pose.pose.position.x = 7.7 + i;
      for (int k = 0; k < 36; ++k) pc.pose.covariance[k] = 0.01 * (k + 1);
      bag.write("/posecov", r, pc);

      nav_msgs::Odometry od;
      od.header = Hdr(h, "odom");
      od.child_frame_id = "base_link";
      od.pose = pc.pose;
      od.pose.pose.position.y = -4.4 - i;
      od.twist.twist.linear.x = 0.5 + i;
      od.twist.twist.linear.y = 0.01;
      od.twist.twist.linear.z = -0.02;
      od.twist.twist.angular.z = 0.7;
      for (int k = 0; k < 36; ++k) od.twist.covariance[k] = 0.001 * (k + 1);
      bag.write("/odom", r, od);

      geometry_msgs::TwistStamped tw;
      tw.header = Hdr(h, "base_link");
      tw.twist.linear.x = -1.5;
      tw.twist.linear.y = 2.5 + i;
      tw.twist.linear.z = 0.125;
      bag.write("/twist", r, tw);

      sensor_msgs::Range rg;
      rg.header = Hdr(h, "sonar");
      rg.range = 2.75f + static_cast<float>(i);
      rg.min_range = 0.1f;
      rg.max_range = 10.0f;
      bag.write("/range", r, rg);

      std_msgs::Bool b;
      b.data = i == 0;
      bag.write("/flag", r, b);
      std_msgs::String s;
      s.data = i == 0 ? "HOVER" : "LAND";
      bag.write("/mode", r, s);
      std_msgs::Float64 f64;
      f64.data = 101325.125 + i;
      bag.write("/f64", r, f64);
      std_msgs::Float32 f32;
      f32.data = 1.1f + static_cast<float>(i);
      bag.write("/f32", r, f32);

      sensor_msgs::NavSatFix fix;
      fix.header = Hdr(h, "gps");
      fix.latitude = 42.375812;
      fix.longitude = -71.147395;
      fix.altitude = 7.3;
      bag.write("/fix", r, fix);
      std_msgs::Int32 n;
      n.data = 3;
      bag.write("/int", r, n);
    }
    bag.close();
  }

  test::TempDir dir_;
  PluginRegistry registry_;
};

TEST_F(RosbagSourceTest, EveryMessageTypeReadsBackExactly) {
  const std::string bag = dir_.File("all.bag");
  WriteAllTypesBag(bag);
  auto s = Open("file: all.bag\ntopics:\n"
                "  /imu: {type: imu, frame_id: imu_link}\n"
                "  /point: {type: position}\n"
                "  /pose: {type: pose}\n"
                "  /posecov: {type: pose}\n"
                "  /odom: {type: velocity, frame_id: base_link}\n"
                "  /twist: {type: velocity}\n"
                "  /range: {type: range}\n"
                "  /flag: {type: flag}\n"
                "  /mode: {type: mode}\n"
                "  /f64: {type: scalar}\n"
                "  /f32: {type: scalar}\n");
  auto topics = s->Topics();
  ASSERT_EQ(topics.size(), 11u);
  for (const auto& t : topics) EXPECT_EQ(t.origin, bag);
  std::vector<Measurement> all;
  while (auto m = s->Next()) all.push_back(std::move(*m));
  ASSERT_EQ(all.size(), 22u);
  for (std::size_t k = 1; k < all.size(); ++k) EXPECT_LE(all[k - 1].stamp, all[k].stamp);
  auto by = ByTopic(all);
  for (std::uint32_t i = 0; i < 2; ++i) {
    const Time h = Ns(kSec, 123456789 + i * 10000000), r = h + 5000000;
    const Measurement& imu = by["/imu"][i];
    EXPECT_EQ(imu.type, "imu");
    EXPECT_EQ(imu.stamp, h);
    EXPECT_EQ(imu.origin, bag + ":/imu#" + std::to_string(i));
    Eigen::VectorXd e(6);
    e << 0.1 + i, -0.2, 9.80665, 1e-3, -2e-3, 0.3 + i;
    EXPECT_EQ(imu.values, e);
    if (i == 0) {
      ASSERT_TRUE(imu.covariance);
      ASSERT_EQ(imu.covariance->rows(), 6);
      EXPECT_EQ((*imu.covariance)(0, 0), 0.01);
      EXPECT_EQ((*imu.covariance)(0, 1), 0.001);
      EXPECT_EQ((*imu.covariance)(1, 0), 0.001 * 3);
      EXPECT_EQ((*imu.covariance)(5, 5), 4e-4);
      EXPECT_EQ((*imu.covariance)(3, 4), 1e-5);
      EXPECT_EQ((*imu.covariance)(0, 3), 0.0);
    } else {
      EXPECT_FALSE(imu.covariance);
    }
    const Measurement& pt = by["/point"][i];
    EXPECT_EQ(pt.stamp, h);
    EXPECT_EQ(pt.values, Eigen::Vector3d(1.25 + i, -3.5, 1e-7));
    EXPECT_FALSE(pt.covariance);
    const Measurement& ps = by["/pose"][i];
    EXPECT_EQ(ps.type, "pose");
    Eigen::VectorXd pe(7);
    pe << 10.1, 20.2 + i, -0.3, 0.0, 0.0, std::sin(0.3), std::cos(0.3);
    EXPECT_EQ(ps.values, pe);
    const Measurement& pc = by["/posecov"][i];
    pe[0] = 7.7 + i;
    pe[1] = 20.2 + i;
    EXPECT_EQ(pc.values, pe);
    ASSERT_TRUE(pc.covariance);
    ASSERT_EQ(pc.covariance->rows(), 6);
    EXPECT_EQ((*pc.covariance)(0, 1), 0.01 * 2);
    EXPECT_EQ((*pc.covariance)(1, 0), 0.01 * 7);
    EXPECT_EQ((*pc.covariance)(5, 5), 0.01 * 36);
    const Measurement& od = by["/odom"][i];
    EXPECT_EQ(od.type, "velocity");
    EXPECT_EQ(od.values, Eigen::Vector3d(0.5 + i, 0.01, -0.02));
    ASSERT_TRUE(od.covariance);
    EXPECT_EQ(od.covariance->rows(), 3);
    EXPECT_EQ((*od.covariance)(2, 1), 0.001 * 14);
    EXPECT_EQ(by["/twist"][i].values, Eigen::Vector3d(-1.5, 2.5 + i, 0.125));
    EXPECT_EQ(by["/range"][i].type, "range");
    EXPECT_EQ(by["/range"][i].values[0], 2.75 + i);
    EXPECT_EQ(by["/range"][i].stamp, h);
    // No header: the receive time.
    EXPECT_EQ(by["/flag"][i].stamp, r);
    EXPECT_EQ(by["/flag"][i].values[0], i == 0 ? 1.0 : 0.0);
    EXPECT_EQ(by["/mode"][i].type, "mode");
    EXPECT_EQ(by["/mode"][i].label, i == 0 ? "HOVER" : "LAND");
    EXPECT_EQ(by["/mode"][i].values.size(), 0);
    EXPECT_EQ(by["/mode"][i].stamp, r);
    EXPECT_EQ(by["/f64"][i].values[0], 101325.125 + i);
    EXPECT_EQ(by["/f32"][i].values[0], static_cast<double>(1.1f + static_cast<float>(i)));
  }
}

TEST_F(RosbagSourceTest, OtherFieldsAndReceiveStamps) {
  WriteAllTypesBag(dir_.File("all.bag"));
  auto by = ByTopic(ReadAll("file: all.bag\nstamp: receive\ntopics:\n"
                            "  /pose: {type: position}\n"
                            "  /posecov: {type: position, stamp: header}\n"
                            "  /odom: {type: position, field: pose.pose.position}\n"));
  ASSERT_EQ(by.size(), 3u);
  EXPECT_EQ(by["/pose"][1].values, Eigen::Vector3d(10.1, 21.2, -0.3));
  EXPECT_EQ(by["/pose"][1].stamp, Ns(kSec, 133456789 + 5000000));  // receive
  EXPECT_EQ(by["/posecov"][0].stamp, Ns(kSec, 123456789));         // per-topic override
  EXPECT_EQ(by["/posecov"][0].values, Eigen::Vector3d(7.7, 20.2, -0.3));
  ASSERT_TRUE(by["/posecov"][0].covariance);
  EXPECT_EQ(by["/posecov"][0].covariance->rows(), 3);
  EXPECT_EQ((*by["/posecov"][0].covariance)(2, 2), 0.01 * 15);
  EXPECT_EQ(by["/odom"][1].values, Eigen::Vector3d(8.7, -5.4, -0.3));
  EXPECT_EQ(by["/odom"][1].type, "position");
  // A per-stream clock offset moves every stamp of that stream only.
  auto shifted = ByTopic(ReadAll("file: all.bag\ntopics:\n  /posecov: {type: position, time_offset_s: 0.25}\n"));
  EXPECT_EQ(shifted["/posecov"][0].stamp, Ns(kSec, 123456789) + 250000000);
  auto odom_pose = ByTopic(ReadAll("file: all.bag\ntopics:\n  /odom: {type: pose}\n"));
  EXPECT_EQ(odom_pose["/odom"][0].values.size(), 7);
  EXPECT_EQ(odom_pose["/odom"][0].covariance->rows(), 6);
}

// Two topics whose header stamps run 0.2 s apart while the bag is in receive order.
void WriteSkewedBag(const std::string& path, bool per_topic_backwards = false) {
  rosbag::Bag bag;
  bag.open(path, rosbag::bagmode::Write);
  for (int i = 0; i < 50; ++i) {
    const Time r = Ns(kSec, 0) + Time(i) * 20000000;  // 50 Hz receive
    geometry_msgs::PointStamped a, b;
    a.header.stamp = FromNs(r - 200000000);  // /a is 0.2 s late
    a.point.x = i;
    b.header.stamp = FromNs(r - 1000);
    b.point.x = -i;
    if (per_topic_backwards && i == 30) b.header.stamp = FromNs(r - 30000000);
    bag.write("/b", FromNs(r), b);
    bag.write("/a", FromNs(r + 1), a);
  }
  bag.close();
}

TEST_F(RosbagSourceTest, DeliversInStampOrderAcrossTopics) {
  WriteSkewedBag(dir_.File("skew.bag"));
  const std::string topics = "topics:\n  /a: {type: position}\n  /b: {type: position}\n";
  auto all = ReadAll("file: skew.bag\nreorder_window_s: 0.25\n" + topics);
  ASSERT_EQ(all.size(), 100u);
  for (std::size_t k = 1; k < all.size(); ++k) ASSERT_LE(all[k - 1].stamp, all[k].stamp) << k;
  auto by = ByTopic(all);
  ASSERT_EQ(by["/a"].size(), 50u);
  EXPECT_EQ(by["/a"][0].stamp, Ns(kSec, 0) - 200000000);
  EXPECT_EQ(by["/a"][49].values[0], 49.0);
  // By receive time, any window works: the bag's own order.
  auto rx = ReadAll("file: skew.bag\nstamp: receive\nreorder_window_s: 0\n" + topics);
  ASSERT_EQ(rx.size(), 100u);
  EXPECT_EQ(rx[0].topic, "/b");
  EXPECT_EQ(rx[1].topic, "/a");
  EXPECT_EQ(rx[1].stamp, Ns(kSec, 1));

  // A window shorter than the skew: the late topic is named, with its message index.
  std::string e = ErrorOf("file: skew.bag\nreorder_window_s: 0.1\n" + topics);
  EXPECT_NE(e.find(dir_.File("skew.bag") + ": topic '/a' message 6: stamp 1432235497.920000000 s arrives after a "
                                           "measurement of /b at 1432235497.999999000 s"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("increase reorder_window_s"), std::string::npos) << e;

  // A topic whose own stamps go back is refused, whatever the window.
  WriteSkewedBag(dir_.File("back.bag"), true);
  e = ErrorOf("file: back.bag\nreorder_window_s: 1\n" + topics);
  EXPECT_NE(e.find("topic '/b' message 30: stamp 1432235498.570000000 is not after the previous message's of this "
                   "topic (1432235498.579999000 s)"),
            std::string::npos)
      << e;
}

// Issue 12: reorder_window_s: 1e300 was accepted, FromSeconds gave INT64_MIN and the release
// test `stamp < newest - window` overflowed (UBSan: signed integer overflow in Next()). The
// window is now bounded (<= 86400 s) and the test is written as newest - stamp > window.
TEST_F(RosbagSourceTest, HugeReorderWindowIsRefusedNotOverflowed) {
  WriteSkewedBag(dir_.File("skew.bag"));
  const std::string topics = "topics:\n  /a: {type: position}\n  /b: {type: position}\n";
  for (const char* w : {"1e300", "1e10", "9223372037", "86400.001"}) {
    const std::string e = ErrorOf(std::string("file: skew.bag\nreorder_window_s: ") + w + "\n" + topics);
    EXPECT_NE(e.find("reorder_window_s"), std::string::npos) << w << ": " << e;
    EXPECT_NE(e.find("<= 86400"), std::string::npos) << w << ": " << e;
  }
  // The largest window holds the whole bag, then delivers it in stamp order.
  auto all = ReadAll("file: skew.bag\nreorder_window_s: 86400\n" + topics);
  ASSERT_EQ(all.size(), 100u);
  for (std::size_t k = 1; k < all.size(); ++k) ASSERT_LE(all[k - 1].stamp, all[k].stamp) << k;
}

TEST_F(RosbagSourceTest, ConfigurationErrorsNameTheBagAndTopic) {
  const std::string bag = dir_.File("all.bag");
  WriteAllTypesBag(bag);
  std::string e = ErrorOf("file: nope.bag\ntopics:\n  /imu: {type: imu}\n");
  EXPECT_NE(e.find("p.yaml:1:7: data.file: file not found: " + dir_.File("nope.bag")), std::string::npos) << e;

  e = ErrorOf("file: all.bag\ntopics:\n  /imu0: {type: imu}\n");
  EXPECT_NE(e.find("data.topics./imu0: topic '/imu0' is not in " + bag + "; the bag has: /f32 (std_msgs/Float32, 2 "
                   "messages), /f64 (std_msgs/Float64, 2 messages), /fix (sensor_msgs/NavSatFix, 2 messages)"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("/imu (sensor_msgs/Imu, 2 messages)"), std::string::npos) << e;

  e = ErrorOf("file: all.bag\ntopics:\n  /imu: {type: position}\n  /odom: {type: imu}\n");
  EXPECT_NE(e.find("data.topics./imu.type: topic '/imu' in " + bag +
                   " is sensor_msgs/Imu, which cannot produce position; it can produce: imu"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("nav_msgs/Odometry, which cannot produce imu; it can produce: pose, position, velocity"),
            std::string::npos)
      << e;  // both reported at once

  e = ErrorOf("file: all.bag\ntopics:\n  /odom: {type: velocity, field: twist.twist.angular}\n");
  EXPECT_NE(e.find("data.topics./odom.field: topic '/odom' in " + bag +
                   " is nav_msgs/Odometry: no field 'twist.twist.angular' for type velocity; fields: twist.twist.linear"),
            std::string::npos)
      << e;

  e = ErrorOf("file: all.bag\ntopics:\n  /int: {type: scalar}\n");
  EXPECT_NE(e.find("is std_msgs/Int32, which this source does not read; supported ROS types: sensor_msgs/Imu, "
                   "sensor_msgs/NavSatFix, geometry_msgs/PointStamped"),
            std::string::npos)
      << e;

  e = ErrorOf("file: all.bag\ntopics:\n  /fix: {type: position}\n");
  EXPECT_NE(e.find("is sensor_msgs/NavSatFix, which cannot produce position; it can produce: geodetic"),
            std::string::npos)
      << e;

  e = ErrorOf("file: all.bag\ntopics:\n  /imu: {type: imu, frame_id: base_link}\n");
  EXPECT_NE(e.find(bag + ": topic '/imu' message 0: header.frame_id is 'imu_link', expected 'base_link'"),
            std::string::npos)
      << e;
}

TEST_F(RosbagSourceTest, BadBagsAreDataErrorsNotCrashes) {
  const std::string yaml = "file: x.bag\ntopics:\n  /imu: {type: imu}\n";
  test::WriteText(dir_.File("x.bag"), "this is not a bag\n");
  std::string e = ErrorOf(yaml);
  EXPECT_NE(e.find(dir_.File("x.bag") + ": not a valid ROS bag: the file does not start with \"#ROSBAG V2.0\""),
            std::string::npos) << e;

  test::WriteText(dir_.File("x.bag"), "");
  e = ErrorOf(yaml);
  EXPECT_NE(e.find(dir_.File("x.bag") + ": not a valid ROS bag"), std::string::npos) << e;

  // Truncated to half its size (the index at the end is gone).
  WriteAllTypesBag(dir_.File("all.bag"));
  {
    std::string bytes = test::ReadText(dir_.File("all.bag"));
    std::ofstream out(dir_.File("x.bag"), std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  }
  e = ErrorOf(yaml);
  EXPECT_NE(e.find(dir_.File("x.bag") + ": "), std::string::npos) << e;
  EXPECT_NE(e.find("ROS bag"), std::string::npos) << e;

  // Every truncation length must give an error or data, never a crash.
  const std::string bytes = test::ReadText(dir_.File("all.bag"));
  for (std::size_t n = 0; n < bytes.size(); n += 97) {
    {
      std::ofstream out(dir_.File("x.bag"), std::ios::binary | std::ios::trunc);
      out.write(bytes.data(), static_cast<std::streamsize>(n));
    }
    ErrorOf(yaml);
  }
  // Corrupted bytes anywhere (headers, lengths, payloads, the index): an error or data, never a crash.
  for (std::size_t n = 0; n < bytes.size(); n += 101) {
    std::string bad = bytes;
    bad[n] = static_cast<char>(bad[n] ^ 0xA5);
    if (n + 1 < bad.size()) bad[n + 1] = static_cast<char>(0xFF);
    {
      std::ofstream out(dir_.File("x.bag"), std::ios::binary | std::ios::trunc);
      out.write(bad.data(), static_cast<std::streamsize>(bad.size()));
    }
    ErrorOf(yaml);
  }
}

// Issue 10: the duplicate policy of the csv source, per stream of a bag.
TEST_F(RosbagSourceTest, DuplicatePoliciesDropOrReplaceAndCount) {
  rosbag::Bag bag;
  bag.open(dir_.File("dup.bag"), rosbag::bagmode::Write);
  // Header stamps 1, 1 (an exact copy), 2, 2 (other values), 3.
  const double xs[] = {1, 1, 2, 5, 3};
  const std::uint32_t ts[] = {1, 1, 2, 2, 3};
  for (int i = 0; i < 5; ++i) {
    geometry_msgs::PointStamped p;
    p.header.stamp = RT(kSec + ts[i], 0);
    p.point.x = xs[i];
    bag.write("/p", RT(kSec + ts[i], static_cast<std::uint32_t>(i)), p);
  }
  bag.close();
  const std::string f = dir_.File("dup.bag");
  std::string e = ErrorOf("file: dup.bag\ntopics:\n  /p: {type: position}\n");
  EXPECT_NE(e.find(f + ": topic '/p' message 1: stamp 1432235499.000000000 is not after the previous message's of this "
                       "topic (1432235499.000000000 s): stamps of a topic must increase (an exact duplicate: "
                       "duplicates: drop_exact drops such messages, keep_last keeps the last)"), std::string::npos) << e;
  e = ErrorOf("file: dup.bag\ntopics:\n  /p: {type: position, duplicates: drop_exact}\n");
  EXPECT_NE(e.find("message 3: stamp 1432235500.000000000 is not after the previous message's of this topic "
                   "(1432235500.000000000 s): stamps of a topic must increase (the same stamp with other values: "
                   "duplicates: keep_last keeps the last message)"), std::string::npos) << e;
  auto s = Open("file: dup.bag\ntopics:\n  /p: {type: position, duplicates: keep_last}\n");
  std::vector<double> got;
  while (auto m = s->Next()) got.push_back(m->values[0]);
  EXPECT_EQ(got, (std::vector<double>{1, 5, 3}));
  EXPECT_EQ(s->Dropped().at("/p").at("duplicated stamp, an earlier message replaced (duplicates: keep_last)"), 2);
  // A message is released only once a later stamp has been read, so even with no reorder
  // window the earlier of two equal stamps is still queued when its duplicate comes.
  auto z = Open("file: dup.bag\nreorder_window_s: 0\ntopics:\n  /p: {type: position, duplicates: keep_last}\n");
  got.clear();
  while (auto m = z->Next()) got.push_back(m->values[0]);
  EXPECT_EQ(got, (std::vector<double>{1, 5, 3}));
}

TEST_F(RosbagSourceTest, NanInfAndUnsetStampsNameTheMessage) {
  rosbag::Bag bag;
  bag.open(dir_.File("bad.bag"), rosbag::bagmode::Write);
  for (std::uint32_t i = 0; i < 3; ++i) {
    geometry_msgs::PointStamped p;
    p.header.stamp = RT(kSec, i * 1000);
    p.point.y = i == 1 ? std::numeric_limits<double>::quiet_NaN() : 1.0;
    bag.write("/p", RT(kSec, i * 1000), p);
    sensor_msgs::Imu imu;
    imu.header.stamp = RT(kSec, i * 1000 + 1);
    imu.angular_velocity.z = i == 2 ? std::numeric_limits<double>::infinity() : 0.0;
    bag.write("/imu", RT(kSec, i * 1000 + 1), imu);
    geometry_msgs::PoseStamped ps;
    ps.header.stamp = RT(kSec, i * 1000 + 2);
    ps.pose.orientation.w = 1.0;
    if (i == 1) ps.pose.orientation.w = 0.0;  // an unset orientation
    bag.write("/pose", RT(kSec, i * 1000 + 2), ps);
    geometry_msgs::PointStamped z;  // header.stamp left 0
    bag.write("/zero", RT(kSec, i * 1000 + 3), z);
  }
  bag.close();
  const std::string f = dir_.File("bad.bag");
  std::string e = ErrorOf("file: bad.bag\ntopics:\n  /p: {type: position}\n");
  EXPECT_NE(e.find(f + ": topic '/p' message 1: field y (point) is nan (NaN/Inf not allowed)"), std::string::npos) << e;
  e = ErrorOf("file: bad.bag\ntopics:\n  /imu: {type: imu}\n");
  EXPECT_NE(e.find(f + ": topic '/imu' message 2: field wz (linear_acceleration+angular_velocity) is inf"),
            std::string::npos)
      << e;
  e = ErrorOf("file: bad.bag\ntopics:\n  /pose: {type: pose}\n");
  EXPECT_NE(e.find(f + ": topic '/pose' message 1: orientation is not a unit quaternion (norm 0.000000)"),
            std::string::npos)
      << e;
  e = ErrorOf("file: bad.bag\ntopics:\n  /zero: {type: position}\n");
  EXPECT_NE(e.find(f + ": topic '/zero' message 0: header.stamp is 0 (not set by the publisher); use `stamp: receive`"),
            std::string::npos)
      << e;
  EXPECT_EQ(ReadAll("file: bad.bag\ntopics:\n  /zero: {type: position, stamp: receive}\n").size(), 3u);
}

TEST_F(RosbagSourceTest, RealBagRobotLocalizationTest1) {
  const std::string bag = KESTREL_ROSBAG_TEST1_BAG;
  if (!std::filesystem::exists(bag)) GTEST_SKIP() << bag << " not found";
  for (const std::string stamp : {"header", "receive"}) {
    auto s = Open("file: " + bag + "\nstamp: " + stamp +
                  "\ntopics:\n  /imu/data: {type: imu, frame_id: imu_link}\n"
                  "  /husky_velocity_controller/odom: {type: velocity, frame_id: base_link}\n");
    std::map<std::string, long> count;
    std::optional<Time> first, prev;
    std::map<std::string, Time> prev_topic;
    double accel_sum = 0;
    while (auto m = s->Next()) {
      ++count[m->topic];
      if (!first) first = m->stamp;
      if (prev) ASSERT_LE(*prev, m->stamp) << m->origin;
      if (prev_topic.count(m->topic)) ASSERT_LT(prev_topic[m->topic], m->stamp) << m->origin;
      prev = prev_topic[m->topic] = m->stamp;
      ASSERT_TRUE(m->values.allFinite()) << m->origin;
      if (m->topic == "/imu/data") {
        ASSERT_EQ(m->values.size(), 6);
        accel_sum += m->values.head<3>().norm();
      }
    }
    EXPECT_EQ(count["/imu/data"], 11865);
    EXPECT_NEAR(accel_sum / double(count["/imu/data"]), 9.8, 0.3);  // mean specific force ~ gravity
    EXPECT_EQ(count["/husky_velocity_controller/odom"], 3952);
    ASSERT_TRUE(first);
    // SOURCE.md: the bag starts at 1432235498.03 (receive time); header stamps run a little earlier.
    EXPECT_NEAR(ToSeconds(*first - Time(1432235498) * kNanosPerSecond), 0.03, stamp == "receive" ? 0.01 : 0.1)
        << FormatSeconds(*first);
    if (stamp == "receive") EXPECT_EQ(*first, Time(1432235498025043042));
  }
  // One bag topic, two streams (rates and the device's attitude), and the GPS fixes as geodetic.
  {
    auto s = Open("file: " + bag + "\ntopics:\n  /imu/data: {type: imu}\n"
                  "  /imu/orientation: {ros_topic: /imu/data, type: orientation}\n  /fix: {type: geodetic}\n");
    std::map<std::string, long> count;
    std::map<std::string, Measurement> first;
    while (auto m = s->Next()) {
      if (!count[m->topic]++) first[m->topic] = *m;
    }
    EXPECT_EQ(count["/imu/data"], 11865);
    EXPECT_EQ(count["/imu/orientation"], 11865);
    EXPECT_EQ(count["/fix"], 989);
    EXPECT_EQ(first["/imu/data"].frame_id, "imu_link");
    EXPECT_EQ(first["/imu/orientation"].frame_id, "imu_link");
    EXPECT_EQ(first["/imu/orientation"].stamp, first["/imu/data"].stamp);
    EXPECT_NEAR(first["/imu/orientation"].values.norm(), 1.0, 1e-3);
    ASSERT_TRUE(first["/imu/orientation"].covariance);
    EXPECT_NEAR((*first["/imu/orientation"].covariance)(0, 0), 1.225e-3, 1e-9);  // SOURCE.md
    // SOURCE.md: starts at lat 42.375812, lon -71.147395, alt 7.3 m; covariance diag(0.81, 0.81, 3.24), type 1.
    const Measurement& fix = first["/fix"];
    EXPECT_NEAR(fix.values(0), 42.375812, 1e-6);
    EXPECT_NEAR(fix.values(1), -71.147395, 1e-6);
    EXPECT_NEAR(fix.values(2), 7.3, 0.05);
    ASSERT_TRUE(fix.covariance);
    EXPECT_NEAR((*fix.covariance)(2, 2), 3.24, 1e-9);
    EXPECT_EQ(fix.label, "sbas_fix");  // status 1 (STATUS_SBAS_FIX) throughout
    EXPECT_EQ(fix.frame_id, "");  // a fix is not in a sensor frame the engine checks
  }
  std::string e = ErrorOf("file: " + bag + "\ntopics:\n  /fix: {type: position}\n");
  EXPECT_NE(e.find("/fix' in " + bag + " is sensor_msgs/NavSatFix, which cannot produce position"), std::string::npos)
      << e;
  e = ErrorOf("file: " + bag + "\ntopics:\n  /o: {ros_topic: /imu/dat, type: orientation}\n");
  EXPECT_NE(e.find("data.topics./o.ros_topic: topic '/imu/dat' is not in " + bag), std::string::npos) << e;
  e = ErrorOf("file: " + bag + "\ntopics:\n  /odom: {type: velocity}\n");
  EXPECT_NE(e.find("the bag has: /fix (sensor_msgs/NavSatFix, 989 messages), /husky_velocity_controller/odom "
                   "(nav_msgs/Odometry, 3952 messages), /imu/data (sensor_msgs/Imu, 11865 messages)"),
            std::string::npos)
      << e;
}

// Reads a CSV topic through the csv plugin (exact ns stamps), for the round trip.
std::vector<Measurement> ReadCsvTopic(PluginRegistry& registry, const test::TempDir& dir, const std::string& csv,
                                      const std::string& type) {
  test::WriteText(dir.File("csv.yaml"), "topics:\n  /t: {file: " + csv + ", type: " + type + "}\n");
  const PluginDescriptor& d = registry.Get("csv").d();
  DiagnosticSink sink;
  Params p = config::Validate(config::LoadYamlFile(dir.File("csv.yaml")), d.schema, "data", sink, {"source"});
  sink.ThrowIfAny();
  auto s = d.make_source(SourceSetup{p});
  std::vector<Measurement> out;
  while (auto m = s->Next()) out.push_back(std::move(*m));
  return out;
}

std::vector<std::vector<std::string>> ReadRows(const std::string& path) {
  std::istringstream in(test::ReadText(path));
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> row;
    std::stringstream ls(line);
    std::string cell;
    while (ls >> cell) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

TEST_F(RosbagSourceTest, Figure8RoundTripThroughTheEngineMatchesCsv) {
  auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --seed 7 --duration 20 -o " + dir_.File("data"));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  // The bag: header stamp = receive time = the CSV stamp. The IMU messages' frame is 'imu',
  // or from message `switch_at` on 'imu_other' (a frame change in the middle of a recording).
  auto write_bag = [&](const std::string& path, std::size_t switch_at) {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Write);
    auto imu = ReadCsvTopic(registry_, dir_, dir_.File("data/imu.csv"), "imu");
    auto pos = ReadCsvTopic(registry_, dir_, dir_.File("data/position.csv"), "position");
    auto truth = ReadCsvTopic(registry_, dir_, dir_.File("data/truth.csv"), "pose");
    ASSERT_GT(imu.size(), 1000u);
    // Written in stamp order, as a recorder would; equal stamps in the CSV source's order
    // (topic name order), since the engine's result depends on the order of equal stamps.
    std::vector<std::tuple<Time, int, std::size_t>> order;  // stamp, topic, index
    for (std::size_t k = 0; k < imu.size(); ++k) order.emplace_back(imu[k].stamp, 0, k);
    for (std::size_t k = 0; k < pos.size(); ++k) order.emplace_back(pos[k].stamp, 1, k);
    for (std::size_t k = 0; k < truth.size(); ++k) order.emplace_back(truth[k].stamp, 2, k);
    std::sort(order.begin(), order.end());
    for (const auto& [t, topic, k] : order) {
      if (topic == 0) {
        sensor_msgs::Imu m;
        m.header = Hdr(FromNs(t), k >= switch_at ? "imu_other" : "imu");
        const auto& v = imu[k].values;
        m.linear_acceleration.x = v[0], m.linear_acceleration.y = v[1], m.linear_acceleration.z = v[2];
        m.angular_velocity.x = v[3], m.angular_velocity.y = v[4], m.angular_velocity.z = v[5];
        m.orientation_covariance[0] = -1;
        bag.write("/uav/imu", FromNs(t), m);
      } else if (topic == 1) {
        geometry_msgs::PointStamped m;
        m.header = Hdr(FromNs(t), "world");
        const auto& v = pos[k].values;
        m.point.x = v[0], m.point.y = v[1], m.point.z = v[2];
        bag.write("/uav/position", FromNs(t), m);
      } else {
        geometry_msgs::PoseStamped m;
        m.header = Hdr(FromNs(t), "world");
        const auto& v = truth[k].values;
        m.pose.position.x = v[0], m.pose.position.y = v[1], m.pose.position.z = v[2];
        m.pose.orientation.x = v[3], m.pose.orientation.y = v[4], m.pose.orientation.z = v[5];
        m.pose.orientation.w = v[6];
        bag.write("/uav/truth", FromNs(t), m);
      }
    }
    bag.close();
  };
  write_bag(dir_.File("figure8.bag"), std::numeric_limits<std::size_t>::max());
  // The bag variant of the example pipeline: its data section replaced.
  const std::string example = std::string(KESTREL_SOURCE_DIR) + "/examples/figure8/pipeline.yaml";
  std::string yaml = test::ReadText(example);
  const std::size_t a = yaml.find("\ndata:\n"), b = yaml.find("\nframe:");
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  yaml = yaml.substr(0, a) +
         "\ndata:\n  source: rosbag\n  file: figure8.bag\n  topics:\n"
         "    /uav/imu:      {type: imu}\n    /uav/position: {type: position}\n    /uav/truth:    {type: pose}\n" +
         yaml.substr(b);
  test::WriteText(dir_.File("pipeline_bag.yaml"), yaml);

  auto csv_run = test::RunCommand(std::string(KESTREL_BIN) + " run " + example + " --set data.dir=" +
                                  dir_.File("data") + " -o " + dir_.File("out_csv"));
  ASSERT_EQ(csv_run.exit_code, 0) << csv_run.output;
  // The bag's IMU messages say frame 'imu': the body frame is the IMU's (declared, as the engine asks).
  auto bag_run = test::RunCommand(std::string(KESTREL_BIN) + " run " + dir_.File("pipeline_bag.yaml") +
                                  " --set bodies.uav.frame=imu -o " + dir_.File("out_bag"));
  ASSERT_EQ(bag_run.exit_code, 0) << bag_run.output;

  // Without the body frame: found at set-up from the first message, at the key.
  auto no_frame = test::RunCommand(std::string(KESTREL_BIN) + " validate " + dir_.File("pipeline_bag.yaml"));
  EXPECT_NE(no_frame.exit_code, 0);
  EXPECT_NE(no_frame.output.find("bodies.uav.motion.topic: topic '/uav/imu': its first message's frame is 'imu', not "
                                 "the body frame uav"), std::string::npos) << no_frame.output;
  // A frame that changes in the middle: the run stops at the message.
  write_bag(dir_.File("switch.bag"), 500);
  auto switched = test::RunCommand(std::string(KESTREL_BIN) + " run " + dir_.File("pipeline_bag.yaml") +
                                   " --set data.file=" + dir_.File("switch.bag") + " --set bodies.uav.frame=imu -o " + dir_.File("out_sw"));
  EXPECT_NE(switched.exit_code, 0);
  EXPECT_NE(switched.output.find("switch.bag:/uav/imu#500: the message's frame is 'imu_other', not the body frame imu"),
            std::string::npos) << switched.output;

  auto ta = ReadRows(dir_.File("out_csv/trajectory_uav.tum"));
  auto tb = ReadRows(dir_.File("out_bag/trajectory_uav.tum"));
  ASSERT_GT(ta.size(), 100u);
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t k = 0; k < ta.size(); ++k) {
    ASSERT_EQ(ta[k].size(), 8u);
    ASSERT_EQ(tb[k].size(), 8u);
    EXPECT_EQ(ta[k][0], tb[k][0]) << "row " << k;  // the same stamps, as text
    for (int c = 1; c < 8; ++c) EXPECT_NEAR(std::stod(ta[k][c]), std::stod(tb[k][c]), 1e-9) << "row " << k;
  }
}

// The simulator's own bag (kestrel simulate, both outputs) and its CSV export give
// identical results through the study pipeline with every factor on: the same
// estimates, to the printed digit, and the same summary numbers.
TEST_F(RosbagSourceTest, StudyPipelineOnTheSimulatorsBagEqualsItsCsvExport) {
  const std::string src = KESTREL_SOURCE_DIR;
  auto sim = test::RunCommand(std::string(KESTREL_BIN) + " simulate " + src +
                              "/configs/scenarios/uav_ugv.yaml --csv --seed 6 --set duration=45 -o " +
                              dir_.File("sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string all = " --set factors.altimeter.enabled=true --set factors.hover.enabled=true"
                          " --set factors.velocity.enabled=true -q";
  auto csv_run = test::RunCommand(std::string(KESTREL_BIN) + " run " + src + "/configs/study/uav_ugv.yaml --set data.dir=" +
                                  dir_.File("sim") + all + " -o " + dir_.File("out_csv"));
  ASSERT_EQ(csv_run.exit_code, 0) << csv_run.output;
  auto bag_run = test::RunCommand(std::string(KESTREL_BIN) + " run " + src + "/configs/study/uav_ugv_bag.yaml --set data.file=" +
                                  dir_.File("sim/uav_ugv.bag") + all + " -o " + dir_.File("out_bag"));
  ASSERT_EQ(bag_run.exit_code, 0) << bag_run.output;
  for (const char* f : {"trajectory_uav.tum", "trajectory_ugv.tum", "states_uav.csv"}) {
    const std::string a = test::ReadText(dir_.File(std::string("out_csv/") + f));
    EXPECT_GT(a.size(), 1000u) << f;
    EXPECT_EQ(a, test::ReadText(dir_.File(std::string("out_bag/") + f))) << f;
  }
  auto metrics = [&](const std::string& out) {
    auto j = nlohmann::json::parse(test::ReadText(dir_.File(out + "/summary.json")));
    return j["bodies"]["uav"]["metrics"].dump() + j["factors"].dump();
  };
  EXPECT_EQ(metrics("out_csv"), metrics("out_bag"));
}

// kestrel-ros1-to-ros2 on a bag of every supported type: the rosbag2 source reads from the
// converted bag exactly the measurements the rosbag source reads from the original (the
// unsupported std_msgs/Int32 topic is left out and listed).
TEST_F(RosbagSourceTest, TheConverterToRos2KeepsEveryMeasurementExactly) {
  WriteAllTypesBag(dir_.File("all.bag"));
  auto conv = test::RunCommand(std::string(KESTREL_ROS1_TO_ROS2_BIN) + " " + dir_.File("all.bag") + " " + dir_.File("all2"));
  ASSERT_EQ(conv.exit_code, 0) << conv.output;
  EXPECT_NE(conv.output.find("left out /int: std_msgs/Int32"), std::string::npos) << conv.output;
  const std::string topics = "topics:\n"
                             "  /imu: {type: imu, frame_id: imu_link}\n"
                             "  /orientation: {ros_topic: /imu, type: orientation}\n"
                             "  /point: {type: position}\n"
                             "  /pose: {type: pose}\n"
                             "  /posecov: {type: pose}\n"
                             "  /odom: {type: velocity, frame_id: base_link}\n"
                             "  /twist: {type: velocity}\n"
                             "  /range: {type: range}\n"
                             "  /flag: {type: flag}\n"
                             "  /mode: {type: mode}\n"
                             "  /f64: {type: scalar}\n"
                             "  /f32: {type: scalar}\n"
                             "  /fix: {type: geodetic}\n";
  const auto ros1 = ReadAll("file: all.bag\n" + topics);
  auto s2 = test::OpenSource(registry_, "rosbag2", dir_.File("p2.yaml"), "file: all2\n" + topics);
  std::vector<Measurement> ros2;
  while (auto m = s2->Next()) ros2.push_back(std::move(*m));
  ASSERT_EQ(ros1.size(), 26u);
  ASSERT_EQ(ros2.size(), ros1.size());
  for (std::size_t k = 0; k < ros1.size(); ++k) {
    SCOPED_TRACE(ros1[k].origin);
    EXPECT_EQ(ros2[k].topic, ros1[k].topic);
    EXPECT_EQ(ros2[k].stamp, ros1[k].stamp);
    EXPECT_EQ(ros2[k].values, ros1[k].values);
    EXPECT_EQ(ros2[k].label, ros1[k].label);
    EXPECT_EQ(ros2[k].frame_id, ros1[k].frame_id);
    ASSERT_EQ(ros2[k].covariance.has_value(), ros1[k].covariance.has_value());
    if (ros1[k].covariance) EXPECT_EQ(*ros2[k].covariance, *ros1[k].covariance);
  }
}

// The real test1.bag (robot_localization), converted to ROS 2: its pipeline gives the same
// trajectory, byte for byte, from both sources.
TEST_F(RosbagSourceTest, TheRealTest1BagAsRos2GivesTheSameTrajectory) {
  const std::string bag = KESTREL_ROSBAG_TEST1_BAG;
  if (bag.empty() || !std::filesystem::exists(bag)) GTEST_SKIP() << "test1.bag not found (../shared/data)";
  auto conv = test::RunCommand(std::string(KESTREL_ROS1_TO_ROS2_BIN) + " " + bag + " " + dir_.File("t2"));
  ASSERT_EQ(conv.exit_code, 0) << conv.output;
  const std::string cfg = std::string(KESTREL_SOURCE_DIR) + "/configs/datasets/robot_localization_test1.yaml";
  auto a = test::RunCommand(std::string(KESTREL_BIN) + " run " + cfg + " --set data.file=" + bag + " -q -o " + dir_.File("o1"));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  auto b = test::RunCommand(std::string(KESTREL_BIN) + " run " + cfg + " --set data.source=rosbag2 --set data.file=" +
                            dir_.File("t2") + " -q -o " + dir_.File("o2"));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  for (const char* f : {"trajectory_husky.tum", "states_husky.csv"}) {
    const std::string one = test::ReadText(dir_.File(std::string("o1/") + f));
    EXPECT_GT(one.size(), 10000u) << f;
    EXPECT_EQ(one, test::ReadText(dir_.File(std::string("o2/") + f))) << f;
  }
}

}  // namespace
}  // namespace kestrel
