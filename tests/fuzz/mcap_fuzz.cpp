// Fuzz target: the rosbag2 data source on an MCAP file (the storage that Kestrel parses
// itself: records, chunks, zstd/lz4, summary, CDR). Input: a first line with the topics to
// read (a YAML flow mapping, e.g. "{/imu: {type: imu}, /f64: {type: scalar}}"), then the
// bytes of the .mcap file. Every message is read.
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kestrel;
  const auto parts = fuzz::SplitFirstLine(data, size);
  const std::string topics(parts.first);
  const std::string file = fuzz::WriteFile("data.mcap", parts.second);
  fuzz::ExpectOnlyKestrelErrors([&] {
    fuzz::ReadAllFromSource("rosbag2", "source: rosbag2\nfile: " + file + "\ntopics: " + topics + "\n");
  });
  return 0;
}
