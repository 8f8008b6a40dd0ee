// Data source "rosbag2": selected topics of a ROS 2 bag (a folder with a
// metadata.yaml, or one .mcap or .db3 file; bag2.hpp), CDR messages decoded
// (ros2_messages.hpp) and converted by the table the ROS1 source uses
// (ros_common/ros_conversions.hpp), delivered in nondecreasing stamp order by
// the same bounded reordering (ros_common::StreamMerger).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/data_source.hpp"

namespace kestrel::rosbag2 {

class Rosbag2Source final : public DataSource {
 public:
  explicit Rosbag2Source(const SourceSetup& setup);
  ~Rosbag2Source() override;
  std::vector<TopicInfo> Topics() const override { return topics_; }
  std::optional<Measurement> Next() override;
  std::map<std::string, std::map<std::string, long>> Dropped() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<TopicInfo> topics_;
};

}  // namespace kestrel::rosbag2
