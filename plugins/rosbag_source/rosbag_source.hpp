// Data source "rosbag": selected topics of a ROS1 bag (read with Debian's
// librosbag_storage), converted to Kestrel measurements (ros_messages.hpp)
// and delivered in nondecreasing stamp order (ros_common::StreamMerger, shared
// with the ROS 2 source).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/data_source.hpp"

namespace kestrel::rosbag_source {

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
