// The simulator's writers (examples/uav_ugv): a small SimData with every stream
// kind, written as CSV and as a ROS bag and read back through the csv and rosbag
// data sources exactly as a pipeline would; the bag's ROS-only fields (seq,
// receive time, Range limits, covariances) read with rosbag directly; failures
// that must name the file and leave nothing behind.
#include <gtest/gtest.h>

#if KESTREL_TEST_HAVE_ROSBAG
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/Range.h>
#include <std_msgs/Header.h>
#endif

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "bag_writer.hpp"
#include "csv_writer.hpp"
#include "open_source.hpp"
#include "plugins/plugin_registry.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

namespace fs = std::filesystem;
using sim::SimData;

/// True when a writer's temporary file of `path` (`path.tmp.<pid>`) is left beside it.
bool TemporaryLeftBeside(const std::string& path) {
  const fs::path p(path);
  std::error_code ec;
  if (!fs::is_directory(p.parent_path(), ec)) return false;
  const std::string prefix = p.filename().string() + ".tmp";
  for (const auto& e : fs::directory_iterator(p.parent_path(), ec))
    if (e.path().filename().string().rfind(prefix, 0) == 0) return true;
  return false;
}
using sim::SimStream;
using sim::StreamKind;

constexpr Time kT0 = 100'000'000'123;  // 100.000000123 s: every nanosecond must survive
constexpr int kSamples = 4;

// Values with all 17 significant digits in use; quaternions unit, flags 0/1.
Eigen::VectorXd Sample(StreamKind kind, int stream, int i) {
  Eigen::VectorXd v(sim::ValueCount(kind));
  for (Eigen::Index k = 0; k < v.size(); ++k) v[k] = std::sin(1.0 + 0.37 * i + 1.3 * k + 0.11 * stream) * (1.0 + k);
  if (kind == StreamKind::kPose || kind == StreamKind::kOdometry) v.segment<4>(3).normalize();
  if (kind == StreamKind::kRange) v[0] = 2.0 + v[0];
  if (kind == StreamKind::kFlag) v[0] = i % 2;
  return v;
}

SimStream MakeStream(const std::string& name, const std::string& topic, StreamKind kind, const std::string& frame) {
  SimStream s;
  s.name = name;
  s.topic = topic;
  s.kind = kind;
  s.frame_id = frame;
  return s;
}

