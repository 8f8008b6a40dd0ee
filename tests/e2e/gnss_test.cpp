// gnss_position against position_prior: the figure-of-eight's position fixes
// turned into latitude, longitude and altitude (GeographicLib, about an
// origin), read back by the csv source as `geodetic` and converted by the
// plugin, give the same trajectory as the metric fixes.
#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "test_support.hpp"

namespace kestrel {
namespace {

constexpr double kLat0 = 42.375812, kLon0 = -71.147395, kAlt0 = 7.3;

std::vector<std::vector<double>> Rows(const std::string& tum) {
  std::vector<std::vector<double>> out;
  std::istringstream in(tum);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream r(line);
    std::vector<double> v;
    for (double x; r >> x;) v.push_back(x);
    out.push_back(v);
  }
  return out;
}

class Gnss : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    auto sim = test::RunCommand(std::string(KESTREL_SIM_BIN) + " --seed 7 --duration 60 -o " + dir_->File("data"));
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    // position.csv (t,x,y,z ENU metres) -> fix.csv (t,lat,lon,alt).
    std::ifstream in(dir_->File("data/position.csv"));
    std::ofstream out(dir_->File("data/fix.csv"));
    GeographicLib::LocalCartesian local(kLat0, kLon0, kAlt0);
    std::string line;
    std::getline(in, line);
    out << "t,lat,lon,alt\n";
    while (std::getline(in, line)) {
      std::string t;
      double x, y, z, lat, lon, alt;
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream r(line);
      r >> t >> x >> y >> z;
      local.Reverse(x, y, z, lat, lon, alt);
      char buf[128];
      std::snprintf(buf, sizeof buf, "%.15f,%.15f,%.9f", lat, lon, alt);
      out << t << "," << buf << "\n";
    }
  }
  static void TearDownTestSuite() { delete dir_; }

  test::CommandResult Run(const std::string& extra, const std::string& out) {
    return test::RunCommand(std::string(KESTREL_BIN) + " run " + KESTREL_SOURCE_DIR + "/examples/figure8/pipeline.yaml" +
                            " --set data.dir=" + dir_->File("data") + " " + extra + " -o " + dir_->File(out));
  }
  // The topic sorts after /uav/imu: the first fix has the first IMU sample's stamp, and equal
  // stamps are delivered in topic name order (docs/pipeline.md 15.1), so a name before
  // /uav/imu would meet no state yet and be skipped.
  static std::string GnssSet(const std::string& origin) {
    return "--set data.topics./uav/position_geodetic.file=fix.csv --set data.topics./uav/position_geodetic.type=geodetic "
           "--set factors.position.enabled=false --set factors.fix.plugin=gnss_position --set factors.fix.body=uav "
           "--set factors.fix.topic=/uav/position_geodetic --set factors.fix.sigma=0.1 " + origin;
  }
  static test::TempDir* dir_;
};
test::TempDir* Gnss::dir_ = nullptr;

TEST_F(Gnss, GeodeticFixesGiveTheSameTrajectoryAsMetricOnes) {
  auto a = Run("", "metric");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  auto b = Run(GnssSet("--set 'factors.fix.origin=[42.375812, -71.147395, 7.3]'"), "geodetic");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const auto ra = Rows(test::ReadText(dir_->File("metric/trajectory_uav.tum")));
  const auto rb = Rows(test::ReadText(dir_->File("geodetic/trajectory_uav.tum")));
  ASSERT_EQ(ra.size(), rb.size());
  ASSERT_GT(ra.size(), 500u);
  double worst = 0;
  for (std::size_t i = 0; i < ra.size(); ++i)
    for (int k = 1; k <= 3; ++k) worst = std::max(worst, std::abs(ra[i][k] - rb[i][k]));
  EXPECT_LT(worst, 1e-5) << "largest position difference (m)";
}

TEST_F(Gnss, WithoutAnOriginTheFirstFixIsTheOrigin) {
  // The pipeline has no prior on the first position: the fixes alone place the
  // trajectory, which therefore moves by minus the first fix (ENU about another
  // origin 0.7 m away: a translation to well under 1e-4 m over the 20 m path).
  auto a = Run("", "metric2");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  auto b = Run(GnssSet(""), "first_fix");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  std::string pos = test::ReadText(dir_->File("data/position.csv"));
  pos = pos.substr(pos.find('\n') + 1);
  std::replace(pos.begin(), pos.end(), ',', ' ');
  const std::vector<double> fix0 = Rows(pos).at(0);
  const auto ra = Rows(test::ReadText(dir_->File("metric2/trajectory_uav.tum")));
  const auto rb = Rows(test::ReadText(dir_->File("first_fix/trajectory_uav.tum")));
  ASSERT_EQ(ra.size(), rb.size());
  double worst = 0;
  for (std::size_t i = 0; i < ra.size(); ++i)
    for (int k = 1; k <= 3; ++k) worst = std::max(worst, std::abs(ra[i][k] - fix0[k] - rb[i][k]));
  EXPECT_LT(worst, 1e-4) << "first fix " << fix0[1] << " " << fix0[2] << " " << fix0[3];
}

TEST_F(Gnss, BadOriginAndBadFixesAreClearErrors) {
  auto r = Run(GnssSet("--set 'factors.fix.origin=[142, 0, 0]'"), "bad_origin");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("factors.fix.origin: expected [latitude deg in [-90, 90]"), std::string::npos) << r.output;
  // A fix with latitude 95 names its row.
  std::string fixes = test::ReadText(dir_->File("data/fix.csv"));
  const std::size_t row3 = fixes.find('\n', fixes.find('\n', fixes.find('\n') + 1) + 1) + 1;
  const std::size_t comma = fixes.find(',', row3);
  fixes.replace(comma + 1, fixes.find(',', comma + 1) - comma - 1, "95.0");
  test::WriteText(dir_->File("data/bad_fix.csv"), fixes);
  r = Run(GnssSet("--set data.topics./uav/position_geodetic.file=bad_fix.csv"), "bad_fix");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("bad_fix.csv:4: latitude 95"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace kestrel
