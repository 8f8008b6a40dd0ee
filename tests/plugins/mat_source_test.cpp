// The mat data source against files written here with libmatio, and the PyShoe trials.
#include <gtest/gtest.h>
#include <dlfcn.h>
#include <matio.h>

#include <cmath>
#include <filesystem>
#include <thread>

#include "open_source.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

/// Writes a double (or int32) matrix given row-major as `rows` x `cols`.
void Put(mat_t* mat, const char* name, std::size_t rows, std::size_t cols, const std::vector<double>& row_major,
         bool as_int32 = false) {
  size_t dims[2] = {rows, cols};
  std::vector<double> d(rows * cols);
  std::vector<std::int32_t> di(rows * cols);
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < cols; ++c) {
      d[r + c * rows] = row_major[r * cols + c];
      di[r + c * rows] = static_cast<std::int32_t>(row_major[r * cols + c]);
    }
  matvar_t* v = as_int32 ? Mat_VarCreate(name, MAT_C_INT32, MAT_T_INT32, 2, dims, di.data(), 0)
                         : Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, d.data(), 0);
  ASSERT_NE(v, nullptr);
  ASSERT_EQ(Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE), 0);
  Mat_VarFree(v);
}

class MatSourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.Scan({KESTREL_BUNDLED_PLUGIN_DIR});
    mat_t* mat = Mat_CreateVer(dir_.File("t.mat").c_str(), nullptr, MAT_FT_MAT5);
    ASSERT_NE(mat, nullptr);
    const int n = 5;
    std::vector<double> ts, imu, gt_t, zv;
    for (int i = 0; i < n; ++i) ts.push_back(10.0 + 0.005 * i);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 6; ++k) imu.push_back(i * 10 + k + 0.25);
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < n; ++i) gt_t.push_back(100 * k + i);  // 3 x N: one sample per column
    for (int i = 0; i < n; ++i) zv.push_back(i % 2);
    Put(mat, "ts", 1, n, ts);
    Put(mat, "imu", n, 6, imu);
    Put(mat, "gt", 3, n, gt_t);
    Put(mat, "zv", 1, n, zv, true);
    Put(mat, "bad_ts", n, 1, {1, 2, 2, 3, 4});
    Put(mat, "nan", n, 3, std::vector<double>(3 * n, std::nan("")));
    size_t cdims[2] = {1, 3};
    char text[] = "abc";
    matvar_t* c = Mat_VarCreate("label", MAT_C_CHAR, MAT_T_UINT8, 2, cdims, text, 0);
    Mat_VarWrite(mat, c, MAT_COMPRESSION_NONE);
    Mat_VarFree(c);
    Mat_Close(mat);
  }
  std::vector<Measurement> ReadAll(const std::string& yaml) {
    auto s = test::OpenSource(registry_, "mat", dir_.File("data.yaml"), "file: " + dir_.File("t.mat") + "\n" + yaml);
    std::vector<Measurement> out;
    while (auto m = s->Next()) out.push_back(*m);
    return out;
  }
  std::string ErrorOf(const std::string& yaml) {
    try {
      ReadAll(yaml);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "(no error)";
  }
  test::TempDir dir_;
  PluginRegistry registry_;
};

// The plugin does not link libmatio: the reader is its own library (mat.d/),
// opened with the first .mat file; without it, opening names the missing file.
TEST_F(MatSourceTest, TheReaderLibraryIsOpenedWithTheFileAndItsAbsenceIsNamed) {
  test::TempDir plugins;
  std::filesystem::copy_file(std::string(KESTREL_BUNDLED_PLUGIN_DIR) + "/mat.so", plugins.File("mat.so"));
  PluginRegistry lonely;
  lonely.Scan({plugins.path()});
  try {
    test::OpenSource(lonely, "mat", dir_.File("data.yaml"),
                     "file: " + dir_.File("t.mat") + "\ntime: ts\ntopics:\n  /imu: {variable: imu, type: imu}\n");
    FAIL() << "opened without its reader";
  } catch (const PluginError& e) {
    const std::string reader = (std::filesystem::canonical(plugins.path()) / "mat.d" / "mat_reader.so").string();
    EXPECT_NE(std::string(e.what()).find(reader + " is missing"), std::string::npos) << e.what();
  }
}

// The reader stays loaded once a source has been made and destroyed: HDF5
// (under libmatio) keeps per-thread destructors in its own code, and unloading
// it crashed every thread that had read a v7.3 file when the thread ended.
TEST_F(MatSourceTest, TheReaderLibraryStaysLoadedAfterItsSourceIsGone) {
  const std::string reader = std::string(KESTREL_BUNDLED_PLUGIN_DIR) + "/mat.d/mat_reader.so";
  ASSERT_EQ(ReadAll("time: ts\ntopics:\n  /imu: {variable: imu, type: imu}\n").size(), 5u);  // made and destroyed
  void* still = dlopen(reader.c_str(), RTLD_NOW | RTLD_NOLOAD);
  EXPECT_NE(still, nullptr) << reader << " was unloaded with its source";
  if (still) dlclose(still);
  // A second source on another thread works too (the entry point is kept).
  std::size_t n = 0;
  std::thread t([&] { n = ReadAll("time: ts\ntopics:\n  /gt: {variable: gt, type: position}\n").size(); });
  t.join();
  EXPECT_EQ(n, 5u);
}

