#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

#include "config/validate.hpp"
#include "plugins/plugin_registry.hpp"
#include "open_source.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

class CsvSourceTest : public ::testing::Test {
 protected:
  void SetUp() override { registry_.Scan({KESTREL_BUNDLED_PLUGIN_DIR}); }

  std::unique_ptr<DataSource> Open(const std::string& yaml) {
    return test::OpenSource(registry_, "csv", dir_.File("p.yaml"), yaml);
  }

  std::string ErrorOf(const std::string& yaml) {
    try {
      auto s = Open(yaml);
      while (s->Next()) {
      }
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }

  test::TempDir dir_;
  PluginRegistry registry_;
};

TEST_F(CsvSourceTest, MergesTopicsInTimeOrderWithExactStamps) {
  test::WriteText(dir_.File("d/a.csv"), "t,x,y,z\n1.000000001,1,2,3\n3,4,5,6\n");
  test::WriteText(dir_.File("d/b.csv"), "# comment\nt_ns,range,extra\n2000000000,7.5,x\n\n4000000000,8,y\n");
  auto s = Open("dir: d\ntopics:\n  /a: {file: a.csv, type: position}\n  /b: {file: b.csv, type: range}\n");
  auto topics = s->Topics();
  ASSERT_EQ(topics.size(), 2u);
  std::vector<std::pair<Time, std::string>> got;
  while (auto m = s->Next()) got.emplace_back(m->stamp, m->topic);
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0], std::make_pair(Time{1000000001}, std::string("/a")));
  EXPECT_EQ(got[1].second, "/b");
  EXPECT_EQ(got[2].first, 3 * kNanosPerSecond);
  EXPECT_EQ(got[3].first, 4 * kNanosPerSecond);
}

TEST_F(CsvSourceTest, CustomColumnNames) {
  test::WriteText(dir_.File("a.csv"), "time,px,py,pz\n1,1,2,3\n");
  auto s = Open("topics:\n  /a: {file: a.csv, type: position, columns: [px, py, pz]}\n");
  auto m = s->Next();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->values[2], 3.0);
  EXPECT_EQ(m->origin, dir_.File("a.csv") + ":2");
}

TEST_F(CsvSourceTest, ErrorsNameFileAndLine) {
  const std::string yaml = "topics:\n  /a: {file: a.csv, type: position}\n";
  test::WriteText(dir_.File("a.csv"), "t,x,y,z\n1,1,2,3\n0.5,1,2,3\n");
  EXPECT_NE(ErrorOf(yaml).find("a.csv:3: topic '/a': stamp 0.5 is not after the previous row's"), std::string::npos)
      << ErrorOf(yaml);
  test::WriteText(dir_.File("a.csv"), "t,x,y,z\n1,1,nan,3\n");
  EXPECT_NE(ErrorOf(yaml).find("a.csv:2: topic '/a': column y: value is nan (NaN/Inf not allowed)"), std::string::npos)
      << ErrorOf(yaml);
  test::WriteText(dir_.File("a.csv"), "t,x,y,z\n1,1,2,3\n2,1,2\n");
  EXPECT_NE(ErrorOf(yaml).find("a.csv:3: topic '/a': short row: 3 fields, the header has 4"), std::string::npos)
      << ErrorOf(yaml);
  test::WriteText(dir_.File("a.csv"), "");
  EXPECT_NE(ErrorOf(yaml).find("a.csv:0: topic '/a': the file is empty"), std::string::npos) << ErrorOf(yaml);
  test::WriteText(dir_.File("a.csv"), "t,x,y,z\n");
  EXPECT_NE(ErrorOf(yaml).find("has a header but no data rows"), std::string::npos) << ErrorOf(yaml);
  test::WriteText(dir_.File("a.csv"), "t,x,y\n1,2,3\n");
  EXPECT_NE(ErrorOf(yaml).find("missing column(s) z for type position; the header has: t, x, y"), std::string::npos)
      << ErrorOf(yaml);
  test::WriteText(dir_.File("a.csv"), "x,y,z\n1,2,3\n");
  EXPECT_NE(ErrorOf(yaml).find("no stamp column"), std::string::npos) << ErrorOf(yaml);
  test::WriteText(dir_.File("a.csv"), "t,x,y,z\n1,1,2,abc\n");
  EXPECT_NE(ErrorOf(yaml).find("column z: 'abc' is not a number"), std::string::npos) << ErrorOf(yaml);
}

