#include "ros_streams.hpp"

#include <cmath>

namespace kestrel::ros_common {

std::string Join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

Time ReorderWindow(const Params& p) {
  // The schema bounds the window (0..kMaxReorderWindowS); checked again here because a window
  // outside int64 nanoseconds made FromSeconds return INT64_MIN and the release test overflow.
  const double window_s = p.Double("reorder_window_s");
  if (!(window_s >= 0 && window_s <= kMaxReorderWindowS))
    p.Fail("reorder_window_s", "expected a number >= 0, <= " + std::to_string(static_cast<long>(kMaxReorderWindowS)) +
                                   " s, got " + std::to_string(window_s));
  return FromSeconds(window_s);
}


std::vector<TopicInfo> StreamMerger::ConfigureStreams(const Params& p, const std::map<std::string, BagTopic>& in_bag,
                                                      const std::vector<const ConversionInfo*>& table,
                                                      const StreamSetup& setup) {
  const auto& cfg = p.Map("topics");
  if (cfg.empty()) p.Fail("topics", "expected at least one topic: {<topic>: {type: <kestrel type>}}");
  auto listing = [&] {
    std::vector<std::string> v;
    for (const auto& [topic, bt] : in_bag) {
      std::vector<std::string> names;
      for (const auto& t : bt.types) names.push_back(t.first);
      v.push_back(topic + " (" + Join(names, " / ") + ", " + std::to_string(bt.count) + " messages)");
    }
    return v.empty() ? std::string("none") : Join(v);
  };
  DiagnosticSink sink;
  const bool header_default = p.String("stamp") == "header";
  std::vector<TopicInfo> infos;
  int rank = 0;
  for (const auto& [stream, tp] : cfg) {
    const std::string& ktype = tp->String("type");
    const std::string name = tp->Has("ros_topic") ? tp->String("ros_topic") : stream;
    auto b = in_bag.find(name);
    if (b == in_bag.end()) {
      sink.Add(tp->Has("ros_topic") ? tp->Where("ros_topic") : tp->where(),
               tp->Has("ros_topic") ? tp->KeyPath("ros_topic") : tp->key_path(),
               "topic '" + name + "' is not in " + path_ + "; the bag has: " + listing());
      continue;
    }
    if (b->second.types.size() != 1) {
      std::vector<std::string> names;
      for (const auto& t : b->second.types)
        names.push_back(t.second.empty() ? t.first : t.first + " (md5 " + t.second + ")");
      sink.Add(tp->where(), tp->key_path(),
               "topic '" + name + "' in " + path_ + " has several message types: " + Join(names));
      continue;
    }
    const std::string& bag_type = b->second.types.begin()->first;
    const std::string& version = b->second.types.begin()->second;
    const std::string ros_type = setup.ros2 ? Ros1TypeName(bag_type) : bag_type;
    const std::string field = tp->Has("field") ? tp->String("field") : "";
    const std::string where = "topic '" + name + "' in " + path_ + " is " + bag_type;
    const std::vector<std::string> can = ProducibleTypes(table, ros_type);
    if (can.empty()) {
      sink.Add(tp->Where("type"), tp->KeyPath("type"),
               where + ", which this source does not read; supported ROS types: " +
                   Join(SupportedRosTypes(table, setup.ros2)));
      continue;
    }
    const ConversionInfo* conv = FindConversion(table, ros_type, ktype, "");
    if (!conv) {
      sink.Add(tp->Where("type"), tp->KeyPath("type"), where + ", which cannot produce " + ktype + "; it can produce: " + Join(can));
      continue;
    }
    if (!field.empty()) {
      conv = FindConversion(table, ros_type, ktype, field);
      if (!conv) {
        sink.Add(tp->Where("field"), tp->KeyPath("field"),
                 where + ": no field '" + field + "' for type " + ktype + "; fields: " +
                     Join(FieldsFor(table, ros_type, ktype)));
        continue;
      }
    }
    if (setup.check_version)
      if (const std::string why = setup.check_version(*conv, version); !why.empty()) {
        sink.Add(tp->where(), tp->key_path(), where + why);
        continue;
      }
    Stream s;
    s.name = stream;
    s.bag_topic = name;
    s.ros_type = bag_type;
    s.rank = rank++;  // cfg is a std::map: stream name order
    s.conv = conv;
    s.use_header = conv->has_header && (tp->Has("stamp") ? tp->String("stamp") == "header" : header_default);
    s.offset = FromSeconds(tp->Double("time_offset_s"));
    s.duplicates = tp->String("duplicates");
    if (tp->Has("frame_id")) {
      if (!conv->has_header)
        sink.Add(tp->Where("frame_id"), tp->KeyPath("frame_id"), bag_type + " has no header (no frame_id to check)");
      s.frame_id = tp->String("frame_id");
    }
    TopicInfo info{stream, ktype, path_, ""};
    if (conv->sensor_frame && setup.first_frame_id) info.frame_id = StripSlash(setup.first_frame_id(name, *conv));
    streams_[name].push_back(std::move(s));
    infos.push_back(std::move(info));
  }
  sink.ThrowIfAny();
  return infos;
}

std::vector<std::string> StreamMerger::BagTopics() const {
  std::vector<std::string> out;
  for (const auto& [topic, streams] : streams_) out.push_back(topic);
  return out;
}

std::vector<Stream>* StreamMerger::StreamsOf(const std::string& bag_topic) {
  auto it = streams_.find(bag_topic);
  return it == streams_.end() ? nullptr : &it->second;
}

void StreamMerger::Fail(const Stream& t, const std::string& what) const {
  const std::string topic = t.bag_topic == t.name ? "'" + t.name + "'" : "'" + t.bag_topic + "' (stream '" + t.name + "')";
  throw DataError(path_ + ": topic " + topic + " message " + std::to_string(t.index) + ": " + what);
}

void StreamMerger::Queue(Stream& t, Decoded d, Time receive) {
  Measurement m;
  m.topic = t.name;
  m.type = t.conv->kestrel_type;
  m.values = std::move(d.values);
  m.covariance = std::move(d.covariance);
  m.label = std::move(d.label);
  m.origin = path_ + ":" + t.name + "#" + std::to_string(t.index);
  if (t.conv->sensor_frame) m.frame_id = StripSlash(d.frame_id);
  if (t.use_header && d.header_stamp) {
    if (*d.header_stamp == 0) Fail(t, "header.stamp is 0 (not set by the publisher); use `stamp: receive` for this topic");
    m.stamp = *d.header_stamp;
  } else {
    m.stamp = receive;
  }
  m.stamp += t.offset;
  for (Eigen::Index k = 0; k < m.values.size(); ++k)
    if (!std::isfinite(m.values[k])) {
      const auto* mt = FindMeasurementType(m.type);
      Fail(t, "field " + mt->fields[static_cast<std::size_t>(k)] + " (" + t.conv->field + ") is " +
                  std::to_string(m.values[k]) + " (NaN/Inf not allowed)");
    }
  if (m.covariance && !m.covariance->allFinite()) Fail(t, "the covariance has NaN/Inf entries");
  if (m.type == "orientation") {
    const double n = m.values.norm();
    if (n != 0.0 && std::abs(n - 1.0) > 1e-3) Fail(t, "orientation is not a unit quaternion (norm " + std::to_string(n) + ")");
  }
  if (m.type == "pose") {
    const double n = m.values.tail<4>().norm();
    if (std::abs(n - 1.0) > 1e-3) Fail(t, "orientation is not a unit quaternion (norm " + std::to_string(n) + ")");
  }
  if (!t.frame_id.empty() && StripSlash(d.frame_id) != StripSlash(t.frame_id))
    Fail(t, std::string(t.conv->kestrel_type == "velocity" && t.conv->ros_type == "nav_msgs/Odometry" ? "child_frame_id"
                                                                                                       : "header.frame_id") +
                " is '" + d.frame_id + "', expected '" + t.frame_id + "' (frame_id:)");
  if (t.last && m.stamp == *t.last && t.duplicates != "error") {
    const bool exact = m.values == t.last_values && m.label == t.last_label;
    if (t.duplicates == "drop_exact" && exact) {
      ++dropped_[t.name]["exact duplicate message (duplicates: drop_exact)"];
      return;
    }
    if (t.duplicates == "keep_last") {
      if (t.last_delivered)
        Fail(t, "stamp " + FormatSeconds(m.stamp) + " repeats the previous message's, which was delivered already "
                "(duplicates: keep_last keeps a message within reorder_window_s of the newest stamp; increase it)");
      superseded_.insert(t.last_seq);
      ++dropped_[t.name]["duplicated stamp, an earlier message replaced (duplicates: keep_last)"];
    }
  }
  if (t.last && (m.stamp < *t.last || (m.stamp == *t.last && t.duplicates != "keep_last")))
    Fail(t, "stamp " + FormatSeconds(m.stamp) + " is not after the previous message's of this topic (" +
                FormatSeconds(*t.last) + " s): stamps of a topic must increase" +
                (m.stamp != *t.last ? std::string()
                 : m.values == t.last_values && m.label == t.last_label
                     ? " (an exact duplicate: duplicates: drop_exact drops such messages, keep_last keeps the last)"
                     : " (the same stamp with other values: duplicates: keep_last keeps the last message)"));
  t.last = m.stamp;
  t.last_values = m.values;
  t.last_label = m.label;
  t.last_seq = seq_;
  t.last_delivered = false;
  if (last_released_ && m.stamp < *last_released_)
    Fail(t, "stamp " + FormatSeconds(m.stamp) + " s arrives after a measurement of " + last_released_topic_ + " at " +
                FormatSeconds(*last_released_) + " s was delivered: it is more than reorder_window_s = " +
                FormatSeconds(window_) + " s behind the newest stamp read (" + FormatSeconds(*newest_) +
                " s); increase reorder_window_s");
  if (!newest_ || m.stamp > *newest_) newest_ = m.stamp;
  heap_.push({std::move(m), t.rank, seq_++, &t});
}

std::optional<Measurement> StreamMerger::Next(const std::function<bool()>& read_one) {
  while (true) {
    // Strictly older than the window: equal stamps are all read before any is released.
    // newest - stamp, not stamp < newest - window: newest is the largest stamp read, so the
    // difference is >= 0, and stamps are ROS times (|sec| < 2^32) plus at most an hour's offset,
    // so it cannot overflow.
    if (!heap_.empty() && (exhausted_ || *newest_ - heap_.top().m.stamp > window_)) {
      Pending& top = const_cast<Pending&>(heap_.top());
      if (superseded_.erase(top.seq)) {  // replaced by a later message of the same stamp
        heap_.pop();
        continue;
      }
      Measurement m = std::move(top.m);
      if (top.stream->last_seq == top.seq) top.stream->last_delivered = true;
      heap_.pop();
      last_released_ = m.stamp;
      last_released_topic_ = m.topic;
      return m;
    }
    if (exhausted_) return std::nullopt;
    if (!read_one()) {
      exhausted_ = true;
      for (const auto& [name, streams] : streams_)
        if (streams.front().index < 0) throw DataError(path_ + ": topic '" + name + "' has no messages");
    }
  }
}

}  // namespace kestrel::ros_common
