// The rosbag2 data source: CDR against hand-made bytes (alignment, big endian),
// the MCAP and SQLite storage round trip (every compression, with and without
// chunks and summary), the summary's chunk index used to skip chunks, every
// message type through the plugin, every error the issue names, and the study
// pipeline on the simulator's ROS 2 bags equal to its ROS1 bag run.
// Interoperability with an independent writer: tests/rosbag2/interop (npm).
#include <gtest/gtest.h>

#include <sqlite3.h>
#include <zstd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "bag2.hpp"
#include "open_source.hpp"
#include "plugins/plugin_registry.hpp"
#include "ros2_definition.hpp"
#include "ros2_messages.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

namespace fs = std::filesystem;
namespace m2 = rosbag2::msg;

constexpr std::int32_t kSec = 1700000000;

m2::Header Hdr(std::int32_t sec, std::uint32_t ns, const std::string& frame) {
  m2::Header h;
  h.stamp = {sec, ns};
  h.frame_id = frame;
  return h;
}

std::vector<std::uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void WriteBytes(const std::string& path, const std::vector<std::uint8_t>& b) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

TEST(Cdr, AlignsEachPrimitiveToItsSizeAfterTheHeader) {
  m2::Range r;
  r.header = Hdr(1, 2, "ab");  // string "ab\0": length 3, then uint8 at offset 15, float32 aligned to 16
  r.radiation_type = 1;
  r.range = 2.5f;
  const auto b = rosbag2::ToCdr(r);
  // header 4 | sec 4 | nanosec 4 | len 4 | "ab\0" 3 | uint8 1 | 4 x float32 (aligned: offset 16 of the payload)
  ASSERT_EQ(b.size(), 4u + 4 + 4 + 4 + 3 + 1 + 16);
  EXPECT_EQ(b[1], 1);                            // little endian
  EXPECT_EQ(b[4 + 12], 'a');
  EXPECT_EQ(b[4 + 14], 0);                       // NUL
  EXPECT_EQ(b[4 + 15], 1);                       // radiation_type, no padding before a uint8
  float range = 0;
  std::memcpy(&range, b.data() + 4 + 16 + 12, 4);
  EXPECT_EQ(range, 2.5f);
  const auto back = rosbag2::FromCdr<m2::Range>(b.data(), b.size());
  EXPECT_EQ(back.header.frame_id, "ab");
  EXPECT_EQ(back.range, 2.5f);

  m2::PointStamped p;  // float64 after a string: padded to 8
  p.header = Hdr(3, 4, "x");
  p.point = {1.5, -2.25, 1e300};
  const auto pb = rosbag2::ToCdr(p);
  ASSERT_EQ(pb.size(), 4u + 8 + 4 + 2 + 2 + 24);  // "x\0" at 12..13, pad to 16, three float64
  const auto pback = rosbag2::FromCdr<m2::PointStamped>(pb.data(), pb.size());
  EXPECT_EQ(pback.point.z, 1e300);
}

TEST(Cdr, ReadsBigEndianAndRefusesTruncatedOrForeignBytes) {
  // std_msgs/Float64 big endian: 00 00 00 00 | 8 bytes of 1.5 big endian.
  std::vector<std::uint8_t> be = {0, 0, 0, 0};
  double v = 1.5;
  std::uint8_t raw[8];
  std::memcpy(raw, &v, 8);
  for (int k = 7; k >= 0; --k) be.push_back(raw[k]);
  EXPECT_EQ(rosbag2::FromCdr<m2::Float64>(be.data(), be.size()).data, 1.5);
  auto cut = rosbag2::ToCdr(m2::PointStamped{Hdr(1, 1, "map"), {1, 2, 3}});
  cut.resize(cut.size() - 3);
  try {
    rosbag2::FromCdr<m2::PointStamped>(cut.data(), cut.size());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ends at byte"), std::string::npos) << e.what();
  }
  std::vector<std::uint8_t> pl = {0, 3, 0, 0, 1, 2, 3, 4};  // PL_CDR
  EXPECT_THROW(rosbag2::FromCdr<m2::Float64>(pl.data(), pl.size()), std::runtime_error);
}

