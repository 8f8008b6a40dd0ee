// The parameters and the documentation that the ROS1 ("rosbag") and ROS 2
// ("rosbag2") data sources share: `stamp`, `reorder_window_s` and `topics:`
// (type, field, stamp, frame_id, duplicates, time_offset_s, ros_topic), and
// the description of what they do (streams, frames, covariance, stamps,
// duplicates, clocks, order).
#pragma once

#include <string>

#include "kestrel/plugin.hpp"

namespace kestrel::ros_common {

/// Adds `stamp`, `reorder_window_s` and `topics` to a source's schema.
void AddStreamParams(ParamSchema& schema);

/// The Markdown sections on streams, frames, covariance, stamps, duplicates, clocks and order.
std::string StreamDocs();

}  // namespace kestrel::ros_common
