// plugins/rosbag_source/bag_format_check.hpp: the checked walk over a ROS1 bag's
// records. Bags that librosbag writes (plain, lz4, bz2, many chunks) and the real
// test1.bag pass; damaged lengths, offsets and fields are errors naming the byte;
// and no damaged byte anywhere in a plain bag crashes the source, which no longer
// reads such a bag in a check process first.
#include <gtest/gtest.h>

#include <geometry_msgs/PointStamped.h>
#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>

#include <cstring>
#include <fstream>

#include "kestrel/data_source.hpp"
#include "kestrel/error.hpp"
#include "open_source.hpp"
#include "plugins/plugin_registry.hpp"
#include "rosbag_source/bag_format_check.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

using rosbag_source::CheckBagFormat;

void WriteBag(const std::string& path, rosbag::compression::CompressionType compression, std::uint32_t chunk_bytes,
              int n = 50) {
  rosbag::Bag bag;
  bag.open(path, rosbag::bagmode::Write);
  bag.setCompression(compression);
  bag.setChunkThreshold(chunk_bytes);
  for (int i = 0; i < n; ++i) {
    const ros::Time t(1432235498, static_cast<std::uint32_t>(i) * 10000000u);
    sensor_msgs::Imu imu;
    imu.header.stamp = t;
    imu.header.frame_id = "imu_link";
    imu.linear_acceleration.z = 9.81;
    imu.angular_velocity.z = 0.01 * i;
    bag.write("/imu", t, imu);
    if (i % 5 == 0) {
      geometry_msgs::PointStamped p;
      p.header.stamp = t;
      p.header.frame_id = "map";
      p.point.x = i;
      bag.write("/point", t, p);
    }
  }
  bag.close();
}

