// Data source "rosbag": selected topics of a ROS1 bag (read with Debian's
// librosbag_storage), converted to Kestrel measurements (ros_messages.hpp)
// and delivered in nondecreasing stamp order.
//
// A bag is ordered by receive time; header stamps of different topics may be
// out of order. Messages are held in a min-heap on the stamp and released once
// the newest stamp seen is `reorder_window_s` past them; a message whose stamp
// is earlier than one already delivered is a DataError naming the topic and
// the message index (0-based within its topic).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/data_source.hpp"

namespace kestrel::rosbag_source {

/// Upper bound of `reorder_window_s` (one day): far beyond any skew between header stamps and
/// receive times, and well inside int64 nanoseconds.
constexpr double kMaxReorderWindowS = 86400;

class RosbagSource final : public DataSource {
 public:
  explicit RosbagSource(const SourceSetup& setup);
  ~RosbagSource() override;
  std::vector<TopicInfo> Topics() const override { return topics_; }
  std::optional<Measurement> Next() override;
  std::map<std::string, std::map<std::string, long>> Dropped() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<TopicInfo> topics_;
};

}  // namespace kestrel::rosbag_source
