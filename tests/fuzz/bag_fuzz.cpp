// Fuzz target: the ROS1 bag data source. Input: a first line with the topics
// to read (a YAML flow mapping, e.g. "{/imu: {type: imu}, /pos: {type:
// position}}"), then the bytes of the bag. Every message is read.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kestrel;
  const auto parts = fuzz::SplitFirstLine(data, size);
  const std::string topics(parts.first);
  const std::string file = fuzz::WriteFile("data.bag", parts.second);
  fuzz::ExpectOnlyKestrelErrors([&] {
    fuzz::ReadAllFromSource("rosbag", "source: rosbag\nfile: " + file + "\ntopics: " + topics + "\n");
  });
  return 0;
}