// Issue 12: a stamp just past the int64 nanosecond range overflowed in ParseSeconds (UB); it is
// now an error naming the file, line and range, and the largest representable stamp is read.
TEST_F(CsvSourceTest, StampsPastTheInt64LimitAreAClearError) {
  const std::string yaml = "topics:\n  /a: {file: a.csv, type: position}\n";
  test::WriteText(dir_.File("a.csv"), "t,x,y,z\n1,1,2,3\n9223372036.854775808,1,2,3\n");
  std::string e = ErrorOf(yaml);
  EXPECT_NE(e.find("a.csv:3: topic '/a': column t: '9223372036.854775808' is not a valid stamp"), std::string::npos)
      << e;
  EXPECT_NE(e.find("9223372036.854775807 s"), std::string::npos) << e;
  test::WriteText(dir_.File("a.csv"), "t_ns,x,y,z\n1,1,2,3\n9223372036854775808,1,2,3\n");
  e = ErrorOf(yaml);
  EXPECT_NE(e.find("a.csv:3: topic '/a': column t_ns: '9223372036854775808' is not a valid stamp (expected an integer "
                   "number of nanoseconds"),
            std::string::npos)
      << e;
  test::WriteText(dir_.File("a.csv"), "t,x,y,z\n1,1,2,3\n9223372036.854775807,1,2,3\n");
  auto s = Open(yaml);
  ASSERT_TRUE(s->Next());
  auto last = s->Next();
  ASSERT_TRUE(last);
  EXPECT_EQ(last->stamp, std::numeric_limits<Time>::max());
}

TEST_F(CsvSourceTest, MissingFileIsAConfigErrorAtTheKey) {
  std::string e = ErrorOf("topics:\n  /a: {file: nope.csv, type: position}\n");
  EXPECT_NE(e.find("p.yaml:2:14: data.topics./a.file: file not found"), std::string::npos) << e;
}

// Issue 10: files as they come. The quadrotor set logs its gyro in deg/s (read as rad/s it
// gave a silently wrong solution), others log stamps in ms under another name, and one
// path's clock is 0.3 s behind the IMU's.
TEST_F(CsvSourceTest, DuplicatePoliciesDropOrReplaceAndCount) {
  test::WriteText(dir_.File("d.csv"), "t,x,y,z\n1,1,1,1\n1,1,1,1\n2,2,2,2\n2,5,5,5\n3,3,3,3\n");
  std::string e = ErrorOf("topics:\n  /d: {file: d.csv, type: position}\n");
  EXPECT_NE(e.find("d.csv:3: topic '/d': stamp 1 is not after the previous row's (1.000000000 s): stamps must increase (an exact "
                   "duplicate row: duplicates: drop_exact drops such rows, keep_last keeps the last)"),
            std::string::npos) << e;
  e = ErrorOf("topics:\n  /d: {file: d.csv, type: position, duplicates: drop_exact}\n");
  EXPECT_NE(e.find("d.csv:5: topic '/d': stamp 2 is not after the previous row's (2.000000000 s): stamps must increase (the same "
                   "stamp with other values: duplicates: keep_last keeps the last row)"),
            std::string::npos) << e;
  auto s = Open("topics:\n  /d: {file: d.csv, type: position, duplicates: keep_last}\n");
  std::vector<Measurement> out;
  while (auto m = s->Next()) out.push_back(*m);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].values, Eigen::Vector3d(5, 5, 5));  // the later row of stamp 2
  EXPECT_EQ(out[1].origin.substr(out[1].origin.size() - 2), ":5");
  EXPECT_EQ(s->Dropped().at("/d").at("duplicated stamp, an earlier row replaced (duplicates: keep_last)"), 2);
  test::WriteText(dir_.File("x.csv"), "t,x,y,z\n1,1,1,1\n1,1,1,1\n1,1,1,1\n2,2,2,2\n0.5,1,1,1\n");
  auto x = Open("topics:\n  /x: {file: x.csv, type: position, duplicates: drop_exact}\n");
  try {
    while (x->Next()) {
    }
    FAIL() << "a stamp going back was accepted";
  } catch (const Error& ex) {
    EXPECT_NE(std::string(ex.what()).find("x.csv:6: topic '/x': stamp 0.5 is not after the previous row's (2.000000000 s): stamps "
                                          "must increase"), std::string::npos) << ex.what();
  }
  EXPECT_EQ(x->Dropped().at("/x").at("exact duplicate row (duplicates: drop_exact)"), 2);
}

