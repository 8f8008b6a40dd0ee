#include "rosbag_source.hpp"

#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <ros/serialization.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <queue>
#include <set>

#include "bag_format_check.hpp"
#include "kestrel/error.hpp"
#include "ros_messages.hpp"

namespace kestrel::rosbag_source {

namespace {

std::string Join(const std::vector<std::string>& v, const std::string& sep = ", ") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

/// Reads every message of the bag in a child process before the source
/// opens it: librosbag trusts its input, and corrupted bytes crashed it (a
/// SEGV in Bag::readHeaderFromBuffer, a heap overflow in ros::Header::parse
/// under Bag::open). CheckBagFormat() checks the record structure of the
/// whole bag, but not inside compressed chunks; for a bag that has them, this
/// runs as well. In a child, a crash is an error naming the file. An
/// exception in the child is left to the source's own open and reads, which
/// report it with their context.
void ProbeBag(const std::string& path) {
  int fds[2];
  if (pipe(fds) != 0) return;  // cannot probe: the source reads as before
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return;
  }
  if (pid == 0) {  // the child: no destructors, no atexit handlers, no stdio flush (_exit)
    close(fds[0]);
    int code = 0;
    std::error_code ec;
    const auto file_bytes = std::filesystem::file_size(path, ec);
    try {
      rosbag::Bag bag;
      bag.open(path, rosbag::bagmode::Read);
      rosbag::View view(bag);
      std::vector<std::uint8_t> buf;
      for (const rosbag::MessageInstance& m : view) {
        if (!ec && m.size() > file_bytes) _exit(4);  // a damaged length: no message is larger than its bag
        buf.resize(m.size());
        ros::serialization::OStream out(buf.data(), static_cast<std::uint32_t>(buf.size()));
        m.write(out);
      }
    } catch (...) {
      code = 2;
    }
    const char ok = code == 0 ? 'y' : 'e';
    if (write(fds[1], &ok, 1) < 0) code = 3;
    _exit(code);
  }
  close(fds[1]);
  char answer = 0;
  while (read(fds[0], &answer, 1) < 0 && errno == EINTR) {
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw DataError(path + ": a corrupt ROS bag: reading it crashes librosbag (signal " +
                    std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status)) +
                    " in a check process); its bytes are damaged");
  if (WIFEXITED(status) && WEXITSTATUS(status) == 4)
    throw DataError(path + ": a corrupt ROS bag: a message claims more bytes than the whole file; its bytes are damaged");
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0 && WEXITSTATUS(status) != 2)
    throw DataError(path + ": a corrupt ROS bag: reading it fails in librosbag (exit status " +
                    std::to_string(WEXITSTATUS(status)) + " of a check process); its bytes are damaged");
}

std::string StripSlash(const std::string& s) { return !s.empty() && s[0] == '/' ? s.substr(1) : s; }

/// The frame of a topic's first message ("" when it has none or cannot be decoded:
/// the run then names the message), so that the engine can check it at set-up.
std::string FirstFrameId(rosbag::Bag& bag, const std::string& topic, const Conversion& conv) {
  try {
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    auto it = view.begin();
    if (it == view.end() || it->getDataType() != conv.ros_type) return "";
    return StripSlash(conv.decode(*it).frame_id);
  } catch (const std::exception&) {
    return "";
  }
}

// Equal stamps are delivered in topic name order (as the csv source does: the engine's result
// may depend on the order of equal stamps, and a bag's order of equal receive times is not
// defined), then in bag order.
struct Pending {
  Measurement m;
  int rank = 0;           ///< the topic's position in name order
  std::uint64_t seq = 0;  ///< bag order
  // Its topic's "last queued message delivered" flag and last queued seq (for keep_last).
  bool* delivered = nullptr;
  const std::uint64_t* topic_last_seq = nullptr;
};
struct Later {
  bool operator()(const Pending& a, const Pending& b) const {
    if (a.m.stamp != b.m.stamp) return a.m.stamp > b.m.stamp;
    if (a.rank != b.rank) return a.rank > b.rank;
    return a.seq > b.seq;
  }
};

}  // namespace

