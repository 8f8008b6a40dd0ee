#include "bag_kind.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>

namespace kestrel::ros_common {

BagKind DetectBagKind(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    return std::filesystem::is_regular_file(std::filesystem::path(path) / "metadata.yaml", ec) ? BagKind::kRos2Folder
                                                                                              : BagKind::kOther;
  std::ifstream in(path, std::ios::binary);
  char head[16] = {};
  in.read(head, sizeof head);
  const auto n = static_cast<std::size_t>(in.gcount());
  auto starts = [&](const char* magic, std::size_t len) { return n >= len && std::memcmp(head, magic, len) == 0; };
  if (starts("#ROSBAG V", 9)) return BagKind::kRos1;
  if (starts("\x89MCAP", 5)) return BagKind::kMcap;
  if (starts("SQLite format 3\0", 16)) return BagKind::kSqlite;
  return BagKind::kOther;
}

std::string Describe(BagKind kind) {
  switch (kind) {
    case BagKind::kRos1: return "a ROS1 bag";
    case BagKind::kRos2Folder: return "a ROS 2 bag folder (metadata.yaml)";
    case BagKind::kMcap: return "an MCAP file (ROS 2 storage)";
    case BagKind::kSqlite: return "an SQLite database (ROS 2 .db3 storage)";
    case BagKind::kOther: break;
  }
  return "not a bag";
}

}  // namespace kestrel::ros_common
