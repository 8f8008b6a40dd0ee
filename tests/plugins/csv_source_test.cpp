#include <gtest/gtest.h>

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

}  // namespace
}  // namespace kestrel