struct RosbagSource::Impl {
  struct Topic {
    std::string name;       ///< the stream's name (the topic the pipeline sees)
    std::string bag_topic;  ///< the bag topic it reads (ros_topic:, default the name)
    int rank = 0;  ///< position in name order
    const Conversion* conv = nullptr;
    bool use_header = true;
    Time offset = 0;       ///< time_offset_s, added to every stamp
    std::string frame_id;  ///< expected header.frame_id ("" = not checked)
    long index = -1;       ///< index of the last message read, 0-based within the topic
    std::optional<Time> last;
    /// A message with the previous one's stamp: "error", "drop_exact" or "keep_last".
    std::string duplicates = "error";
    Eigen::VectorXd last_values;  ///< of the last message queued
    std::string last_label;
    std::uint64_t last_seq = 0;
    bool last_delivered = false;  ///< the last queued message has left the queue
  };

  std::string path;
  Time window = 0;
  rosbag::Bag bag;
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
  bool started = false, exhausted = false;
  std::map<std::string, std::vector<Topic>> topics;  ///< bag topic -> the streams read from it
  std::priority_queue<Pending, std::vector<Pending>, Later> heap;
  std::optional<Time> newest;         ///< newest stamp read so far
  std::optional<Time> last_released;  ///< stamp of the last delivered measurement
  std::string last_released_topic;
  std::uint64_t seq = 0;
  long read = 0;  ///< messages read from the bag (all topics)
  std::set<std::uint64_t> superseded;  ///< queued messages a later duplicate replaced (keep_last)
  std::map<std::string, std::map<std::string, long>> dropped;  ///< stream -> reason -> count

  [[noreturn]] void Fail(const Topic& t, const std::string& what) const {
    const std::string topic = t.bag_topic == t.name ? "'" + t.name + "'" : "'" + t.bag_topic + "' (stream '" + t.name + "')";
    throw DataError(path + ": topic " + topic + " message " + std::to_string(t.index) + ": " + what);
  }

  /// Reads and converts the next bag message; false at the end of the bag.
  bool ReadOne() {
    try {
      if (!started) {
        it = view->begin();
        started = true;
      } else {
        ++it;
      }
      if (it == view->end()) return false;
    } catch (const std::exception& e) {
      throw DataError(path + ": cannot read the bag after " + std::to_string(read) + " messages: " + e.what());
    }
    ++read;
    const rosbag::MessageInstance& mi = *it;
    auto found = topics.find(mi.getTopic());
    if (found == topics.end()) return true;  // the query selects configured topics only
    for (Topic& t : found->second) Convert(mi, t);
    return true;
  }

