// What kind of recording a path is, from its first bytes (or, for a folder, its
// metadata.yaml), so that each bag source can tell a user who gave it the other
// kind which source reads it.
#pragma once

#include <string>

namespace kestrel::ros_common {

enum class BagKind {
  kOther,       ///< none of these (or unreadable)
  kRos1,        ///< "#ROSBAG V2.0"
  kRos2Folder,  ///< a folder with a metadata.yaml
  kMcap,        ///< MCAP magic
  kSqlite,      ///< "SQLite format 3"
};

BagKind DetectBagKind(const std::string& path);

/// "a ROS 2 bag folder", "an MCAP file (ROS 2)", ... for messages.
std::string Describe(BagKind kind);

}  // namespace kestrel::ros_common
