// rosbag2-interop-check OUTDIR: checks Kestrel's ROS 2 reader against bags that an
// independent implementation wrote (tests/rosbag2/interop/write_bags.mjs: npm's @mcap/core,
// @foxglove/rosmsg2-serialization and sql.js), using the expected.json written beside them.
//
// For each bag (MCAP with zstd, lz4 and uncompressed chunks, MCAP without chunks or summary,
// SQLite):
//  1. storage: every message of every topic arrives, in log-time order, with its log time, and
//     its bytes equal Kestrel's own CDR serialisation of the expected message (built from the
//     JSON field by field): the bytes are bit-exact both ways;
//  2. the data source: the `rosbag2` plugin, configured with every topic, delivers every
//     message with the expected stamp and values (doubles compared exactly).
// Prints one line per bag and exits 1 on the first difference, 0 when all agree.
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>

#include "bag2.hpp"
#include "open_source.hpp"
#include "plugins/plugin_registry.hpp"
#include "ros2_messages.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

using nlohmann::json;
namespace m2 = rosbag2::msg;

[[noreturn]] void Fail(const std::string& what) {
  std::cerr << "rosbag2-interop-check: FAIL: " << what << "\n";
  std::exit(1);
}

void From(const json& j, m2::Time& m) {
  m.sec = j.at("sec").get<std::int32_t>();
  m.nanosec = j.at("nanosec").get<std::uint32_t>();
}
void From(const json& j, m2::Header& m) {
  From(j.at("stamp"), m.stamp);
  m.frame_id = j.at("frame_id").get<std::string>();
}
void From(const json& j, m2::Vector3& m) { m = {j.at("x").get<double>(), j.at("y").get<double>(), j.at("z").get<double>()}; }
void From(const json& j, m2::Quaternion& m) {
  m = {j.at("x").get<double>(), j.at("y").get<double>(), j.at("z").get<double>(), j.at("w").get<double>()};
}
template <std::size_t N>
void From(const json& j, std::array<double, N>& a) {
  if (j.size() != N) Fail("an array of " + std::to_string(j.size()) + " values, expected " + std::to_string(N));
  for (std::size_t k = 0; k < N; ++k) a[k] = j[k].get<double>();
}
void From(const json& j, m2::Pose& m) {
  From(j.at("position"), m.position);
  From(j.at("orientation"), m.orientation);
}
void From(const json& j, m2::PoseWithCovariance& m) {
  From(j.at("pose"), m.pose);
  From(j.at("covariance"), m.covariance);
}
void From(const json& j, m2::Twist& m) {
  From(j.at("linear"), m.linear);
  From(j.at("angular"), m.angular);
}
void From(const json& j, m2::TwistWithCovariance& m) {
  From(j.at("twist"), m.twist);
  From(j.at("covariance"), m.covariance);
}

