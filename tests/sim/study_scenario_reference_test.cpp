// The study's scenario (the simulator's defaults, configs/scenarios/uav_ugv.yaml:
// 150 s, seed 1) against values recorded from the simulator's CSV output before
// long runs repeated the flight pattern (pattern_period). The paper-reproduction
// results are computed on these data, so they must not change: every stream's
// sample count, picked samples of every stream, a per-stream sum of |value| (a
// checksum that sees any change of ~1e-11 of it), the hover and LiDAR windows,
// and the realisation's statistics. Tolerances are relative 1e-12 for samples and
// 1e-11 for sums: far above rounding differences between libm builds, far below
// any change of the motion or the sensor models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "kestrel/params_file.hpp"
#include "scenario_spec.hpp"
#include "sensor_models.hpp"

namespace kestrel::sim {
namespace {

const SimStream& Find(const SimData& d, const std::string& name) {
  for (const auto& s : d.streams)
    if (s.name == name) return s;
  throw std::runtime_error("no stream " + name);
}

double Tolerance(double reference, double relative) {
  return relative * std::max(1.0, std::abs(reference));
}

const SimData& StudyData() {
  static const SimData data = Simulate(ToSpec(LoadParamsFile("", ScenarioSchema(), {})));
  return data;
}

struct Sample {
  const char* stream;
  std::size_t index;
  Time stamp;
  std::vector<double> values;  ///< the CSV columns (the odometry's position only)
};

// Rows of the CSV files of `kestrel-uav-ugv-sim -o OUT --set output.csv=true`.
const std::vector<Sample> kSamples = {
    {"uav_imu", 0, 100000000000, {-0.6525058701164113, 0.8946961060180068, 10.153602762785546, 0.015219962443179021, -0.03419691210133134, 0.009995665884144841}},
    {"uav_imu", 4567, 122835000000, {1.3387902730221253, 0.2519124143869538, 9.923399180807271, -0.006986301263232131, 0.005581901815451807, 0.02360764126874975}},
    {"uav_imu", 17000, 185000000000, {-0.653959568791453, -0.271778204734522, 10.20731536984881, 0.12845947989072226, -0.0787826147249399, 0.09999999107071883}},
    {"uav_imu", 30000, 250000000000, {0.7640595922875868, 0.5464633966707659, 10.294783673130272, -0.12003393785156569, -0.023891588676915744, -0.019191341436657267}},
    {"uav_truth_bias", 0, 100000000000, {0.05137836444690874, -0.06030608161364975, 0.03427404520797035, -0.002828081908060728, -0.001080527368471461, -0.003295205502325478}},
    {"uav_truth_bias", 30000, 250000000000, {0.05132032225580707, -0.060631974467732434, 0.03270689889596781, -0.0028716440757356777, -0.0012050859012920584, -0.0032175650594278684}},
    {"uav_truth", 0, 100000000000, {0.0, 0.0, 0.3, 0.01940347223848273, 0.017029260579555092, 0.3707009671607699, 0.928393398562955}},
    {"uav_truth", 2550, 125500000000, {5.652407690092335, 1.8961545199871996, 1.992595700926583, 0.033716551456100446, -0.007706688631262429, 0.4844635665895802, 0.8741274814096353}},
    {"uav_truth", 9876, 198760000000, {3.1291776053893687, -2.682421121502373, 1.996671312514014, -0.02303085901340428, -0.022401090086150502, 0.4404183982240968, 0.8972175907781667}},
    {"uav_truth", 15000, 250000000000, {5.052320029236336, -2.733183461616626, 1.9931539444469495, -0.014148779435668491, -0.03461909680835678, -0.22925436994318724, 0.9726478108948823}},
    {"ugv_truth", 0, 100000000000, {0.0, 0.0, 0.0, 0.0, 0.0, 0.38268343236508984, 0.9238795325112867}},
    {"ugv_truth", 7000, 170000000000, {1.5529142706151213, 1.4999999999999971, 0.0, 0.0, 0.0, 0.357378894096541, 0.9339594884438689}},
    {"ugv_truth", 15000, 250000000000, {4.242640687119291, -3.0, 0.0, 0.0, 0.0, 1.0, -2.0596337842826493e-15}},
    {"uav_truth_velocity", 0, 100000000000, {0.0, 0.0, 0.0}},
    {"uav_truth_velocity", 6100, 161000000000, {0.04487887470394679, -0.029071168558081326, 0.0018583078836112033}},
    {"uav_truth_velocity", 15000, 250000000000, {-0.42351388497914555, -0.31311561292608864, -0.004692183148822831}},
    {"ugv_odom", 0, 100000000000, {-0.02431068172796044, 0.03661277085573871, -0.028953623375709274}},
    {"ugv_odom", 700, 170000000000, {1.5179646385766454, 1.4668443767843145, 0.00013082492346765465}},
    {"ugv_odom", 1500, 250000000000, {4.165930498299356, -3.1112873724038, 0.0597169942249261}},
    {"lidar", 0, 125400000000, {5.5677680333307595, 1.884742123576701, 1.979108666855635}},
    {"lidar", 193, 197800000000, {3.019197846422873, -2.719548416326366, 1.997551969900803}},
    {"lidar", 385, 240800000000, {2.278514785286939, 2.1727497685393695, 2.1001816001811973}},
    {"uwb", 0, 100000000000, {0.26768070459365845}},
    {"uwb", 1777, 188850000000, {2.198525905609131}},
    {"uwb", 3000, 250000000000, {2.162966251373291}},
    {"altimeter", 0, 100000000000, {0.33293086290359497}},
    {"altimeter", 2222, 211100000000, {2.120222806930542}},
    {"altimeter", 3000, 250000000000, {1.8969374895095825}},
    {"vo_velocity", 0, 100000000000, {0.04154251756613175, -0.035225014086572186, 0.018852650960191477}},
    {"vo_velocity", 3333, 211100000000, {-0.010486608334275262, 1.2789790501440865, 0.011085958572779511}},
    {"vo_velocity", 4500, 250000000000, {-0.22362422929564882, -0.4442343808190337, 0.011728293188399672}},
    {"hover", 0, 100000000000, {0.0}},
    {"hover", 250, 125000000000, {1.0}},
    {"hover", 1500, 250000000000, {0.0}},
};

struct StreamSum {
  const char* stream;
  std::size_t samples;
  int columns;  ///< the CSV columns summed (the odometry's position only)
  double sum_abs;
};

const std::vector<StreamSum> kSums = {
    {"uav_imu", 30001, 6, 326999.2131602901},
    {"uav_truth_bias", 30001, 6, 4583.62085152288},
    {"uav_truth", 15001, 7, 131212.5870812404},
    {"ugv_truth", 15001, 7, 102025.93145385823},
    {"uav_truth_velocity", 15001, 3, 11662.291339330124},
    {"ugv_odom", 1501, 3, 8324.543986080955},
    {"lidar", 386, 3, 2662.7147476640744},
    {"uwb", 3001, 1, 10959.655053593218},
    {"altimeter", 3001, 1, 5895.307656794786},
    {"vo_velocity", 4501, 3, 3596.8945967344753},
    {"hover", 1501, 1, 285.0},
};

TEST(StudyScenarioReference, SampleCountsAndSumsAreUnchanged) {
  for (const StreamSum& ref : kSums) {
    const SimStream& s = Find(StudyData(), ref.stream);
    ASSERT_EQ(s.stamps.size(), ref.samples) << ref.stream;
    double sum = 0.0;  // in the CSV's order: sample by sample, column by column
    for (const Eigen::VectorXd& v : s.values)
      for (int j = 0; j < ref.columns; ++j) sum += std::abs(v(j));
    EXPECT_NEAR(sum, ref.sum_abs, Tolerance(ref.sum_abs, 1e-11)) << ref.stream;
  }
}

TEST(StudyScenarioReference, PickedSamplesAreUnchanged) {
  for (const Sample& ref : kSamples) {
    const SimStream& s = Find(StudyData(), ref.stream);
    ASSERT_LT(ref.index, s.stamps.size()) << ref.stream;
    EXPECT_EQ(s.stamps[ref.index], ref.stamp) << ref.stream << " #" << ref.index;
    for (std::size_t j = 0; j < ref.values.size(); ++j)
      EXPECT_NEAR(s.values[ref.index](static_cast<Eigen::Index>(j)), ref.values[j], Tolerance(ref.values[j], 1e-12))
          << ref.stream << " #" << ref.index << " column " << j;
  }
}

TEST(StudyScenarioReference, WindowsAndStatisticsAreUnchanged) {
  const SimData& d = StudyData();
  auto intervals = [&](const std::string& name) {
    for (const auto& a : d.annotations)
      if (a.name == name) return a.intervals;
    throw std::runtime_error("no annotation " + name);
  };
  const std::vector<std::pair<Time, Time>> hover = {{122000000000, 129000000000},
                                                    {158000000000, 164000000000},
                                                    {195000000000, 203000000000},
                                                    {228000000000, 235000000000}};
  const std::vector<std::pair<Time, Time>> lidar = {{125400000000, 140100000000},
                                                    {164000000000, 173800000000},
                                                    {197000000000, 210100000000},
                                                    {229500000000, 240900000000}};
  EXPECT_EQ(intervals("hover_windows"), hover);
  EXPECT_EQ(intervals("lidar_windows"), lidar);
  const std::vector<std::pair<std::string, double>> facts = {
      {"imu_accel_bias_initial_norm", 0.08632073903616416}, {"imu_gyro_bias_initial_norm", 0.0044748146302693225},
      {"odometry_drift_final_m", 0.18127126427321152},      {"odometry_yaw_drift_final_rad", -0.002264398080740779},
      {"lidar_visible_fraction", 0.3264490339773484},       {"lidar_longest_gap_s", 25.400000000000002},
      {"uwb_nlos_ranges", 63},                              {"hover_reports_on", 285},
      {"hover_reports_wrong", 30}};
  ASSERT_EQ(d.facts.size(), facts.size());
  for (std::size_t i = 0; i < facts.size(); ++i) {
    EXPECT_EQ(d.facts[i].first, facts[i].first);
    EXPECT_NEAR(d.facts[i].second, facts[i].second, Tolerance(facts[i].second, 1e-12)) << facts[i].first;
  }
}

}  // namespace
}  // namespace kestrel::sim