TEST_F(MatSourceTest, RowsColumnsIntegersAndColumnsReadBackExactly) {
  auto all = ReadAll("time: ts\ntopics:\n  /imu: {variable: imu, type: imu}\n  /gt: {variable: gt, type: position}\n"
                     "  /zv: {variable: zv, type: flag}\n  /az: {variable: imu, type: scalar, columns: [2], time_offset_s: 0.001}\n");
  ASSERT_EQ(all.size(), 20u);
  std::map<std::string, std::vector<Measurement>> by;
  Time prev = 0;
  for (const auto& m : all) {
    EXPECT_GE(m.stamp, prev);
    prev = m.stamp;
    by[m.topic].push_back(m);
  }
  ASSERT_EQ(by["/imu"].size(), 5u);
  EXPECT_EQ(by["/imu"][3].stamp, FromSeconds(10.015));
  for (int k = 0; k < 6; ++k) EXPECT_EQ(by["/imu"][3].values(k), 30 + k + 0.25);
  EXPECT_EQ(by["/gt"][4].values, Eigen::Vector3d(4, 104, 204));  // a 3 x N variable: samples are columns
  EXPECT_EQ(by["/zv"][3].values(0), 1.0);
  EXPECT_EQ(by["/az"][1].values(0), 12.25);
  EXPECT_EQ(by["/az"][1].stamp, FromSeconds(10.006));
  EXPECT_NE(by["/imu"][3].origin.find("t.mat:imu[3]"), std::string::npos) << by["/imu"][3].origin;
  // Equal stamps: topic name order (/gt, /imu, /zv).
  EXPECT_EQ(all[0].topic, "/gt");
  EXPECT_EQ(all[1].topic, "/imu");
}

TEST_F(MatSourceTest, BadVariablesNameFileAndVariable) {
  std::string e = ErrorOf("time: ts\ntopics:\n  /g: {variable: gtx, type: position}\n");
  EXPECT_NE(e.find("t.mat: data.topics./g.variable: no variable 'gtx'; the file has: ts (1x5), imu (5x6), gt (3x5)"),
            std::string::npos) << e;
  e = ErrorOf("time: ts\ntopics:\n  /g: {variable: imu, type: position}\n");
  EXPECT_NE(e.find("variable 'imu' is 5x6: 6 values per sample, type position has 3 (x y z); select them with columns"),
            std::string::npos) << e;
  e = ErrorOf("time: ts\ntopics:\n  /g: {variable: imu, type: position, columns: [0, 1, 6]}\n");
  EXPECT_NE(e.find("it has no column 6 (columns are 0-based; 6 per sample)"), std::string::npos) << e;
  e = ErrorOf("time: ts\ntopics:\n  /g: {variable: label, type: scalar}\n");
  EXPECT_NE(e.find("variable 'label' is a char array; expected a numeric array"), std::string::npos) << e;
  e = ErrorOf("time: bad_ts\ntopics:\n  /g: {variable: gt, type: position}\n");
  EXPECT_NE(e.find("time 'bad_ts' sample 2 (2.000000000 s) is not after the previous one"), std::string::npos) << e;
  e = ErrorOf("time: ts\ntopics:\n  /g: {variable: nan, type: position}\n");
  EXPECT_NE(e.find("variable 'nan' sample 0 field x is not finite"), std::string::npos) << e;
  e = ErrorOf("time: imu\ntopics:\n  /g: {variable: gt, type: position}\n");
  EXPECT_NE(e.find("time variable 'imu' is 5x6; expected one row or one column"), std::string::npos) << e;
  e = ErrorOf("topics:\n  /g: {variable: gt, type: position}\n");
  EXPECT_NE(e.find("no time variable"), std::string::npos) << e;
  test::WriteText(dir_.File("not.mat"), "hello\n");
  try {
    test::OpenSource(registry_, "mat", dir_.File("d2.yaml"), "file: " + dir_.File("not.mat") + "\ntime: ts\ntopics:\n  /g: {variable: gt, type: position}\n");
    FAIL() << "a text file was read as .mat";
  } catch (const DataError& ex) {
    EXPECT_NE(std::string(ex.what()).find("not a readable MATLAB .mat file"), std::string::npos) << ex.what();
  }
}

// A PyShoe trial (../shared/data/pyshoe-vicon-zupt), read as it is.
TEST_F(MatSourceTest, PyShoeTrial) {
  const char* env = std::getenv("KESTREL_DATA_DIR");
  const std::string file = (env ? std::string(env) : std::string(KESTREL_SOURCE_DIR) + "/../shared/data") +
                           "/pyshoe-vicon-zupt/data/vicon/processed/2017-11-22-11-22-03.mat";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no data: " << file << " (set KESTREL_DATA_DIR)";
  auto s = test::OpenSource(registry_, "mat", dir_.File("p.yaml"),
                            "file: " + file + "\ntime: ts\ntopics:\n  /imu: {variable: imu, type: imu}\n"
                            "  /vicon: {variable: gt, type: position}\n  /zv: {variable: zv_vicon_opt, type: flag}\n");
  std::map<std::string, long> count;
  double zv = 0;
  while (auto m = s->Next()) {
    ++count[m->topic];
    if (m->topic == "/zv") zv += m->values(0);
  }
  EXPECT_EQ(count["/imu"], 6490);  // SOURCE.md
  EXPECT_EQ(count["/vicon"], 6490);
  EXPECT_NEAR(zv / 6490.0, 0.61, 0.01);  // SOURCE.md: zv_vicon fraction 0.61
}

}  // namespace
}  // namespace kestrel