// One stream of every kind (plus a bag-only one); each stream has its own rate,
// all start at kT0 (equal stamps across topics).
SimData MakeData() {
  SimData d;
  d.streams.push_back(MakeStream("uav_imu", "/uav/imu", StreamKind::kImu, "uav/imu"));
  d.streams.back().sigma = 0.02;
  d.streams.back().sigma2 = 0.002;
  d.streams.push_back(MakeStream("uav_truth", "/uav/truth", StreamKind::kPose, "world"));
  d.streams.push_back(MakeStream("ugv_odom", "/ugv/odom", StreamKind::kOdometry, "world"));
  d.streams.back().child_frame_id = "ugv/base_link";
  d.streams.back().sigma = 0.1;
  d.streams.push_back(MakeStream("lidar", "/ugv/lidar/uav", StreamKind::kPosition, "world"));
  d.streams.push_back(MakeStream("uwb", "/uwb/range", StreamKind::kRange, "uwb"));
  d.streams.back().radiation_type = 1;
  d.streams.back().field_of_view = 3.14159;
  d.streams.back().min_range = 0.2;
  d.streams.back().max_range = 50.0;
  d.streams.push_back(MakeStream("vo_velocity", "/uav/vo/velocity", StreamKind::kVelocity, "uav/body"));
  d.streams.push_back(MakeStream("hover", "/uav/autopilot/hover", StreamKind::kFlag, ""));
  d.streams.push_back(MakeStream("uav_truth_bias", "/uav/truth/bias", StreamKind::kBias, ""));
  d.streams.back().in_bag = false;
  d.streams.push_back(MakeStream("bag_only", "/uav/bag_only", StreamKind::kVelocity, "world"));
  d.streams.back().in_csv = false;
  for (std::size_t k = 0; k < d.streams.size(); ++k)
    for (int i = 0; i < kSamples; ++i)
      d.streams[k].Add(kT0 + i * (5'000'001 + 1'000'000 * static_cast<Time>(k)),
                       Sample(d.streams[k].kind, static_cast<int>(k), i));
  d.annotations.push_back({"hover_windows", {{kT0, kT0 + 7'000'000'001}, {kT0 + 9'500'000'000, kT0 + 10'000'000'000}}});
  return d;
}

const SimStream& Find(const SimData& d, const std::string& name) {
  for (const auto& s : d.streams)
    if (s.name == name) return s;
  throw std::runtime_error("no stream " + name);
}

class SimWritersTest : public ::testing::Test {
 protected:
  void SetUp() override { registry_.Scan({KESTREL_BUNDLED_PLUGIN_DIR}); }

  std::map<std::string, std::vector<Measurement>> ReadAll(const std::string& plugin, const std::string& yaml) {
    auto source = test::OpenSource(registry_, plugin, dir_.File(plugin + ".yaml"), yaml);
    std::map<std::string, std::vector<Measurement>> out;
    while (auto m = source->Next()) out[m->topic].push_back(std::move(*m));
    return out;
  }

  // Each sample of `s` against the measurements of one topic: exact stamps, and
  // the leading tol.size() values of each sample within tol[k] (0: equal).
  static void ExpectSame(const SimStream& s, const std::vector<Measurement>& got, const Eigen::VectorXd& tol) {
    ASSERT_EQ(got.size(), s.stamps.size()) << s.name;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].stamp, s.stamps[i]) << s.name << " #" << i;
      ASSERT_EQ(got[i].values.size(), tol.size()) << s.name;
      for (Eigen::Index k = 0; k < tol.size(); ++k) {
        if (tol[k] == 0.0)
          EXPECT_EQ(got[i].values[k], s.values[i][k]) << s.name << " #" << i << " value " << k;
        else
          EXPECT_NEAR(got[i].values[k], s.values[i][k], tol[k]) << s.name << " #" << i << " value " << k;
      }
    }
  }

  test::TempDir dir_;
  PluginRegistry registry_;
};

Eigen::VectorXd Exact(int n) { return Eigen::VectorXd::Zero(n); }

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) out.push_back(l);
  return out;
}

