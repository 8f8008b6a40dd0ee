// The simulator's ROS 2 bag output (plugins/rosbag2_source's writer): the same
// topics, messages and stamps as the ROS1 bag (bag_writer.hpp), CDR-serialised
// into a bag folder OUT/<rosbag2_name>/ with a metadata.yaml and one MCAP
// (zstd chunks, with a summary) or SQLite file, as `ros2 bag record` writes.
// Differences from ROS1: a ROS 2 header has no seq; stamps are int32 seconds,
// so they must be in (0, 2^31) s.
#pragma once

#include <string>

#include "sim_streams.hpp"

namespace kestrel::sim {

/// Writes the bag folder `folder` (`<folder>.tmp.<pid>/`, renamed when complete; see
/// rosbag2::Bag2Writer for what it replaces). storage:
/// "mcap" or "sqlite3"; compression (MCAP chunks): "zstd", "lz4" or "none". Throws kestrel::Error naming the folder and the stream that cannot be
/// written (a stamp out of range, kBias with in_bag).
void WriteBag2(const SimData& data, const std::string& folder, const std::string& storage,
               const std::string& compression = "zstd");

}  // namespace kestrel::sim