// Issue 10: one file, several anchors. Rows of one stamp with different ids are not
// duplicates; the order and duplicate checks hold per id; ids select rows.
TEST_F(CsvSourceTest, AnIdColumnSplitsOneFileIntoSensors) {
  test::WriteText(dir_.File("u.csv"), "t,anchor,range\n1,A1,5\n1,A2,6\n2,A2,7\n2,A1,8\n2,A1,8\n3,A3,9\n");
  // One topic: every row, with its id; the exact duplicate of A1 at 2 dropped.
  auto s = Open("topics:\n  /uwb: {file: u.csv, type: range, id_column: anchor, duplicates: drop_exact}\n");
  std::vector<std::string> ids;
  std::vector<double> ranges;
  while (auto m = s->Next()) ids.push_back(m->id), ranges.push_back(m->values[0]);
  EXPECT_EQ(ids, (std::vector<std::string>{"A1", "A2", "A2", "A1", "A3"}));
  EXPECT_EQ(ranges, (std::vector<double>{5, 6, 7, 8, 9}));
  EXPECT_EQ(s->Dropped().at("/uwb").at("exact duplicate row (duplicates: drop_exact)"), 1);
  // Without the policy the duplicate of A1 is an error at its line, naming the id.
  std::string e = ErrorOf("topics:\n  /uwb: {file: u.csv, type: range, id_column: anchor}\n");
  EXPECT_NE(e.find("u.csv:6: topic '/uwb': stamp 2 of id A1 is not after the previous row's (2.000000000 s) of that id"),
            std::string::npos) << e;
  // Two topics from the one file, by id; keep_last applies within an id.
  auto two = Open("topics:\n  /a1: {file: u.csv, type: range, id_column: anchor, ids: [A1], duplicates: keep_last}\n"
                  "  /a23: {file: u.csv, type: range, id_column: anchor, ids: [A2, A3]}\n");
  std::vector<std::pair<std::string, double>> got;
  while (auto m = two->Next()) got.emplace_back(m->topic, m->values[0]);
  EXPECT_EQ(got, (std::vector<std::pair<std::string, double>>{
                     {"/a1", 5}, {"/a23", 6}, {"/a1", 8}, {"/a23", 7}, {"/a23", 9}}));
  // A stamp going back is an error even when its id is new.
  test::WriteText(dir_.File("b.csv"), "t,anchor,range\n2,A1,5\n1,A2,6\n");
  e = ErrorOf("topics:\n  /uwb: {file: b.csv, type: range, id_column: anchor}\n");
  EXPECT_NE(e.find("b.csv:3: topic '/uwb': stamp 1 of id A2 is not after the previous row's (2.000000000 s): stamps must"),
            std::string::npos) << e;
  // Ids that never occur; an id column that does not exist; an empty id; ids without a column.
  e = ErrorOf("topics:\n  /uwb: {file: u.csv, type: range, id_column: anchor, ids: [A9]}\n");
  EXPECT_NE(e.find("u.csv:7: topic '/uwb': no rows of the id(s) this topic keeps (ids: [A9]) in column anchor; the ids in "
                   "the file: A1, A2, A3"), std::string::npos) << e;
  e = ErrorOf("topics:\n  /uwb: {file: u.csv, type: range, id_column: tag}\n");
  EXPECT_NE(e.find("missing column(s) tag (id_column) for type range; the header has: t, anchor, range"),
            std::string::npos) << e;
  test::WriteText(dir_.File("c.csv"), "t,anchor,range\n1,,5\n");
  e = ErrorOf("topics:\n  /uwb: {file: c.csv, type: range, id_column: anchor}\n");
  EXPECT_NE(e.find("c.csv:2: topic '/uwb': column anchor (id_column): the id is empty"), std::string::npos) << e;
  e = ErrorOf("topics:\n  /uwb: {file: u.csv, type: range, ids: [A1]}\n");
  EXPECT_NE(e.find("ids select rows by their id: name the id column with id_column: <column>"), std::string::npos) << e;
}