/// The expected message of `type` as Kestrel's CDR bytes.
std::vector<std::uint8_t> ExpectedCdr(const std::string& type, const json& j) {
  if (type == "sensor_msgs/msg/Imu") {
    m2::Imu m;
    From(j.at("header"), m.header);
    From(j.at("orientation"), m.orientation);
    From(j.at("orientation_covariance"), m.orientation_covariance);
    From(j.at("angular_velocity"), m.angular_velocity);
    From(j.at("angular_velocity_covariance"), m.angular_velocity_covariance);
    From(j.at("linear_acceleration"), m.linear_acceleration);
    From(j.at("linear_acceleration_covariance"), m.linear_acceleration_covariance);
    return rosbag2::ToCdr(m);
  }
  if (type == "nav_msgs/msg/Odometry") {
    m2::Odometry m;
    From(j.at("header"), m.header);
    m.child_frame_id = j.at("child_frame_id").get<std::string>();
    From(j.at("pose"), m.pose);
    From(j.at("twist"), m.twist);
    return rosbag2::ToCdr(m);
  }
  if (type == "geometry_msgs/msg/PoseStamped") {
    m2::PoseStamped m;
    From(j.at("header"), m.header);
    From(j.at("pose"), m.pose);
    return rosbag2::ToCdr(m);
  }
  if (type == "geometry_msgs/msg/PoseWithCovarianceStamped") {
    m2::PoseWithCovarianceStamped m;
    From(j.at("header"), m.header);
    From(j.at("pose"), m.pose);
    return rosbag2::ToCdr(m);
  }
  if (type == "geometry_msgs/msg/PointStamped") {
    m2::PointStamped m;
    From(j.at("header"), m.header);
    From(j.at("point"), m.point);
    return rosbag2::ToCdr(m);
  }
  if (type == "geometry_msgs/msg/TwistStamped") {
    m2::TwistStamped m;
    From(j.at("header"), m.header);
    From(j.at("twist"), m.twist);
    return rosbag2::ToCdr(m);
  }
  if (type == "sensor_msgs/msg/NavSatFix") {
    m2::NavSatFix m;
    From(j.at("header"), m.header);
    m.status.status = j.at("status").at("status").get<std::int8_t>();
    m.status.service = j.at("status").at("service").get<std::uint16_t>();
    m.latitude = j.at("latitude").get<double>();
    m.longitude = j.at("longitude").get<double>();
    m.altitude = j.at("altitude").get<double>();
    From(j.at("position_covariance"), m.position_covariance);
    m.position_covariance_type = j.at("position_covariance_type").get<std::uint8_t>();
    return rosbag2::ToCdr(m);
  }
  if (type == "sensor_msgs/msg/Range") {
    m2::Range m;
    From(j.at("header"), m.header);
    m.radiation_type = j.at("radiation_type").get<std::uint8_t>();
    m.field_of_view = static_cast<float>(j.at("field_of_view").get<double>());
    m.min_range = static_cast<float>(j.at("min_range").get<double>());
    m.max_range = static_cast<float>(j.at("max_range").get<double>());
    m.range = static_cast<float>(j.at("range").get<double>());
    return rosbag2::ToCdr(m);
  }
  if (type == "sensor_msgs/msg/FluidPressure") {
    m2::FluidPressure m;
    From(j.at("header"), m.header);
    m.fluid_pressure = j.at("fluid_pressure").get<double>();
    m.variance = j.at("variance").get<double>();
    return rosbag2::ToCdr(m);
  }
  if (type == "std_msgs/msg/Bool") return rosbag2::ToCdr(m2::Bool{j.at("data").get<bool>()});
  if (type == "std_msgs/msg/String") return rosbag2::ToCdr(m2::String{j.at("data").get<std::string>()});
  if (type == "std_msgs/msg/Float64") return rosbag2::ToCdr(m2::Float64{j.at("data").get<double>()});
  if (type == "std_msgs/msg/Float32") return rosbag2::ToCdr(m2::Float32{static_cast<float>(j.at("data").get<double>())});
  Fail("expected.json has type " + type + ", which this check does not know");
}