/// Writes `n` messages on three topics into a bag folder; returns what was written.
struct Written {
  std::string topic;
  std::int64_t t;
  std::vector<std::uint8_t> data;
};
std::vector<Written> WriteSample(const std::string& folder, const std::string& storage,
                                 const rosbag2::McapWriteOptions& o, int n) {
  rosbag2::Bag2Writer w(folder, storage, o);
  w.AddTopic("/imu", "sensor_msgs/msg/Imu", m2::Definition("sensor_msgs/msg/Imu"));
  w.AddTopic("/f64", "std_msgs/msg/Float64", m2::Definition("std_msgs/msg/Float64"));
  w.AddTopic("/rare", "std_msgs/msg/String", m2::Definition("std_msgs/msg/String"));
  std::vector<Written> out;
  for (int i = 0; i < n; ++i) {
    const std::int64_t t = std::int64_t{kSec} * 1000000000 + i * 5000000LL;
    m2::Imu imu;
    imu.header = Hdr(static_cast<std::int32_t>(t / 1000000000), static_cast<std::uint32_t>(t % 1000000000),
                     std::string(static_cast<std::size_t>(i % 7), 'f'));
    imu.linear_acceleration = {0.1 * i, -1e-9 * i, 9.81};
    out.push_back({"/imu", t, rosbag2::ToCdr(imu)});
    if (i % 3 == 0) out.push_back({"/f64", t, rosbag2::ToCdr(m2::Float64{std::sqrt(i + 0.5)})});
    if (i == n - 1) out.push_back({"/rare", t, rosbag2::ToCdr(m2::String{"last"})});
  }
  for (const auto& m : out) w.Write(m.topic, m.t, m.data);
  w.Close();
  return out;
}

std::vector<Written> ReadBack(const std::string& path, const std::set<std::string>& topics) {
  rosbag2::Bag2Reader r(path);
  r.Select(topics);
  std::vector<Written> out;
  rosbag2::StoredMessage m;
  while (r.Next(&m)) out.push_back({*m.topic, m.log_time, {m.data, m.data + m.size}});
  return out;
}

TEST(Rosbag2Storage, EveryStorageAndCompressionReadsBackEveryByte) {
  test::TempDir dir;
  struct Case {
    const char* name;
    const char* storage;
    rosbag2::McapWriteOptions o;
  };
  const std::vector<Case> cases = {
      {"zstd", "mcap", {rosbag2::McapCompression::kZstd, 4096, true}},
      {"lz4", "mcap", {rosbag2::McapCompression::kLz4, 4096, true}},
      {"none", "mcap", {rosbag2::McapCompression::kNone, 4096, true}},
      {"zstd_nosummary", "mcap", {rosbag2::McapCompression::kZstd, 4096, false}},
      {"unchunked", "mcap", {rosbag2::McapCompression::kNone, 0, true}},
      {"unchunked_nosummary", "mcap", {rosbag2::McapCompression::kNone, 0, false}},
      {"sqlite", "sqlite3", {}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string folder = dir.File(c.name);
    const auto written = WriteSample(folder, c.storage, c.o, 600);
    rosbag2::Bag2Reader r(folder);
    std::map<std::string, std::uint64_t> counts;
    for (const auto& t : r.Topics()) counts[t.name] = t.count;
    EXPECT_EQ(counts["/imu"], 600u);
    EXPECT_EQ(counts["/f64"], 200u);
    EXPECT_EQ(counts["/rare"], 1u);
    const auto back = ReadBack(folder, {"/imu", "/f64", "/rare"});
    ASSERT_EQ(back.size(), written.size());
    for (std::size_t k = 0; k < back.size(); ++k) {
      EXPECT_EQ(back[k].topic, written[k].topic) << k;
      EXPECT_EQ(back[k].t, written[k].t) << k;
      EXPECT_EQ(back[k].data, written[k].data) << k;
    }
    EXPECT_EQ(ReadBack(folder, {"/rare"}).size(), 1u);
  }
}

// With a summary, chunks that hold none of the selected topics are not read: a damaged chunk
// of other topics does not stop reading /rare; without the summary (a linear scan) it does.
TEST(Rosbag2Storage, TheChunkIndexSkipsChunksWithoutTheSelectedTopics) {
  test::TempDir dir;
  const std::string folder = dir.File("b");
  WriteSample(folder, "mcap", {rosbag2::McapCompression::kNone, 4096, true}, 600);
  const std::string file = folder + "/b_0.mcap";
  auto bytes = ReadBytes(file);
  // Damage the first chunk's records (uncompressed: the IMU's frame ids are plain text).
  const std::string needle = "ffffff";
  auto it = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
  ASSERT_NE(it, bytes.end());
  *it = 'X';
  WriteBytes(file, bytes);
  EXPECT_EQ(ReadBack(folder, {"/rare"}).size(), 1u);
  try {
    ReadBack(folder, {"/imu"});
    FAIL() << "the CRC should catch the damaged chunk";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("the chunk at byte"), std::string::npos) << e.what();
  }
}

std::size_t OpenFds() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