std::string Bytes(const std::string& path) { return test::ReadText(path); }
void Put(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string ErrorOf(const std::string& path) {
  try {
    CheckBagFormat(path);
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

TEST(BagFormatCheck, BagsLibrosbagWritesPass) {
  test::TempDir dir;
  struct Case {
    const char* name;
    rosbag::compression::CompressionType c;
    std::uint32_t chunk;
  };
  for (const Case& k : {Case{"plain", rosbag::compression::Uncompressed, 768 * 1024},
                        Case{"many_chunks", rosbag::compression::Uncompressed, 600},
                        Case{"lz4", rosbag::compression::LZ4, 2000}, Case{"bz2", rosbag::compression::BZ2, 2000}}) {
    const std::string path = dir.File(std::string(k.name) + ".bag");
    WriteBag(path, k.c, k.chunk);
    rosbag_source::BagFormatSummary s;
    ASSERT_NO_THROW(s = CheckBagFormat(path)) << k.name << ": " << ErrorOf(path);
    EXPECT_GE(s.chunks, 1) << k.name;
    EXPECT_GE(s.connections, 2) << k.name;
    if (k.c == rosbag::compression::Uncompressed) {
      EXPECT_EQ(s.compressed_chunks, 0) << k.name;
      EXPECT_EQ(s.messages_in_plain_chunks, 60) << k.name;
    } else {
      EXPECT_EQ(s.compressed_chunks, s.chunks) << k.name;
    }
    if (std::string(k.name) == "many_chunks") EXPECT_GT(s.chunks, 5);
  }
}

TEST(BagFormatCheck, TheRealTest1BagPasses) {
  const std::string path = KESTREL_ROSBAG_TEST1_BAG;
  if (path.empty() || path.find("NOTFOUND") != std::string::npos) GTEST_SKIP() << "test1.bag not found";
  const auto s = CheckBagFormat(path);
  EXPECT_GT(s.chunks, 0);
  EXPECT_GT(s.records, 10);
  RecordProperty("chunks", static_cast<int>(s.chunks));
  RecordProperty("compressed_chunks", static_cast<int>(s.compressed_chunks));
}

TEST(BagFormatCheck, DamagedLengthsOffsetsAndFieldsNameTheByte) {
  test::TempDir dir;
  const std::string good = dir.File("good.bag"), bad = dir.File("bad.bag");
  WriteBag(good, rosbag::compression::Uncompressed, 768 * 1024);
  const std::string bytes = Bytes(good);
  auto field = [&](const std::string& name) {  // offset of a header field's value
    const std::size_t at = bytes.find(name + "=");
    EXPECT_NE(at, std::string::npos) << name;
    return at + name.size() + 1;
  };
  auto with = [&](std::size_t at, const void* v, std::size_t n) {
    std::string b = bytes;
    std::memcpy(&b[at], v, n);
    Put(bad, b);
    return ErrorOf(bad);
  };
  const std::uint32_t huge = 0xFFFFFFF0u;
  std::string e = with(13, &huge, 4);  // the bag header's header length
  EXPECT_NE(e.find(bad + ": not a valid ROS bag: a record header of 4294967280 bytes runs past the end at byte 13"),
            std::string::npos) << e;
  const std::uint64_t far = bytes.size() + 100;
  e = with(field("index_pos"), &far, 8);
  EXPECT_NE(e.find("the bag header's index_pos " + std::to_string(far) + " is not the start of a record"),
            std::string::npos) << e;
  std::uint32_t size;
  std::memcpy(&size, &bytes[field("size")], 4);
  const std::uint32_t wrong = size + 1;
  e = with(field("size"), &wrong, 4);
  EXPECT_NE(e.find("an uncompressed chunk whose size field (" + std::to_string(wrong) + ") is not its data length (" +
                   std::to_string(size) + ")"), std::string::npos) << e;
  e = with(field("compression"), "zzzz", 4);
  EXPECT_NE(e.find("unknown chunk compression 'zzzz'"), std::string::npos) << e;
  // The first index entry's offset: walk the top-level records to the first index data.
  auto le32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, &bytes[at], 4);
    return v;
  };
  std::size_t entry_offset = 0;
  for (std::size_t at = 13; at + 8 < bytes.size();) {
    const std::uint32_t hlen = le32(at), dlen = le32(at + 4 + hlen);
    if (bytes.substr(at + 4, hlen).find(std::string("op=\x04", 4)) != std::string::npos) {
      entry_offset = at + 4 + hlen + 4 + 8;  // past the data length and the entry's time
      break;
    }
    at += 8 + hlen + dlen;
  }
  ASSERT_GT(entry_offset, 0u);
  const std::uint32_t nowhere = 3;
  e = with(entry_offset, &nowhere, 4);
  EXPECT_NE(e.find("an index entry points at byte 3 of its chunk, where no message record starts"), std::string::npos)
      << e;
  // Cut short: the error names where.
  Put(bad, bytes.substr(0, bytes.size() - 7));
  e = ErrorOf(bad);
  EXPECT_NE(e.find("runs past the end at byte"), std::string::npos) << e;
}

// The source reads a plain bag with no check process, so the walk is what keeps
// librosbag safe: every damaged byte (two bytes at a position) gives an
// error or data, never a crash (in the sanitizer build, never a report).
// (Every 7th position: about 3,000 damaged bags.)
TEST(BagFormatCheck, NoDamagedByteOfAPlainBagCrashesTheSource) {
  test::TempDir dir;
  const std::string good = dir.File("good.bag"), bad = dir.File("bad.bag");
  WriteBag(good, rosbag::compression::Uncompressed, 900, 20);
  const std::string bytes = Bytes(good);
  PluginRegistry registry;
  registry.Scan({KESTREL_BUNDLED_PLUGIN_DIR});
  int refused_by_the_walk = 0, read = 0, errors_later = 0;
  for (std::size_t n = 0; n + 1 < bytes.size(); n += 7) {
    std::string b = bytes;
    b[n] = static_cast<char>(b[n] ^ 0x5A);
    b[n + 1] = static_cast<char>(0xFF);
    Put(bad, b);
    if (!ErrorOf(bad).empty()) {
      ++refused_by_the_walk;
      continue;
    }
    try {
      auto s = test::OpenSource(registry, "rosbag", dir.File("p.yaml"),
                                "file: bad.bag\ntopics:\n  /imu: {type: imu}\n  /point: {type: position}\n");
      while (s->Next()) {
      }
      ++read;
    } catch (const Error&) {
      ++errors_later;
    }
  }
  RecordProperty("refused_by_the_walk", refused_by_the_walk);
  RecordProperty("read", read);
  RecordProperty("errors_later", errors_later);
  EXPECT_GT(refused_by_the_walk, 0);
  EXPECT_GT(read + errors_later, 0);
}

}  // namespace
}  // namespace kestrel
