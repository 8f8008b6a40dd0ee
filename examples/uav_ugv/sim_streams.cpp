#include "sim_streams.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "kestrel/error.hpp"

namespace kestrel::sim {

std::string ShortestDecimal(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  return std::string(buf, r.ptr);
}

int ValueCount(StreamKind kind) {
  switch (kind) {
    case StreamKind::kImu: return 6;
    case StreamKind::kPose: return 7;
    case StreamKind::kOdometry: return 13;
    case StreamKind::kPosition: return 3;
    case StreamKind::kRange: return 1;
    case StreamKind::kVelocity: return 3;
    case StreamKind::kFlag: return 1;
    case StreamKind::kBias: return 6;
  }
  return 0;
}

const char* KindName(StreamKind kind) {
  switch (kind) {
    case StreamKind::kImu: return "imu";
    case StreamKind::kPose: return "pose";
    case StreamKind::kOdometry: return "odometry";
    case StreamKind::kPosition: return "position";
    case StreamKind::kRange: return "range";
    case StreamKind::kVelocity: return "velocity";
    case StreamKind::kFlag: return "flag";
    case StreamKind::kBias: return "bias";
  }
  return "?";
}

void CheckStream(const SimStream& s, const std::string& file) {
  const std::string who = file + ": stream '" + s.name + "' (" + KindName(s.kind) + ")";
  if (s.stamps.size() != s.values.size())
    throw Error(who + ": " + std::to_string(s.stamps.size()) + " stamps but " + std::to_string(s.values.size()) +
                " samples");
  const Eigen::Index n = ValueCount(s.kind);
  for (std::size_t i = 0; i < s.stamps.size(); ++i) {
    const std::string at = who + " sample " + std::to_string(i) + " at " + FormatSeconds(s.stamps[i]) + " s: ";
    if (i > 0 && s.stamps[i] <= s.stamps[i - 1])
      throw Error(at + "stamp is not after the previous sample's (" + FormatSeconds(s.stamps[i - 1]) + " s)");
    const Eigen::VectorXd& v = s.values[i];
    if (v.size() != n)
      throw Error(at + std::to_string(v.size()) + " values, expected " + std::to_string(n));
    if (!v.allFinite()) throw Error(at + "a value is NaN or Inf");
    if (s.kind == StreamKind::kFlag && v[0] != 0.0 && v[0] != 1.0)
      throw Error(at + "flag value is " + std::to_string(v[0]) + ", expected 0 or 1");
  }
}

std::vector<std::tuple<Time, std::size_t, std::size_t>> BagOrder(const SimData& data, const std::string& file,
                                                                 Time max_stamp, const char* range) {
  std::vector<std::tuple<Time, std::size_t, std::size_t>> order;
  for (std::size_t k = 0; k < data.streams.size(); ++k) {
    const SimStream& s = data.streams[k];
    if (!s.in_bag) continue;
    CheckStream(s, file);
    const std::string who = file + ": stream '" + s.name + "' (" + KindName(s.kind) + ", topic '" + s.topic + "')";
    if (s.kind == StreamKind::kBias) throw Error(who + ": bias streams have no ROS message; set in_bag = false");
    if (s.topic.empty()) throw Error(who + ": no topic name");
    if (!s.stamps.empty() && (s.stamps.front() <= 0 || s.stamps.back() > max_stamp))
      throw Error(who + ": stamps must be in " + range + "; got " + FormatSeconds(s.stamps.front()) + " .. " +
                  FormatSeconds(s.stamps.back()) + " s");
    for (std::size_t i = 0; i < s.stamps.size(); ++i) order.emplace_back(s.stamps[i], k, i);
  }
  std::sort(order.begin(), order.end());
  return order;
}

}  // namespace kestrel::sim