// Files that fail while they are opened (not MCAP, cut short, a damaged summary, not SQLite)
// leave no file descriptor or database handle behind.
TEST(Rosbag2Storage, FailedOpensLeakNothing) {
  test::TempDir dir;
  WriteSample(dir.File("b"), "mcap", {rosbag2::McapCompression::kZstd, 4096, true}, 200);
  auto bytes = ReadBytes(dir.File("b/b_0.mcap"));
  auto cut = bytes;
  cut.resize(bytes.size() / 2);
  WriteBytes(dir.File("cut.mcap"), cut);
  auto summary = bytes;
  for (std::size_t k = bytes.size() - 200; k < bytes.size() - 60; ++k) summary[k] ^= 0x5a;  // the summary's tail
  WriteBytes(dir.File("summary.mcap"), summary);
  test::WriteText(dir.File("text.mcap"), "\x89MCAP0\r\nnot really");
  test::WriteText(dir.File("bad.db3"), std::string("SQLite format 3") + '\0' + std::string(100, 'x'));
  const std::size_t before = OpenFds();
  int errors = 0;
  for (int i = 0; i < 50; ++i)
    for (const char* f : {"cut.mcap", "summary.mcap", "text.mcap", "bad.db3"}) {
      try {
        ReadBack(dir.File(f), {"/imu"});
      } catch (const DataError&) {
        ++errors;
      }
    }
  EXPECT_GE(errors, 150);  // (a damaged summary may still read: it is used only where it parses)
  EXPECT_EQ(OpenFds(), before);
}

// Messages written out of log-time order, in small chunks whose time ranges overlap: the
// reader gives file order, with the summary's chunk index as without it.
TEST(Rosbag2Storage, OverlappingChunksReadInFileOrderWithOrWithoutTheIndex) {
  test::TempDir dir;
  for (bool summary : {true, false}) {
    const std::string folder = dir.File(summary ? "with" : "without");
    rosbag2::Bag2Writer w(folder, "mcap", {rosbag2::McapCompression::kLz4, 600, summary});
    w.AddTopic("/a", "std_msgs/msg/Float64", "");
    w.AddTopic("/b", "std_msgs/msg/Float64", "");
    std::vector<Written> written;
    for (int i = 0; i < 300; ++i) {
      const std::int64_t t = std::int64_t{kSec} * 1000000000 + ((i * 7919) % 300) * 1000000LL;  // scrambled
      written.push_back({i % 3 ? "/a" : "/b", t, rosbag2::ToCdr(m2::Float64{1.0 * i})});
      w.Write(written.back().topic, t, written.back().data);
    }
    w.Close();
    const auto back = ReadBack(folder, {"/a", "/b"});
    ASSERT_EQ(back.size(), written.size());
    for (std::size_t k = 0; k < back.size(); ++k) {
      EXPECT_EQ(back[k].data, written[k].data) << k;
      EXPECT_EQ(back[k].t, written[k].t) << k;
    }
    std::size_t b = 0;
    for (const auto& m : ReadBack(folder, {"/b"})) EXPECT_EQ(m.data, written[3 * b++].data);
    EXPECT_EQ(b, 100u);
  }
}

// A bag folder whose metadata.yaml lists two files (a split recording), in the layout of
// metadata version 3 (paths with the folder's name) and of version 5, and with rosbag2's
// per-message zstd compression.
TEST(Rosbag2Storage, SplitBagsOldMetadataAndPerMessageCompression) {
  test::TempDir dir;
  const auto one = WriteSample(dir.File("one"), "sqlite3", {}, 50);
  const auto two = WriteSample(dir.File("two"), "mcap", {}, 30);
  fs::create_directories(dir.File("split"));
  fs::copy(dir.File("one/one_0.db3"), dir.File("split/split_0.db3"));
  fs::copy(dir.File("two/two_0.mcap"), dir.File("split/split_1.mcap"));
  const std::string meta = "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
                           "  relative_file_paths: [split_0.db3, split_1.mcap]\n";
  test::WriteText(dir.File("split/metadata.yaml"), meta);
  auto all = ReadBack(dir.File("split"), {"/imu", "/f64", "/rare"});
  ASSERT_EQ(all.size(), one.size() + two.size());
  EXPECT_EQ(all.front().data, one.front().data);
  EXPECT_EQ(all.back().data, two.back().data);
  rosbag2::Bag2Reader counted(dir.File("split"));
  for (const auto& t : counted.Topics())
    if (t.name == "/imu") EXPECT_EQ(t.count, 80u);
  test::WriteText(dir.File("split/metadata.yaml"),
                  "rosbag2_bagfile_information:\n  version: 3\n  storage_identifier: sqlite3\n"
                  "  relative_file_paths: [split/split_0.db3, split/split_1.mcap]\n");
  EXPECT_EQ(ReadBack(dir.File("split"), {"/imu"}).size(), 80u);
  test::WriteText(dir.File("split/metadata.yaml"),
                  "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
                  "  relative_file_paths: [../one/one_0.db3]\n");
  EXPECT_THROW(ReadBack(dir.File("split"), {"/imu"}), DataError);

  // compression_mode MESSAGE: every message's data is one zstd frame.
  fs::create_directories(dir.File("zmsg"));
  fs::copy(dir.File("one/one_0.db3"), dir.File("zmsg/zmsg_0.db3"));
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(dir.File("zmsg/zmsg_0.db3").c_str(), &db), SQLITE_OK);
  {
    sqlite3_stmt* sel = nullptr;
    sqlite3_stmt* upd = nullptr;
    sqlite3_prepare_v2(db, "SELECT id, data FROM messages", -1, &sel, nullptr);
    sqlite3_prepare_v2(db, "UPDATE messages SET data = ? WHERE id = ?", -1, &upd, nullptr);
    std::vector<std::pair<std::int64_t, std::vector<std::uint8_t>>> rows;
    while (sqlite3_step(sel) == SQLITE_ROW) {
      const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(sel, 1));
      rows.push_back({sqlite3_column_int64(sel, 0), {p, p + sqlite3_column_bytes(sel, 1)}});
    }
    sqlite3_finalize(sel);
    for (auto& [id, data] : rows) {
      std::vector<std::uint8_t> z(ZSTD_compressBound(data.size()));
      z.resize(ZSTD_compress(z.data(), z.size(), data.data(), data.size(), 3));
      sqlite3_reset(upd);
      sqlite3_bind_blob(upd, 1, z.data(), static_cast<int>(z.size()), SQLITE_TRANSIENT);
      sqlite3_bind_int64(upd, 2, id);
      ASSERT_EQ(sqlite3_step(upd), SQLITE_DONE);
    }
    sqlite3_finalize(upd);
  }
  sqlite3_close(db);
  test::WriteText(dir.File("zmsg/metadata.yaml"),
                  "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
                  "  compression_format: zstd\n  compression_mode: MESSAGE\n  relative_file_paths: [zmsg_0.db3]\n");
  const auto z = ReadBack(dir.File("zmsg"), {"/imu", "/f64", "/rare"});
  ASSERT_EQ(z.size(), one.size());
  for (std::size_t k = 0; k < z.size(); ++k) EXPECT_EQ(z[k].data, one[k].data) << k;
}