/// The Kestrel type each topic is read as, and the values it must give.
struct Reading {
  const char* kestrel_type;
  std::vector<double> (*values)(const json& msg);
};
std::vector<double> V3(const json& v) { return {v.at("x").get<double>(), v.at("y").get<double>(), v.at("z").get<double>()}; }
const std::map<std::string, Reading>& Readings() {
  static const std::map<std::string, Reading> r = {
      {"sensor_msgs/msg/Imu", {"imu", [](const json& m) {
         auto a = V3(m.at("linear_acceleration")), w = V3(m.at("angular_velocity"));
         a.insert(a.end(), w.begin(), w.end());
         return a;
       }}},
      {"nav_msgs/msg/Odometry", {"velocity", [](const json& m) { return V3(m.at("twist").at("twist").at("linear")); }}},
      {"geometry_msgs/msg/PoseStamped", {"pose", [](const json& m) {
         auto p = V3(m.at("pose").at("position"));
         const json& q = m.at("pose").at("orientation");
         for (const char* k : {"x", "y", "z", "w"}) p.push_back(q.at(k).get<double>());
         return p;
       }}},
      {"geometry_msgs/msg/PoseWithCovarianceStamped",
       {"position", [](const json& m) { return V3(m.at("pose").at("pose").at("position")); }}},
      {"geometry_msgs/msg/PointStamped", {"position", [](const json& m) { return V3(m.at("point")); }}},
      {"geometry_msgs/msg/TwistStamped", {"velocity", [](const json& m) { return V3(m.at("twist").at("linear")); }}},
      {"sensor_msgs/msg/NavSatFix", {"geodetic", [](const json& m) {
         if (m.at("status").at("status").get<int>() < 0) return std::vector<double>{0, 0, 0};  // no fix: zeroed
         return std::vector<double>{m.at("latitude").get<double>(), m.at("longitude").get<double>(),
                                    m.at("altitude").get<double>()};
       }}},
      {"sensor_msgs/msg/Range", {"range", [](const json& m) {
         return std::vector<double>{static_cast<double>(static_cast<float>(m.at("range").get<double>()))};
       }}},
      {"sensor_msgs/msg/FluidPressure",
       {"scalar", [](const json& m) { return std::vector<double>{m.at("fluid_pressure").get<double>()}; }}},
      {"std_msgs/msg/Bool", {"flag", [](const json& m) { return std::vector<double>{m.at("data").get<bool>() ? 1.0 : 0.0}; }}},
      {"std_msgs/msg/String", {"mode", [](const json&) { return std::vector<double>{}; }}},
      {"std_msgs/msg/Float64", {"scalar", [](const json& m) { return std::vector<double>{m.at("data").get<double>()}; }}},
      {"std_msgs/msg/Float32", {"scalar", [](const json& m) {
         return std::vector<double>{static_cast<double>(static_cast<float>(m.at("data").get<double>()))};
       }}},
  };
  return r;
}

void CheckStorage(const std::string& bag, const json& expected) {
  std::map<std::string, const json*> by_topic;
  std::map<std::string, std::string> type_of;
  std::set<std::string> all;
  std::size_t total = 0;
  for (const auto& t : expected.at("topics")) {
    by_topic[t.at("name")] = &t.at("messages");
    type_of[t.at("name")] = t.at("type");
    all.insert(t.at("name"));
    total += t.at("messages").size();
  }
  rosbag2::Bag2Reader r(bag);
  for (const auto& t : r.Topics()) {
    if (!type_of.count(t.name)) Fail(bag + ": unexpected topic " + t.name);
    if (t.type != type_of[t.name]) Fail(bag + ": topic " + t.name + " has type " + t.type);
    if (t.count != by_topic[t.name]->size())
      Fail(bag + ": topic " + t.name + " counts " + std::to_string(t.count) + " messages, expected " +
           std::to_string(by_topic[t.name]->size()));
  }
  r.Select(all);
  std::map<std::string, std::size_t> next;
  std::int64_t last = 0;
  std::size_t n = 0;
  rosbag2::StoredMessage m;
  while (r.Next(&m)) {
    const std::string& topic = *m.topic;
    const std::size_t k = next[topic]++;
    const json& list = *by_topic.at(topic);
    if (k >= list.size()) Fail(bag + ": more messages on " + topic + " than written");
    const json& e = list[k];
    const std::string where = bag + ": " + topic + " message " + std::to_string(k) + " (" + r.Position() + ")";
    if (std::to_string(m.log_time) != e.at("log_time").get<std::string>())
      Fail(where + ": log time " + std::to_string(m.log_time) + ", expected " + e.at("log_time").get<std::string>());
    if (m.log_time < last) Fail(where + ": log times go backwards");
    last = m.log_time;
    const std::vector<std::uint8_t> mine = ExpectedCdr(type_of[topic], e.at("msg"));
    if (std::vector<std::uint8_t>(m.data, m.data + m.size) != mine)
      Fail(where + ": the stored CDR bytes (" + std::to_string(m.size) + ") differ from Kestrel's serialisation (" +
           std::to_string(mine.size()) + ")");
    ++n;
  }
  if (n != total) Fail(bag + ": read " + std::to_string(n) + " messages, expected " + std::to_string(total));
}