TEST_F(CsvSourceTest, EulerAngleColumnsGiveAnOrientation) {
  // The ansfl quadrotor's IMU files: time, Euler_X, Euler_Y, Euler_Z (deg), ...
  test::WriteText(dir_.File("e.csv"), "time,Euler_X,Euler_Y,Euler_Z,Acc_X\n0.0,10,-20,135,1\n0.1,0,0,0,1\n");
  auto s = Open("topics:\n  /att: {file: e.csv, type: orientation, euler: zyx, columns: [Euler_X, Euler_Y, Euler_Z], "
                "units: deg}\n");
  auto m = s->Next();
  ASSERT_TRUE(m);
  ASSERT_EQ(m->values.size(), 4);
  const Eigen::Quaterniond q(m->values[3], m->values[0], m->values[1], m->values[2]);
  const double d = M_PI / 180;
  const Eigen::Matrix3d want = (Eigen::AngleAxisd(135 * d, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(-20 * d, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(10 * d, Eigen::Vector3d::UnitX())).toRotationMatrix();
  EXPECT_LT((q.toRotationMatrix() - want).norm(), 1e-12);
  auto x = Open("topics:\n  /att: {file: e.csv, type: orientation, euler: xyz, columns: [Euler_X, Euler_Y, Euler_Z], "
                "units: deg}\n");
  m = x->Next();
  const Eigen::Quaterniond qx(m->values[3], m->values[0], m->values[1], m->values[2]);
  const Eigen::Matrix3d want_xyz = (Eigen::AngleAxisd(10 * d, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(-20 * d, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(135 * d, Eigen::Vector3d::UnitZ())).toRotationMatrix();
  EXPECT_LT((qx.toRotationMatrix() - want_xyz).norm(), 1e-12);
  std::string e = ErrorOf("topics:\n  /att: {file: e.csv, type: orientation, euler: zyx, columns: [Euler_X, Euler_Y, Euler_Z]}\n");
  EXPECT_NE(e.find("give the angles' unit (units: deg or rad)"), std::string::npos) << e;
  e = ErrorOf("topics:\n  /att: {file: e.csv, type: position, euler: zyx, columns: [Euler_X, Euler_Y, Euler_Z], units: deg}\n");
  EXPECT_NE(e.find("type must be orientation"), std::string::npos) << e;
  e = ErrorOf("topics:\n  /att: {file: e.csv, type: orientation, euler: zyx, columns: [Euler_X, Euler_Y, Euler_Z], units: deg/s}\n");
  EXPECT_NE(e.find("unknown unit 'deg/s' for column Euler_X of type orientation; it takes: rad, deg"), std::string::npos) << e;
}

TEST_F(CsvSourceTest, UnitsConvertValuesToSi) {
  test::WriteText(dir_.File("imu.csv"), "t,ax,ay,az,wx,wy,wz\n1,0,0.5,1,90,0,-180\n");
  auto s = Open("topics:\n  /imu: {file: imu.csv, type: imu, units: [g, g, g, deg/s, deg/s, deg/s]}\n");
  auto m = s->Next();
  ASSERT_TRUE(m);
  EXPECT_DOUBLE_EQ(m->values[1], 0.5 * 9.80665);
  EXPECT_DOUBLE_EQ(m->values[2], 9.80665);
  EXPECT_DOUBLE_EQ(m->values[3], M_PI / 2);
  EXPECT_DOUBLE_EQ(m->values[5], -M_PI);
  test::WriteText(dir_.File("p.csv"), "t,x,y,z\n1,1500,-20,3\n");
  auto p = Open("topics:\n  /p: {file: p.csv, type: position, units: [mm]}\n");  // one for all
  m = p->Next();
  ASSERT_TRUE(m);
  EXPECT_DOUBLE_EQ(m->values[0], 1.5);
  EXPECT_DOUBLE_EQ(m->values[1], -0.02);
}

TEST_F(CsvSourceTest, AUnitAFieldCannotTakeIsAnErrorAtTheKeyNamingWhatItTakes) {
  test::WriteText(dir_.File("imu.csv"), "t,ax,ay,az,wx,wy,wz\n1,0,0,1,0,0,0\n");
  std::string e = ErrorOf("topics:\n  /imu: {file: imu.csv, type: imu, units: [deg/s, g, g, deg/s, deg/s, deg/s]}\n");
  EXPECT_NE(e.find("p.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("data.topics./imu.units: unknown unit 'deg/s' for column ax of type imu; it takes: m/s^2, g, mg"),
            std::string::npos)
      << e;
  e = ErrorOf("topics:\n  /imu: {file: imu.csv, type: imu, units: [g, deg/s]}\n");
  EXPECT_NE(e.find("give one unit for every value column (6, in field order) or one for all; found 2"),
            std::string::npos)
      << e;
  e = ErrorOf("topics:\n  /imu: {file: imu.csv, type: imu, units: [furlong]}\n");
  EXPECT_NE(e.find("unknown unit 'furlong' for column ax"), std::string::npos) << e;
}

TEST_F(CsvSourceTest, AStampColumnByNameAndUnitAndATimeOffset) {
  test::WriteText(dir_.File("a.csv"), "timestamp_ms,t,x,y,z\n1432235498031.234567,99,1,2,3\n1432235498041,98,1,2,3\n");
  auto s = Open("topics:\n  /a: {file: a.csv, type: position, stamp: {column: timestamp_ms, unit: ms}, time_offset_s: -0.3}\n");
  auto m = s->Next();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->stamp, Time{1432235498031234567} - Time{300000000});  // exact to the nanosecond
  m = s->Next();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->stamp, Time{1432235498041000000} - Time{300000000});
  test::WriteText(dir_.File("b.csv"), "t_us,x,y,z\n2500000,1,2,3\n");
  auto u = Open("topics:\n  /b: {file: b.csv, type: position, stamp: {column: t_us, unit: us}}\n");
  m = u->Next();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->stamp, Time{2500000000});
  std::string e = ErrorOf("topics:\n  /b: {file: b.csv, type: position, stamp: {column: time_us}}\n");
  EXPECT_NE(e.find("b.csv:1: topic '/b': no stamp column time_us (stamp.column); the header has: t_us, x, y, z"),
            std::string::npos)
      << e;
  // Out of order: both stamps in seconds after the offset, the row's also as written.
  test::WriteText(dir_.File("d.csv"), "time_ms,x,y,z\n105100,1,2,3\n104750.000,1,2,3\n");
  e = ErrorOf("topics:\n  /d: {file: d.csv, type: position, stamp: {column: time_ms, unit: ms}, time_offset_s: 0.3}\n");
  EXPECT_NE(e.find("d.csv:3: topic '/d': stamp 104750.000 (105.050000000 s) is not after the previous row's "
                   "(105.400000000 s)"),
            std::string::npos)
      << e;
  test::WriteText(dir_.File("c.csv"), "t_us,x,y,z\n2.5e6,1,2,3\nsoon,1,2,3\n");
  e = ErrorOf("topics:\n  /c: {file: c.csv, type: position, stamp: {column: t_us, unit: us}}\n");
  EXPECT_NE(e.find("c.csv:3: topic '/c': column t_us: 'soon' is not a valid stamp (expected a number of microseconds"),
            std::string::npos)
      << e;
}

}  // namespace
}  // namespace kestrel