// The writer replaces only a ROS 2 bag folder, never anything else, and leaves a previous bag
// in place until the new one is complete.
TEST(Rosbag2Storage, TheWriterNeverRemovesWhatIsNotItsBag) {
  test::TempDir dir;
  fs::create_directories(dir.File("notes"));
  test::WriteText(dir.File("notes/thesis.tex"), "precious");
  EXPECT_THROW(WriteSample(dir.File("notes"), "mcap", {}, 5), Error);
  EXPECT_EQ(test::ReadText(dir.File("notes/thesis.tex")), "precious");
  // A folder with a metadata.yaml beside other files is not a bag this writer owns.
  test::WriteText(dir.File("notes/metadata.yaml"), "rosbag2_bagfile_information: {relative_file_paths: [a.mcap]}\n");
  EXPECT_THROW(WriteSample(dir.File("notes"), "mcap", {}, 5), Error);
  EXPECT_EQ(test::ReadText(dir.File("notes/thesis.tex")), "precious");
  EXPECT_THROW(rosbag2::Bag2Writer(dir.File("."), "mcap"), Error);
  // A folder named like another writer's temporary is not touched.
  fs::create_directories(dir.File("bag.tmp"));
  test::WriteText(dir.File("bag.tmp/keep"), "x");
  WriteSample(dir.File("bag"), "mcap", {}, 5);
  EXPECT_EQ(test::ReadText(dir.File("bag.tmp/keep")), "x");
  // A previous bag is replaced (mcap by sqlite: the old file goes with it).
  WriteSample(dir.File("bag"), "sqlite3", {}, 7);
  EXPECT_TRUE(fs::exists(dir.File("bag/bag_0.db3")));
  EXPECT_FALSE(fs::exists(dir.File("bag/bag_0.mcap")));
  EXPECT_EQ(ReadBack(dir.File("bag"), {"/imu"}).size(), 7u);
  // A writer that is not closed leaves nothing.
  { rosbag2::Bag2Writer w(dir.File("abandoned"), "mcap"); }
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find("abandoned"), std::string::npos) << e.path();
}

class Rosbag2SourceTest : public ::testing::Test {
 protected:
  void SetUp() override { registry_.Scan({KESTREL_BUNDLED_PLUGIN_DIR}); }