TEST_F(SimWritersTest, CsvLayoutsAndValuesReadBackThroughTheCsvSource) {
  const SimData d = MakeData();
  const std::string out = dir_.File("csv");  // created by WriteCsv
  sim::WriteCsv(d, out);

  // Header of each file and the stamp column.
  const std::map<std::string, std::string> layout = {
      {"uav_imu", "t,ax,ay,az,wx,wy,wz"}, {"uav_truth", "t,x,y,z,qx,qy,qz,qw"}, {"ugv_odom", "t,x,y,z"},
      {"lidar", "t,x,y,z"},               {"uwb", "t,range"},                    {"vo_velocity", "t,vx,vy,vz"},
      {"hover", "t,value"},               {"uav_truth_bias", "t,bax,bay,baz,bgx,bgy,bgz"},
  };
  for (const auto& [name, header] : layout) {
    const auto lines = Lines(test::ReadText(out + "/" + name + ".csv"));
    ASSERT_EQ(lines.size(), 1u + kSamples) << name;
    EXPECT_EQ(lines[0], header) << name;
    EXPECT_EQ(lines[1].substr(0, 14), "100.000000123,") << name;
  }
  EXPECT_EQ(test::ReadText(out + "/hover.csv"),
            "t,value\n100.000000123,0\n100.011000124,1\n100.022000125,0\n100.033000126,1\n");
  EXPECT_EQ(test::ReadText(out + "/hover_windows.csv"),
            "t_start,t_end\n100.000000123,107.000000124\n109.500000123,110.000000123\n");
  EXPECT_FALSE(fs::exists(out + "/bag_only.csv"));  // in_csv = false
  for (const auto& e : fs::directory_iterator(out))   // no temporaries left
    EXPECT_EQ(e.path().extension(), ".csv") << e.path();

  // Read as configs/study/uav_ugv.yaml does (the bias file as six named columns).
  const auto got = ReadAll("csv", "dir: " + out + R"(
topics:
  /uav/imu:             {file: uav_imu.csv,     type: imu}
  /uav/truth:           {file: uav_truth.csv,   type: pose}
  /ugv/odom:            {file: ugv_odom.csv,    type: position}
  /ugv/lidar/uav:       {file: lidar.csv,       type: position}
  /uwb/range:           {file: uwb.csv,         type: range}
  /uav/vo/velocity:     {file: vo_velocity.csv, type: velocity}
  /uav/autopilot/hover: {file: hover.csv,       type: flag}
  /uav/truth/bias:      {file: uav_truth_bias.csv, type: imu, columns: [bax, bay, baz, bgx, bgy, bgz]}
)");
  ASSERT_EQ(got.size(), 8u);
  ExpectSame(Find(d, "uav_imu"), got.at("/uav/imu"), Exact(6));
  ExpectSame(Find(d, "uav_truth"), got.at("/uav/truth"), Exact(7));
  ExpectSame(Find(d, "ugv_odom"), got.at("/ugv/odom"), Exact(3));
  ExpectSame(Find(d, "lidar"), got.at("/ugv/lidar/uav"), Exact(3));
  ExpectSame(Find(d, "uwb"), got.at("/uwb/range"), Exact(1));
  ExpectSame(Find(d, "vo_velocity"), got.at("/uav/vo/velocity"), Exact(3));
  ExpectSame(Find(d, "hover"), got.at("/uav/autopilot/hover"), Exact(1));
  ExpectSame(Find(d, "uav_truth_bias"), got.at("/uav/truth/bias"), Exact(6));
}