  /// Converts one bag message for one configured stream and queues it.
  void Convert(const rosbag::MessageInstance& mi, Topic& t) {
    ++t.index;
    if (mi.getDataType() != t.conv->ros_type)
      Fail(t, "message type is " + mi.getDataType() + ", the topic was configured as " + t.conv->ros_type);
    Decoded d;
    try {
      d = t.conv->decode(mi);
    } catch (const std::exception& e) {
      Fail(t, std::string("cannot decode the ") + t.conv->ros_type + " message: " + e.what());
    }
    Measurement m;
    m.topic = t.name;
    m.type = t.conv->kestrel_type;
    m.values = std::move(d.values);
    m.covariance = std::move(d.covariance);
    m.label = std::move(d.label);
    m.origin = path + ":" + t.name + "#" + std::to_string(t.index);
    if (t.conv->sensor_frame) m.frame_id = StripSlash(d.frame_id);
    const ros::Time& rt = mi.getTime();
    if (t.use_header && d.header_stamp) {
      if (*d.header_stamp == 0) Fail(t, "header.stamp is 0 (not set by the publisher); use `stamp: receive` for this topic");
      m.stamp = *d.header_stamp;
    } else {
      m.stamp = FromRosTime(rt.sec, rt.nsec);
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
      if (n != 0.0 && std::abs(n - 1.0) > 1e-3)
        Fail(t, "orientation is not a unit quaternion (norm " + std::to_string(n) + ")");
    }
    if (m.type == "pose") {
      const double n = m.values.tail<4>().norm();
      if (std::abs(n - 1.0) > 1e-3)
        Fail(t, "orientation is not a unit quaternion (norm " + std::to_string(n) + ")");
    }
    if (!t.frame_id.empty() && StripSlash(d.frame_id) != StripSlash(t.frame_id))
      Fail(t, std::string(t.conv->kestrel_type == "velocity" && t.conv->ros_type == "nav_msgs/Odometry"
                              ? "child_frame_id"
                              : "header.frame_id") +
                  " is '" + d.frame_id + "', expected '" + t.frame_id + "' (frame_id:)");
    if (t.last && m.stamp == *t.last && t.duplicates != "error") {
      const bool exact = m.values == t.last_values && m.label == t.last_label;
      if (t.duplicates == "drop_exact" && exact) {
        ++dropped[t.name]["exact duplicate message (duplicates: drop_exact)"];
        return;
      }
      if (t.duplicates == "keep_last") {
        if (t.last_delivered)
          Fail(t, "stamp " + FormatSeconds(m.stamp) + " repeats the previous message's, which was delivered already "
                  "(duplicates: keep_last keeps a message within reorder_window_s of the newest stamp; increase it)");
        superseded.insert(t.last_seq);
        ++dropped[t.name]["duplicated stamp, an earlier message replaced (duplicates: keep_last)"];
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
    t.last_seq = seq;
    t.last_delivered = false;
    if (last_released && m.stamp < *last_released)
      Fail(t, "stamp " + FormatSeconds(m.stamp) + " s arrives after a measurement of " + last_released_topic +
                  " at " + FormatSeconds(*last_released) + " s was delivered: it is more than reorder_window_s = " +
                  FormatSeconds(window) + " s behind the newest stamp read (" + FormatSeconds(*newest) +
                  " s); increase reorder_window_s");
    if (!newest || m.stamp > *newest) newest = m.stamp;
    heap.push({std::move(m), t.rank, seq++, &t.last_delivered, &t.last_seq});
  }
};

RosbagSource::RosbagSource(const SourceSetup& setup) : impl_(std::make_unique<Impl>()) {
  const Params& p = setup.params;
  Impl& I = *impl_;
  const std::filesystem::path file = std::filesystem::path(p.String("file")).lexically_normal();
  I.path = file.string();
  // The schema bounds the window (0..kMaxReorderWindowS); checked again here because a window
  // outside int64 nanoseconds made FromSeconds return INT64_MIN and the release test overflow.
  const double window_s = p.Double("reorder_window_s");
  if (!(window_s >= 0 && window_s <= kMaxReorderWindowS))
    p.Fail("reorder_window_s", "expected a number >= 0, <= " + std::to_string(static_cast<long>(kMaxReorderWindowS)) +
                                   " s, got " + std::to_string(window_s));
  I.window = FromSeconds(window_s);
  const auto& cfg = p.Map("topics");
  if (cfg.empty()) p.Fail("topics", "expected at least one topic: {<topic>: {type: <kestrel type>}}");
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) p.Fail("file", "file not found: " + I.path);
  if (!std::filesystem::is_regular_file(file, ec)) p.Fail("file", "not a file: " + I.path);
  // The record structure first (every length and offset librosbag would trust);
  // the chunks this walk cannot see into (compressed) are read once in a child.
  if (CheckBagFormat(I.path).compressed_chunks > 0) ProbeBag(I.path);
  try {
    I.bag.open(I.path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw DataError(I.path + ": not a readable ROS bag (truncated, unindexed or not a bag): " + e.what());
  }

  // What the bag holds: topic -> ROS types (and md5sums), message counts.
  std::map<std::string, std::set<std::pair<std::string, std::string>>> in_bag;
  std::map<std::string, std::size_t> counts;
  try {
    rosbag::View all(I.bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) in_bag[c->topic].insert({c->datatype, c->md5sum});
    for (const auto& [topic, types] : in_bag) counts[topic] = rosbag::View(I.bag, rosbag::TopicQuery(topic)).size();
  } catch (const std::exception& e) {
    throw DataError(I.path + ": cannot read the bag's index: " + e.what());
  }
  auto listing = [&] {
    std::vector<std::string> v;
    for (const auto& [topic, types] : in_bag) {
      std::vector<std::string> names;
      for (const auto& t : types) names.push_back(t.first);
      v.push_back(topic + " (" + Join(names, " / ") + ", " + std::to_string(counts[topic]) + " messages)");
    }
    return v.empty() ? std::string("none") : Join(v);
  };

  DiagnosticSink sink;
  const bool header_default = p.String("stamp") == "header";
  std::vector<std::string> selected;
  int rank = 0;
  for (const auto& [stream, tp] : cfg) {
    const std::string& ktype = tp->String("type");
    const std::string name = tp->Has("ros_topic") ? tp->String("ros_topic") : stream;
    auto b = in_bag.find(name);
    if (b == in_bag.end()) {
      sink.Add(tp->Has("ros_topic") ? tp->Where("ros_topic") : tp->where(),
               tp->Has("ros_topic") ? tp->KeyPath("ros_topic") : tp->key_path(),
               "topic '" + name + "' is not in " + I.path + "; the bag has: " + listing());
      continue;
    }
    if (b->second.size() != 1) {
      std::vector<std::string> names;
      for (const auto& t : b->second) names.push_back(t.first + " (md5 " + t.second + ")");
      sink.Add(tp->where(), tp->key_path(),
               "topic '" + name + "' in " + I.path + " has several message types: " + Join(names));
      continue;
    }
    const std::string& ros_type = b->second.begin()->first;
    const std::string& md5 = b->second.begin()->second;
    const std::string field = tp->Has("field") ? tp->String("field") : "";
    const std::string where = "topic '" + name + "' in " + I.path + " is " + ros_type;
    if (const std::string why = RefusedReason(ros_type); !why.empty()) {
      sink.Add(tp->Where("type"), tp->KeyPath("type"), where + ", which cannot produce " + ktype + ": " + why);
      continue;
    }
    const std::vector<std::string> can = ProducibleTypes(ros_type);
    if (can.empty()) {
      sink.Add(tp->Where("type"), tp->KeyPath("type"),
               where + ", which this source does not read; supported ROS types: " + Join(SupportedRosTypes()));
      continue;
    }
    const Conversion* conv = FindConversion(ros_type, ktype, "");
    if (!conv) {
      sink.Add(tp->Where("type"), tp->KeyPath("type"),
               where + ", which cannot produce " + ktype + "; it can produce: " + Join(can));
      continue;
    }
    if (!field.empty()) {
      conv = FindConversion(ros_type, ktype, field);
      if (!conv) {
        sink.Add(tp->Where("field"), tp->KeyPath("field"),
                 where + ": no field '" + field + "' for type " + ktype + "; fields: " + Join(FieldsFor(ros_type, ktype)));
        continue;
      }
    }
    if (md5 != "*" && md5 != conv->md5sum()) {
      sink.Add(tp->where(), tp->key_path(),
               where + " with md5sum " + md5 + ", but this build's " + ros_type + " definition has md5sum " +
                   conv->md5sum() + " (a different message definition)");
      continue;
    }
    Impl::Topic t;
    t.name = stream;
    t.bag_topic = name;
    t.rank = rank++;  // cfg is a std::map: stream name order
    t.conv = conv;
    t.use_header = conv->has_header && (tp->Has("stamp") ? tp->String("stamp") == "header" : header_default);
    t.offset = FromSeconds(tp->Double("time_offset_s"));
    t.duplicates = tp->String("duplicates");
    if (tp->Has("frame_id")) {
      if (!conv->has_header)
        sink.Add(tp->Where("frame_id"), tp->KeyPath("frame_id"), ros_type + " has no header (no frame_id to check)");
      t.frame_id = tp->String("frame_id");
    }
    if (I.topics[name].empty()) selected.push_back(name);
    TopicInfo info{stream, ktype, I.path, ""};
    if (conv->sensor_frame) info.frame_id = FirstFrameId(I.bag, name, *conv);
    I.topics[name].push_back(t);
    topics_.push_back(std::move(info));
  }
  sink.ThrowIfAny();
  try {
    I.view = std::make_unique<rosbag::View>(I.bag, rosbag::TopicQuery(selected));
  } catch (const std::exception& e) {
    throw DataError(I.path + ": cannot read the bag's index: " + e.what());
  }
}

RosbagSource::~RosbagSource() = default;

std::map<std::string, std::map<std::string, long>> RosbagSource::Dropped() const { return impl_->dropped; }

std::optional<Measurement> RosbagSource::Next() {
  Impl& I = *impl_;
  while (true) {
    // Strictly older than the window: equal stamps are all read before any is released.
    // newest - stamp, not stamp < newest - window: stamps are >= 0 (ROS time) and newest is the
    // largest stamp read, so the difference is in [0, newest] and cannot overflow.
    if (!I.heap.empty() && (I.exhausted || *I.newest - I.heap.top().m.stamp > I.window)) {
      Pending& top = const_cast<Pending&>(I.heap.top());
      if (I.superseded.erase(top.seq)) {  // replaced by a later message of the same stamp
        I.heap.pop();
        continue;
      }
      Measurement m = std::move(top.m);
      if (*top.topic_last_seq == top.seq) *top.delivered = true;
      I.heap.pop();
      I.last_released = m.stamp;
      I.last_released_topic = m.topic;
      return m;
    }
    if (I.exhausted) return std::nullopt;
    if (!I.ReadOne()) {
      I.exhausted = true;
      for (const auto& [name, streams] : I.topics)
        if (streams.front().index < 0) throw DataError(I.path + ": topic '" + name + "' has no messages");
    }
  }
}

}  // namespace kestrel::rosbag_source