  std::vector<Measurement> ReadAll(const std::string& yaml) {
    auto s = test::OpenSource(registry_, "rosbag2", dir_.File("p.yaml"), yaml);
    std::vector<Measurement> out;
    while (auto m = s->Next()) out.push_back(std::move(*m));
    return out;
  }
  std::string ErrorOf(const std::string& yaml) {
    try {
      ReadAll(yaml);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }

  // One topic per supported type; two messages each; receive = stamp + 5 ms.
  void WriteAllTypes(const std::string& folder, const std::string& storage) {
    rosbag2::Bag2Writer w(folder, storage);
    auto topic = [&](const std::string& name, const std::string& type) { w.AddTopic(name, type, m2::Definition(type)); };
    topic("/imu", "sensor_msgs/msg/Imu");
    topic("/point", "geometry_msgs/msg/PointStamped");
    topic("/pose", "geometry_msgs/msg/PoseStamped");
    topic("/posecov", "geometry_msgs/msg/PoseWithCovarianceStamped");
    topic("/odom", "nav_msgs/msg/Odometry");
    topic("/twist", "geometry_msgs/msg/TwistStamped");
    topic("/range", "sensor_msgs/msg/Range");
    topic("/pressure", "sensor_msgs/msg/FluidPressure");
    topic("/fix", "sensor_msgs/msg/NavSatFix");
    topic("/flag", "std_msgs/msg/Bool");
    topic("/mode", "std_msgs/msg/String");
    topic("/f64", "std_msgs/msg/Float64");
    topic("/f32", "std_msgs/msg/Float32");
    topic("/temp", "sensor_msgs/msg/Temperature");
    for (std::uint32_t i = 0; i < 2; ++i) {
      const std::uint32_t ns = 123456789 + i * 10000000;
      const std::int64_t r = std::int64_t{kSec} * 1000000000 + ns + 5000000;
      m2::Imu imu;
      imu.header = Hdr(kSec, ns, "imu_link");
      imu.linear_acceleration = {0.1 + i, -0.2, 9.80665};
      imu.angular_velocity = {1e-3, -2e-3, 0.3 + i};
      for (int k = 0; k < 9; ++k) {
        imu.linear_acceleration_covariance[k] = k % 4 == 0 ? 0.01 : 0.001 * k;
        imu.angular_velocity_covariance[k] = k % 4 == 0 ? 4e-4 : 1e-5 * k;
      }
      if (i == 1) imu.angular_velocity_covariance[0] = -1;
      w.Write("/imu", r, rosbag2::ToCdr(imu));
      w.Write("/point", r, rosbag2::ToCdr(m2::PointStamped{Hdr(kSec, ns, "map"), {1.25 + i, -3.5, 1e-7}}));
      m2::PoseStamped ps{Hdr(kSec, ns, "map"), {{10.1, 20.2 + i, -0.3}, {0, 0, std::sin(0.3), std::cos(0.3)}}};
      w.Write("/pose", r, rosbag2::ToCdr(ps));
      m2::PoseWithCovarianceStamped pc;
      pc.header = Hdr(kSec, ns, "map");
      pc.pose.pose = ps.pose;
      pc.pose.pose.position.x = 7.7 + i;
      for (int k = 0; k < 36; ++k) pc.pose.covariance[k] = 0.01 * (k + 1);
      w.Write("/posecov", r, rosbag2::ToCdr(pc));
      m2::Odometry od;
      od.header = Hdr(kSec, ns, "odom");
      od.child_frame_id = "base_link";
      od.pose = pc.pose;
      od.twist.twist.linear = {0.5 + i, 0.01, -0.02};
      for (int k = 0; k < 36; ++k) od.twist.covariance[k] = 0.001 * (k + 1);
      w.Write("/odom", r, rosbag2::ToCdr(od));
      w.Write("/twist", r, rosbag2::ToCdr(m2::TwistStamped{Hdr(kSec, ns, "base_link"), {{-1.5, 2.5 + i, 0.125}, {}}}));
      m2::Range rg;
      rg.header = Hdr(kSec, ns, "sonar");
      rg.range = 2.75f + static_cast<float>(i);
      w.Write("/range", r, rosbag2::ToCdr(rg));
      w.Write("/pressure", r, rosbag2::ToCdr(m2::FluidPressure{Hdr(kSec, ns, "baro"), 101325.5 + i, i == 0 ? 4.0 : 0.0}));
      m2::NavSatFix fix;
      fix.header = Hdr(kSec, ns, "gps");
      fix.status.status = i == 0 ? 0 : -1;
      fix.latitude = 42.375812;
      fix.longitude = -71.147395;
      fix.altitude = 7.3;
      fix.position_covariance = {1, 0, 0, 0, 2, 0, 0, 0, 3};
      fix.position_covariance_type = 2;
      w.Write("/fix", r, rosbag2::ToCdr(fix));
      w.Write("/flag", r, rosbag2::ToCdr(m2::Bool{i == 0}));
      w.Write("/mode", r, rosbag2::ToCdr(m2::String{i == 0 ? "HOVER" : "LAND"}));
      w.Write("/f64", r, rosbag2::ToCdr(m2::Float64{101325.125 + i}));
      w.Write("/f32", r, rosbag2::ToCdr(m2::Float32{1.1f + static_cast<float>(i)}));
      w.Write("/temp", r, rosbag2::ToCdr(m2::Float64{20.5}));
    }
    w.Close();
  }

  static constexpr const char* kAllTopics =
      "topics:\n"
      "  /imu: {type: imu, frame_id: imu_link}\n"
      "  /point: {type: position}\n"
      "  /pose: {type: pose}\n"
      "  /posecov: {type: position}\n"
      "  /odom: {type: velocity, frame_id: base_link}\n"
      "  /twist: {type: velocity}\n"
      "  /range: {type: range}\n"
      "  /pressure: {type: scalar}\n"
      "  /fix: {type: geodetic}\n"
      "  /flag: {type: flag}\n"
      "  /mode: {type: mode}\n"
      "  /f64: {type: scalar}\n"
      "  /f32: {type: scalar}\n";

  test::TempDir dir_;
  PluginRegistry registry_;
};

TEST_F(Rosbag2SourceTest, EveryMessageTypeReadsBackExactlyFromMcapAndSqlite) {
  for (const char* storage : {"mcap", "sqlite3"}) {
    SCOPED_TRACE(storage);
    WriteAllTypes(dir_.File(std::string("all_") + storage), storage);
    const auto ms = ReadAll(std::string("file: all_") + storage + "\n" + kAllTopics);
    std::map<std::string, std::vector<Measurement>> by;
    for (const auto& m : ms) by[m.topic].push_back(m);
    ASSERT_EQ(ms.size(), 26u);
    const Time t0 = Time{kSec} * kNanosPerSecond + 123456789;
    const auto& imu = by["/imu"];
    ASSERT_EQ(imu.size(), 2u);
    EXPECT_EQ(imu[0].stamp, t0);
    EXPECT_EQ(imu[1].stamp, t0 + 10000000);
    EXPECT_EQ(imu[0].values[2], 9.80665);
    EXPECT_EQ(imu[1].values[5], 1.3);
    EXPECT_EQ(imu[0].frame_id, "imu_link");
    ASSERT_TRUE(imu[0].covariance.has_value());
    EXPECT_EQ((*imu[0].covariance)(0, 0), 0.01);
    EXPECT_EQ((*imu[0].covariance)(3, 3), 4e-4);
    EXPECT_FALSE(imu[1].covariance.has_value());  // angular_velocity_covariance[0] = -1
    EXPECT_EQ(by["/point"][1].values[0], 2.25);
    EXPECT_EQ(by["/point"][0].values[2], 1e-7);
    EXPECT_EQ(by["/pose"][0].values[5], std::sin(0.3));
    EXPECT_EQ(by["/posecov"][1].values[0], 8.7);
    EXPECT_EQ((*by["/posecov"][0].covariance)(1, 2), 0.01 * 9);
    EXPECT_EQ(by["/odom"][1].values[0], 1.5);
    EXPECT_EQ(by["/odom"][0].frame_id, "base_link");
    EXPECT_EQ((*by["/odom"][0].covariance)(2, 2), 0.001 * 15);
    EXPECT_EQ(by["/twist"][1].values[1], 3.5);
    EXPECT_EQ(by["/range"][1].values[0], 3.75);
    EXPECT_EQ(by["/pressure"][1].values[0], 101326.5);
    EXPECT_EQ((*by["/pressure"][0].covariance)(0, 0), 4.0);
    EXPECT_FALSE(by["/pressure"][1].covariance.has_value());
    EXPECT_EQ(by["/fix"][0].label, "fix");
    EXPECT_EQ(by["/fix"][0].values[1], -71.147395);
    EXPECT_EQ((*by["/fix"][0].covariance)(2, 2), 3.0);
    EXPECT_EQ(by["/fix"][1].label, "no_fix");
    EXPECT_EQ(by["/fix"][1].values.norm(), 0.0);
    EXPECT_EQ(by["/flag"][0].values[0], 1.0);
    EXPECT_EQ(by["/mode"][1].label, "LAND");
    EXPECT_EQ(by["/f64"][1].stamp, t0 + 10000000 + 5000000);  // no header: the receive time
    EXPECT_EQ(by["/f64"][1].values[0], 101326.125);
    EXPECT_EQ(by["/f32"][0].values[0], static_cast<double>(1.1f));
    EXPECT_EQ(imu[0].origin, dir_.File("all_" + std::string(storage)) + ":/imu#0");
  }
}

TEST_F(Rosbag2SourceTest, ASingleStorageFileReadsLikeItsFolder) {
  WriteAllTypes(dir_.File("all"), "mcap");
  EXPECT_EQ(ReadAll(std::string("file: all/all_0.mcap\n") + kAllTopics).size(), 26u);
  WriteAllTypes(dir_.File("sq"), "sqlite3");
  EXPECT_EQ(ReadAll(std::string("file: sq/sq_0.db3\n") + kAllTopics).size(), 26u);
}

TEST_F(Rosbag2SourceTest, ErrorsNameTheFileTheTopicAndWhatToDo) {
  WriteAllTypes(dir_.File("all"), "mcap");
  auto expect = [&](const std::string& yaml, std::vector<std::string> parts) {
    const std::string e = ErrorOf(yaml);
    ASSERT_FALSE(e.empty()) << yaml;
    for (const auto& p : parts) EXPECT_NE(e.find(p), std::string::npos) << "missing '" << p << "' in: " << e;
  };
  // A type the source cannot decode: named, with the types it can.
  expect("file: all\ntopics: {/temp: {type: scalar}}\n",
         {"p.yaml:2", "'/temp'", "sensor_msgs/msg/Temperature", "does not read", "sensor_msgs/msg/Imu",
          "std_msgs/msg/Float32"});
  expect("file: all\ntopics: {/imu: {type: range}}\n", {"cannot produce range", "it can produce: imu, orientation"});
  expect("file: all\ntopics: {/nope: {type: imu}}\n", {"'/nope' is not in", "/imu (sensor_msgs/msg/Imu, 2 messages)"});
  expect("file: missing\ntopics: {/imu: {type: imu}}\n", {"missing", "not found"});
  // A ROS1 bag (by its magic) names the rosbag source.
  test::WriteText(dir_.File("old.bag"), "#ROSBAG V2.0\nrest");
  expect("file: old.bag\ntopics: {/imu: {type: imu}}\n", {"is a ROS1 bag", "source: rosbag"});
  fs::create_directories(dir_.File("empty"));
  expect("file: empty\ntopics: {/imu: {type: imu}}\n", {"without a metadata.yaml"});
  // A storage file that metadata.yaml lists but is not there.
  fs::copy(dir_.File("all"), dir_.File("gone"));
  fs::remove(dir_.File("gone/all_0.mcap"));
  expect("file: gone\ntopics: {/imu: {type: imu}}\n", {"gone/metadata.yaml", "all_0.mcap", "is missing"});
  // Unknown chunk compression: the name and the offset.
  fs::copy(dir_.File("all"), dir_.File("brotli"));
  auto b = ReadBytes(dir_.File("brotli/all_0.mcap"));
  for (std::size_t k = 0; k + 4 <= b.size(); ++k)
    if (std::memcmp(b.data() + k, "zstd", 4) == 0) std::memcpy(b.data() + k, "brot", 4);
  WriteBytes(dir_.File("brotli/all_0.mcap"), b);
  expect("file: brotli\ntopics: {/imu: {type: imu}}\n", {"the chunk at byte", "compressed with 'brot'", "zstd, lz4"});
  // A truncated file (the recorder died): no summary, a linear scan up to the cut chunk.
  WriteSample(dir_.File("cut"), "mcap", {rosbag2::McapCompression::kZstd, 4096, true}, 600);
  auto c = ReadBytes(dir_.File("cut/cut_0.mcap"));
  c.resize(c.size() / 2);  // inside the data section, most likely inside a chunk
  WriteBytes(dir_.File("cut/cut_0.mcap"), c);
  expect("file: cut\ntopics: {/imu: {type: imu}}\n", {"cut/cut_0.mcap", "truncated", "at byte", "past the end"});
  // A message that does not decode names the topic, its index and the byte offset.
  {
    rosbag2::Bag2Writer w(dir_.File("bad"), "mcap", {rosbag2::McapCompression::kNone, 0, true});
    w.AddTopic("/imu", "sensor_msgs/msg/Imu", "");
    m2::Imu imu;
    imu.header = Hdr(kSec, 0, "i");
    auto ok = rosbag2::ToCdr(imu);
    w.Write("/imu", std::int64_t{kSec} * 1000000000, ok);
    ok.resize(40);
    w.Write("/imu", std::int64_t{kSec} * 1000000000 + 1, ok);
    w.Close();
  }
  expect("file: bad\ntopics: {/imu: {type: imu}}\n", {"topic '/imu' message 1", "cannot decode", "byte", "ends at byte 40"});
  // A stored definition with another layout under a standard name (here Quaternion.w as
  // float32) is refused, naming the field; one that only appends fields is read.
  for (const bool appended : {false, true}) {
    std::string def = m2::Definition("sensor_msgs/msg/Imu");
    if (appended) {
      def.insert(def.find("float64[9] linear_acceleration_covariance\n") +
                     std::string("float64[9] linear_acceleration_covariance\n").size(),
                 "# a later distribution's extra field\nfloat64 temperature\n");
    } else {
      const auto q = def.find("MSG: geometry_msgs/msg/Quaternion");
      def.replace(def.find("float64 w 1", q), std::string("float64 w 1").size(), "float32 w 1");
    }
    rosbag2::Bag2Writer w(dir_.File(appended ? "longer" : "layout"), "mcap");
    w.AddTopic("/imu", "sensor_msgs/msg/Imu", def);
    m2::Imu imu;
    imu.header = Hdr(kSec, 1, "i");
    w.Write("/imu", std::int64_t{kSec} * 1000000000, rosbag2::ToCdr(imu));
    w.Close();
  }
  expect("file: layout\ntopics: {/imu: {type: imu}}\n",
         {"sensor_msgs/msg/Imu, but its stored definition has 'float32 orientation.w'", "a different message layout"});
  EXPECT_EQ(ErrorOf("file: longer\ntopics: {/imu: {type: imu}}\n"), "");
  EXPECT_EQ(rosbag2::FlatFields(m2::Definition("sensor_msgs/msg/Range"), "sensor_msgs/msg/Range"),
            (std::vector<std::string>{"int32 header.stamp.sec", "uint32 header.stamp.nanosec", "string header.frame_id",
                                      "uint8 radiation_type", "float32 field_of_view", "float32 min_range",
                                      "float32 max_range", "float32 range"}));
  // A topic that is not CDR (set in the database by hand).
  WriteAllTypes(dir_.File("json"), "sqlite3");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(dir_.File("json/json_0.db3").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE topics SET serialization_format='json' WHERE name='/imu'", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  expect("file: json\ntopics: {/imu: {type: imu}}\n", {"serialised as 'json'", "decodes cdr"});
  // metadata.yaml that does not parse: file:line:column.
  fs::copy(dir_.File("all"), dir_.File("meta"));
  test::WriteText(dir_.File("meta/metadata.yaml"), "rosbag2_bagfile_information:\n  version: [5\n");
  expect("file: meta\ntopics: {/imu: {type: imu}}\n", {"meta/metadata.yaml:", "not a readable metadata.yaml"});
}

TEST_F(Rosbag2SourceTest, TheRosbagSourceNamesRosbag2ForARos2Bag) {
  WriteAllTypes(dir_.File("all"), "mcap");
  auto open = [&](const std::string& file) {
    try {
      test::OpenSource(registry_, "rosbag", dir_.File("q.yaml"), "file: " + file + "\ntopics: {/imu: {type: imu}}\n");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  if (!registry_.Find("rosbag")) GTEST_SKIP() << "the rosbag (ROS1) source is not built";
  for (const char* f : {"all", "all/all_0.mcap"}) {
    const std::string e = open(f);
    EXPECT_NE(e.find("not a ROS1 bag"), std::string::npos) << e;
    EXPECT_NE(e.find("source: rosbag2"), std::string::npos) << e;
  }
}

// The simulator's ROS 2 bags (MCAP and SQLite) through the study pipeline with every factor:
// the same trajectories, byte for byte, as its ROS1 bag (or, without ROS1 support, its CSV).
TEST_F(Rosbag2SourceTest, StudyPipelineOnRos2BagsEqualsTheRos1BagRun) {
  const std::string src = KESTREL_SOURCE_DIR;
  const bool ros1 = registry_.Find("rosbag") != nullptr;
  auto sim = test::RunCommand(std::string(KESTREL_BIN) + " simulate " + src +
                              "/configs/scenarios/uav_ugv.yaml --seed 6 --set duration=45 --set output.rosbag2=true" +
                              (ros1 ? "" : " --set output.bag=false --csv") + " -o " + dir_.File("sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  auto sql = test::RunCommand(std::string(KESTREL_BIN) + " simulate " + src +
                              "/configs/scenarios/uav_ugv.yaml --seed 6 --set duration=45 --set output.rosbag2=true "
                              "--set output.bag=false --set output.rosbag2_storage=sqlite3 -o " +
                              dir_.File("simsql"));
  ASSERT_EQ(sql.exit_code, 0) << sql.output;
  const std::string all = " --set factors.altimeter.enabled=true --set factors.hover.enabled=true"
                          " --set factors.velocity.enabled=true -q";
  auto ref = ros1 ? test::RunCommand(std::string(KESTREL_BIN) + " run " + src + "/configs/study/uav_ugv_bag.yaml --set data.file=" +
                                     dir_.File("sim/uav_ugv.bag") + all + " -o " + dir_.File("out_ref"))
                  : test::RunCommand(std::string(KESTREL_BIN) + " run " + src + "/configs/study/uav_ugv.yaml --set data.dir=" +
                                     dir_.File("sim") + all + " -o " + dir_.File("out_ref"));
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  for (const std::string bag : {dir_.File("sim/uav_ugv_ros2"), dir_.File("simsql/uav_ugv_ros2")}) {
    SCOPED_TRACE(bag);
    fs::remove_all(dir_.File("out_2"));
    auto run = test::RunCommand(std::string(KESTREL_BIN) + " run " + src + "/configs/study/uav_ugv_rosbag2.yaml --set data.file=" +
                                bag + all + " -o " + dir_.File("out_2"));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    for (const char* f : {"trajectory_uav.tum", "trajectory_ugv.tum", "states_uav.csv"}) {
      const std::string a = test::ReadText(dir_.File(std::string("out_ref/") + f));
      EXPECT_GT(a.size(), 1000u) << f;
      EXPECT_EQ(a, test::ReadText(dir_.File(std::string("out_2/") + f))) << f;
    }
  }
}

}  // namespace
}  // namespace kestrel