void CheckSource(const PluginRegistry& registry, const std::string& bag, const json& expected, const std::string& tmp) {
  std::string yaml = "file: " + bag + "\nreorder_window_s: 1.0\ntopics:\n";
  std::map<std::string, std::pair<std::string, const json*>> topics;
  for (const auto& t : expected.at("topics")) {
    const std::string type = t.at("type");
    yaml += "  " + t.at("name").get<std::string>() + ": {type: " + Readings().at(type).kestrel_type + "}\n";
    topics[t.at("name")] = {type, &t.at("messages")};
  }
  auto source = test::OpenSource(registry, "rosbag2", tmp + "/p.yaml", yaml);
  std::map<std::string, std::size_t> next;
  Time last = 0;
  while (auto m = source->Next()) {
    const auto& [type, list] = topics.at(m->topic);
    const std::size_t k = next[m->topic]++;
    const json& e = (*list)[k];
    const std::string where = bag + " through the rosbag2 source: " + m->topic + " message " + std::to_string(k);
    Time stamp = std::stoll(e.at("log_time").get<std::string>());
    if (e.at("msg").contains("header")) {
      const json& s = e.at("msg").at("header").at("stamp");
      stamp = s.at("sec").get<Time>() * kNanosPerSecond + s.at("nanosec").get<Time>();
    }
    if (m->stamp != stamp) Fail(where + ": stamp " + std::to_string(m->stamp) + ", expected " + std::to_string(stamp));
    if (m->stamp < last) Fail(where + ": delivered out of stamp order");
    last = m->stamp;
    const std::vector<double> want = Readings().at(type).values(e.at("msg"));
    if (static_cast<std::size_t>(m->values.size()) != want.size()) Fail(where + ": wrong number of values");
    for (std::size_t i = 0; i < want.size(); ++i)
      if (m->values[static_cast<Eigen::Index>(i)] != want[i])
        Fail(where + ": value " + std::to_string(i) + " differs");
    if (type == "std_msgs/msg/String" && m->label != e.at("msg").at("data").get<std::string>())
      Fail(where + ": the label differs");
  }
  for (const auto& [name, tl] : topics)
    if (next[name] != tl.second->size())
      Fail(bag + " through the rosbag2 source: " + name + " gave " + std::to_string(next[name]) + " measurements, expected " +
           std::to_string(tl.second->size()));
}

}  // namespace
}  // namespace kestrel

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: rosbag2-interop-check OUTDIR (the folder write_bags.mjs wrote)\n";
    return 2;
  }
  const std::string dir = argv[1];
  std::ifstream in(dir + "/expected.json");
  if (!in) kestrel::Fail(dir + "/expected.json: cannot open");
  const nlohmann::json expected = nlohmann::json::parse(in);
  kestrel::PluginRegistry registry;
  registry.Scan({KESTREL_BUNDLED_PLUGIN_DIR});
  kestrel::test::TempDir tmp;
  for (const char* bag : {"mcap_zstd", "mcap_lz4", "mcap_none", "mcap_flat.mcap", "sqlite"}) {
    const std::string path = dir + "/" + bag;
    try {
      kestrel::CheckStorage(path, expected);
      kestrel::CheckSource(registry, path, expected, tmp.path());
    } catch (const std::exception& e) {
      kestrel::Fail(path + ": " + e.what());
    }
    std::cout << "rosbag2-interop-check: " << path << ": every message bit-exact (storage and data source)\n";
  }
  return 0;
}