TEST_F(SimWritersTest, CsvRefusesABadStreamBeforeWritingAnything) {
  SimData d = MakeData();
  d.streams[3].values[2].resize(2);  // lidar sample 2: two values
  try {
    sim::WriteCsv(d, dir_.File("csv"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir_.File("csv") + "/lidar.csv: stream 'lidar' (position) sample 2 at "
                                                            "100.016000125 s: 2 values, expected 3"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_.File("csv")));
}

TEST_F(SimWritersTest, CsvWriteErrorNamesTheFile) {
  const SimData d = MakeData();
  fs::create_directories(dir_.File("csv/uav_imu.csv"));  // a folder where the file belongs
  try {
    sim::WriteCsv(d, dir_.File("csv"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir_.File("csv/uav_imu.csv") + ": cannot replace the file"),
              std::string::npos)
        << e.what();
  }
}

#if KESTREL_TEST_HAVE_ROSBAG

TEST_F(SimWritersTest, BagReadsBackThroughTheRosbagSourceExactly) {
  ASSERT_TRUE(sim::BagSupported());
  const SimData d = MakeData();
  const std::string bag = dir_.File("out/sim.bag");  // the folder is created
  sim::WriteBag(d, bag);
  EXPECT_TRUE(fs::is_regular_file(bag));
  EXPECT_FALSE(TemporaryLeftBeside(bag));

  // As a pipeline would read it, checking every frame_id.
  const auto got = ReadAll("rosbag", "file: " + bag + R"(
topics:
  /uav/imu:             {type: imu, frame_id: uav/imu}
  /uav/truth:           {type: pose, frame_id: world}
  /ugv/odom:            {type: position, frame_id: world}
  /ugv/lidar/uav:       {type: position, frame_id: world}
  /uwb/range:           {type: range, frame_id: uwb}
  /uav/vo/velocity:     {type: velocity, frame_id: uav/body}
  /uav/autopilot/hover: {type: flag}
  /uav/bag_only:        {type: velocity, frame_id: world}
)");
  ASSERT_EQ(got.size(), 8u);
  ExpectSame(Find(d, "uav_imu"), got.at("/uav/imu"), Exact(6));
  ExpectSame(Find(d, "uav_truth"), got.at("/uav/truth"), Exact(7));
  ExpectSame(Find(d, "ugv_odom"), got.at("/ugv/odom"), Exact(3));
  ExpectSame(Find(d, "lidar"), got.at("/ugv/lidar/uav"), Exact(3));
  ExpectSame(Find(d, "vo_velocity"), got.at("/uav/vo/velocity"), Exact(3));
  ExpectSame(Find(d, "hover"), got.at("/uav/autopilot/hover"), Exact(1));  // stamped by the receive time
  ExpectSame(Find(d, "bag_only"), got.at("/uav/bag_only"), Exact(3));
  // sensor_msgs/Range.range is float32.
  const SimStream& uwb = Find(d, "uwb");
  ASSERT_EQ(got.at("/uwb/range").size(), uwb.stamps.size());
  for (std::size_t i = 0; i < uwb.stamps.size(); ++i) {
    EXPECT_EQ(got.at("/uwb/range")[i].stamp, uwb.stamps[i]);
    EXPECT_EQ(got.at("/uwb/range")[i].values[0], static_cast<double>(static_cast<float>(uwb.values[i][0])));
  }
  // Covariances: IMU diag(sigma^2, sigma2^2); odometry position block sigma^2; none elsewhere.
  Eigen::VectorXd imu_var(6);
  imu_var << 4e-4, 4e-4, 4e-4, 4e-6, 4e-6, 4e-6;
  ASSERT_TRUE(got.at("/uav/imu")[0].covariance);
  EXPECT_TRUE(got.at("/uav/imu")[0].covariance->isApprox(Eigen::MatrixXd(imu_var.asDiagonal()), 1e-12));
  ASSERT_TRUE(got.at("/ugv/odom")[0].covariance);
  EXPECT_TRUE(got.at("/ugv/odom")[0].covariance->isApprox(0.01 * Eigen::MatrixXd::Identity(3, 3), 1e-12));
  EXPECT_FALSE(got.at("/ugv/lidar/uav")[0].covariance);

  // The odometry twist, in the child frame.
  const auto vel = ReadAll("rosbag", "file: " + bag +
                                         "\ntopics:\n  /ugv/odom: {type: velocity, frame_id: ugv/base_link}\n");
  const SimStream& odom = Find(d, "ugv_odom");
  ASSERT_EQ(vel.at("/ugv/odom").size(), odom.stamps.size());
  for (std::size_t i = 0; i < odom.stamps.size(); ++i) {
    EXPECT_EQ(vel.at("/ugv/odom")[i].stamp, odom.stamps[i]);
    EXPECT_EQ(vel.at("/ugv/odom")[i].values, Eigen::VectorXd(odom.values[i].segment(7, 3)));
    EXPECT_FALSE(vel.at("/ugv/odom")[i].covariance);  // twist covariance all zero: unknown
  }
}

TEST_F(SimWritersTest, BagHeadersReceiveTimesAndRosOnlyFields) {
  const SimData d = MakeData();
  const std::string path = dir_.File("sim.bag");
  sim::WriteBag(d, path);
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  std::map<std::string, std::uint32_t> count;
  ros::Time previous;
  for (const rosbag::MessageInstance& m : view) {
    const std::uint32_t i = count[m.getTopic()]++;
    EXPECT_GE(m.getTime(), previous) << "written in receive-time order";
    previous = m.getTime();
    const std::string type = m.getDataType();
    if (type == "std_msgs/Bool") continue;
    // Every header type: seq counts per topic, the receive time is the stamp.
    auto check = [&](const std_msgs::Header& h) {
      EXPECT_EQ(h.seq, i) << m.getTopic();
      EXPECT_EQ(h.stamp, m.getTime()) << m.getTopic();
    };
    if (auto imu = m.instantiate<sensor_msgs::Imu>()) {
      check(imu->header);
      EXPECT_EQ(imu->orientation_covariance[0], -1.0);
      EXPECT_EQ(imu->orientation.w, 1.0);
      EXPECT_EQ(imu->linear_acceleration_covariance[1], 0.0);
    } else if (auto r = m.instantiate<sensor_msgs::Range>()) {
      check(r->header);
      EXPECT_EQ(r->radiation_type, 1);
      EXPECT_EQ(r->field_of_view, 3.14159f);
      EXPECT_EQ(r->min_range, 0.2f);
      EXPECT_EQ(r->max_range, 50.0f);
    } else if (auto o = m.instantiate<nav_msgs::Odometry>()) {
      check(o->header);
      EXPECT_EQ(o->child_frame_id, "ugv/base_link");
      const Eigen::VectorXd& v = Find(d, "ugv_odom").values[i];
      EXPECT_EQ(o->pose.pose.orientation.w, v[6]);
      EXPECT_EQ(o->twist.twist.angular.z, v[12]);
      EXPECT_EQ(o->pose.covariance[7], 0.1 * 0.1);  // y variance (row-major 6x6)
      EXPECT_EQ(o->pose.covariance[21], 0.0);  // rotation block: 0
    } else if (auto pt = m.instantiate<geometry_msgs::PointStamped>()) {
      check(pt->header);
    } else if (auto ps = m.instantiate<geometry_msgs::PoseStamped>()) {
      check(ps->header);
    } else if (auto tw = m.instantiate<geometry_msgs::TwistStamped>()) {
      check(tw->header);
      EXPECT_EQ(tw->twist.angular.x, 0.0);
    } else {
      ADD_FAILURE() << m.getTopic() << ": unexpected type " << type;
    }
  }
  // Every in_bag stream is one topic; the bias stream is not in the bag.
  EXPECT_EQ(count.size(), 8u);
  EXPECT_EQ(count.count("/uav/truth/bias"), 0u);
  for (const auto& [topic, n] : count) EXPECT_EQ(n, static_cast<std::uint32_t>(kSamples)) << topic;
}

TEST_F(SimWritersTest, BagWriteFailuresNameThePathAndLeaveNoFile) {
  const SimData d = MakeData();
  auto error_of = [](const std::string& path, const SimData& data) -> std::string {
    try {
      sim::WriteBag(data, path);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  // A folder that cannot exist (its parent is a file): fails before anything is written.
  test::WriteText(dir_.File("plain_file"), "x");
  const std::string under_file = dir_.File("plain_file/sim.bag");
  EXPECT_EQ(error_of(under_file, d).rfind(under_file + ": ", 0), 0u) << error_of(under_file, d);
  EXPECT_FALSE(fs::exists(under_file));
  EXPECT_FALSE(TemporaryLeftBeside(under_file));
  // The final name is taken by a folder: the finished temporary is removed.
  fs::create_directories(dir_.File("taken.bag"));
  const std::string taken = dir_.File("taken.bag");
  const std::string e = error_of(taken, d);
  EXPECT_EQ(e.rfind(taken + ": cannot rename the finished bag", 0), 0u) << e;
  EXPECT_TRUE(fs::is_directory(taken));
  EXPECT_FALSE(TemporaryLeftBeside(taken));
  // A stream a bag cannot hold.
  SimData bias = d;
  for (auto& s : bias.streams) s.in_bag = s.in_bag || s.kind == StreamKind::kBias;
  const std::string p = dir_.File("bias.bag");
  EXPECT_NE(error_of(p, bias).find(p + ": stream 'uav_truth_bias' (bias, topic '/uav/truth/bias'): bias streams have no "
                                 "ROS message"),
            std::string::npos)
      << error_of(p, bias);
  EXPECT_FALSE(fs::exists(p));
  EXPECT_FALSE(TemporaryLeftBeside(p));
}

#else

TEST_F(SimWritersTest, BagWithoutRosbagSupportSaysWhatToInstall) {
  EXPECT_FALSE(sim::BagSupported());
  try {
    sim::WriteBag(MakeData(), dir_.File("sim.bag"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("install librosbag-storage-dev"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_.File("sim.bag")));
}

#endif

}  // namespace
}  // namespace kestrel
