// The part of a ROS bag data source that knows no storage format, shared by
// "rosbag" (ROS1) and "rosbag2" (ROS 2): the pipeline's `topics:` resolved
// against what the bag holds, and the streams' checks and bounded reordering.
//
// A bag is ordered by receive time; header stamps of different topics may be
// out of order. Messages are held in a min-heap on the stamp and released once
// the newest stamp seen is `reorder_window_s` past them; a message whose stamp
// is earlier than one already delivered is a DataError naming the topic and
// the message index (0-based within its topic). Equal stamps are delivered in
// stream name order (as the csv source does: the engine's result may depend on
// the order of equal stamps, and a bag's order of equal receive times is not
// defined), then in bag order.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <queue>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "kestrel/data_source.hpp"
#include "kestrel/error.hpp"
#include "kestrel/params.hpp"
#include "ros_conversions.hpp"

namespace kestrel::ros_common {

/// Upper bound of `reorder_window_s` (one day): far beyond any skew between header stamps and
/// receive times, and well inside int64 nanoseconds.
constexpr double kMaxReorderWindowS = 86400;

/// What a bag holds on one topic.
struct BagTopic {
  /// (ROS type as the bag spells it, the definition's version id: ROS1 md5sum, "" when none).
  std::set<std::pair<std::string, std::string>> types;
  std::size_t count = 0;  ///< messages
};

/// One configured stream: the messages of bag topic `bag_topic`, converted by `conv`.
struct Stream {
  std::string name;       ///< the stream's name (the topic the pipeline sees)
  std::string bag_topic;  ///< the bag topic it reads (ros_topic:, default the name)
  std::string ros_type;   ///< as the bag spells it (ConversionInfo::ros_type is the table's spelling)
  int rank = 0;           ///< position in name order
  const ConversionInfo* conv = nullptr;  ///< an entry of the source's conversion table
  bool use_header = true;
  Time offset = 0;                   ///< time_offset_s, added to every stamp
  std::string frame_id;              ///< expected header.frame_id ("" = not checked)
  std::string duplicates = "error";  ///< a message with the previous one's stamp: error, drop_exact, keep_last
  // Reading state.
  long index = -1;  ///< index of the last message read, 0-based within the topic
  std::optional<Time> last;
  Eigen::VectorXd last_values;  ///< of the last message queued
  std::string last_label;
  std::uint64_t last_seq = 0;
  bool last_delivered = false;  ///< the last queued message has left the queue
};

/// How a source's bag differs from the other's, for ConfigureStreams.
struct StreamSetup {
  bool ros2 = false;  ///< the bag spells types pkg/msg/Name
  /// The error text when the bag's version id of a type is not this build's ("" = fine).
  std::function<std::string(const ConversionInfo&, const std::string& version)> check_version;
  /// The frame of a topic's first message ("" when unknown), for TopicInfo::frame_id.
  std::function<std::string(const std::string& bag_topic, const ConversionInfo&)> first_frame_id;
};

/// `reorder_window_s` of a source's parameters, checked.
Time ReorderWindow(const Params& p);

/// "/a" -> "a".
inline std::string StripSlash(const std::string& s) { return !s.empty() && s[0] == '/' ? s.substr(1) : s; }

std::string Join(const std::vector<std::string>& v, const std::string& sep = ", ");

/// Streams in stamp order, from the messages a source reads in bag order.
class StreamMerger {
 public:
  StreamMerger(std::string path, Time window) : path_(std::move(path)), window_(window) {}

  /// Resolves the pipeline's `topics:` (params of a rosbag-like source) against the bag: every
  /// error (a topic not in the bag, a type it cannot produce, a field, a version) is collected
  /// with its file:line and thrown together. Returns the sources' TopicInfo, in stream order.
  std::vector<TopicInfo> ConfigureStreams(const Params& p, const std::map<std::string, BagTopic>& in_bag,
                                          const std::vector<const ConversionInfo*>& table, const StreamSetup& setup);

  /// The bag topics the streams read, in name order.
  std::vector<std::string> BagTopics() const;
  /// The streams reading `bag_topic`, or nullptr.
  std::vector<Stream>* StreamsOf(const std::string& bag_topic);

  [[noreturn]] void Fail(const Stream& s, const std::string& what) const;

  /// One message of `s`, received at `receive`: counted (its index), decoded by `decode` (an
  /// exception there is an error naming the message), checked and queued.
  template <class F>
  void Take(Stream& s, Time receive, F&& decode) {
    ++s.index;
    Decoded d;
    try {
      d = decode();
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      Fail(s, "cannot decode the " + s.ros_type + " message: " + e.what());
    }
    Queue(s, std::move(d), receive);
  }

  /// The next measurement in stamp order; `read_one` reads (and Take()s) one more bag message
  /// and returns false at the end of the bag. At the end, a stream without messages is an error.
  std::optional<Measurement> Next(const std::function<bool()>& read_one);

  const std::map<std::string, std::map<std::string, long>>& Dropped() const { return dropped_; }

 private:
  struct Pending {
    Measurement m;
    int rank = 0;           ///< the stream's position in name order
    std::uint64_t seq = 0;  ///< bag order
    Stream* stream = nullptr;  ///< into streams_, which does not change after ConfigureStreams
  };
  struct Later {
    bool operator()(const Pending& a, const Pending& b) const {
      if (a.m.stamp != b.m.stamp) return a.m.stamp > b.m.stamp;
      if (a.rank != b.rank) return a.rank > b.rank;
      return a.seq > b.seq;
    }
  };
  void Queue(Stream& s, Decoded d, Time receive);

  std::string path_;
  Time window_ = 0;
  std::map<std::string, std::vector<Stream>> streams_;  ///< bag topic -> the streams read from it
  std::priority_queue<Pending, std::vector<Pending>, Later> heap_;
  bool exhausted_ = false;
  std::optional<Time> newest_;         ///< newest stamp read so far
  std::optional<Time> last_released_;  ///< stamp of the last delivered measurement
  std::string last_released_topic_;
  std::uint64_t seq_ = 0;
  std::set<std::uint64_t> superseded_;  ///< queued messages a later duplicate replaced (keep_last)
  std::map<std::string, std::map<std::string, long>> dropped_;  ///< stream -> reason -> count
};

}  // namespace kestrel::ros_common
