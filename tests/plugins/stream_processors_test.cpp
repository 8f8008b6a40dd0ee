// The bundled stream processors, loaded as the engine loads them and fed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "config/config_node.hpp"
#include "config/validate.hpp"
#include "kestrel/plugin.hpp"
#include "plugins/plugin_registry.hpp"

namespace kestrel {
namespace {

struct Collect final : StreamOutput {
  std::vector<Measurement> out;
  std::map<std::string, long> dropped;
  void Emit(Measurement m) override { out.push_back(std::move(m)); }
  void Drop(const Measurement&, const std::string& reason) override { ++dropped[reason]; }
};

class StreamProcessors : public ::testing::Test {
 protected:
  void SetUp() override { registry_.Scan({KESTREL_BUNDLED_PLUGIN_DIR}); }
  std::unique_ptr<StreamProcessor> Make(const std::string& plugin, const std::string& yaml,
                                        const std::string& input_type) {
    const PluginDescriptor& d = registry_.Get(plugin).d();
    EXPECT_EQ(d.role, PluginRole::kStreamProcessor);
    DiagnosticSink sink;
    Params p = config::Validate(config::ParseYaml(yaml, "s.yaml"), d.schema, "streams.s", sink);
    sink.ThrowIfAny();
    return d.make_stream(StreamSetup{"s", "/in", input_type, p});
  }
  static Measurement At(double t, Eigen::VectorXd v) {
    Measurement m;
    m.stamp = FromSeconds(t);
    m.values = std::move(v);
    return m;
  }
  PluginRegistry registry_;
};

TEST_F(StreamProcessors, DecimateKeepsOnePerPeriodDespiteJitter) {
  auto p = Make("decimate", "rate_hz: 1\n", "range");
  Collect c;
  for (int k = 0; k <= 100; ++k) {
    const double jitter = (k % 3 == 1 ? -0.002 : 0.001);  // some stamps a little early
    p->OnMeasurement(At(100.0 + 0.1 * k + jitter, Eigen::VectorXd::Constant(1, k)), c);
  }
  ASSERT_EQ(c.out.size(), 11u);
  for (std::size_t i = 0; i < c.out.size(); ++i) EXPECT_EQ(c.out[i].values(0), 10.0 * i) << i;
  EXPECT_EQ(c.dropped["decimated"], 90);
  auto q = Make("decimate", "every: 4\n", "range");
  Collect e;
  for (int k = 0; k < 10; ++k) q->OnMeasurement(At(k, Eigen::VectorXd::Constant(1, k)), e);
  ASSERT_EQ(e.out.size(), 3u);
  EXPECT_EQ(e.out[2].values(0), 8.0);
  EXPECT_THROW(Make("decimate", "rate_hz: 1\nevery: 2\n", "range"), ConfigError);
  EXPECT_THROW(Make("decimate", "{}\n", "range"), ConfigError);
}

TEST_F(StreamProcessors, OutageAndWindowAreRelativeToTheStreamsFirstMeasurement) {
  auto o = Make("outage", "from_s: 2\nto_s: 4\n", "position");
  auto w = Make("time_window", "from_s: 2\nto_s: 4\n", "position");
  Collect co, cw;
  for (int k = 0; k < 10; ++k) {
    o->OnMeasurement(At(50 + k, Eigen::Vector3d(k, 0, 0)), co);
    w->OnMeasurement(At(50 + k, Eigen::Vector3d(k, 0, 0)), cw);
  }
  ASSERT_EQ(co.out.size(), 8u);
  EXPECT_EQ(co.dropped["in the outage"], 2);
  EXPECT_EQ(co.out[2].values(0), 4.0);
  ASSERT_EQ(cw.out.size(), 2u);
  EXPECT_EQ(cw.out[0].values(0), 2.0);
  EXPECT_EQ(cw.dropped["outside the time window"], 8);
  EXPECT_THROW(Make("outage", "from_s: 4\nto_s: 2\n", "position"), ConfigError);
}

TEST_F(StreamProcessors, NoiseIsSeededAndHasItsSigma) {
  auto a = Make("add_noise", "sigma: [0.1, 0.2, 0.3]\nseed: 5\n", "position");
  auto b = Make("add_noise", "sigma: [0.1, 0.2, 0.3]\nseed: 5\n", "position");
  auto c = Make("add_noise", "sigma: [0.1, 0.2, 0.3]\nseed: 6\n", "position");
  Collect ca, cb, cc;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    a->OnMeasurement(At(k, Eigen::Vector3d(1, 2, 3)), ca);
    b->OnMeasurement(At(k, Eigen::Vector3d(1, 2, 3)), cb);
    c->OnMeasurement(At(k, Eigen::Vector3d(1, 2, 3)), cc);
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(ca.out[k].values, cb.out[k].values);
    const Eigen::Vector3d e = ca.out[k].values - Eigen::Vector3d(1, 2, 3);
    mean += e;
    sq += e.cwiseProduct(e);
  }
  EXPECT_NE(ca.out[0].values, cc.out[0].values);
  mean /= n;
  const Eigen::Vector3d sd = (sq / n).cwiseSqrt();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mean(i), 0.0, 4 * 0.1 * (i + 1) / std::sqrt(n));
    EXPECT_NEAR(sd(i), 0.1 * (i + 1), 0.03 * 0.1 * (i + 1));  // ~4 sigma of the sample sd
  }
  EXPECT_THROW(Make("add_noise", "sigma: [0.1, 0.2]\n", "position"), ConfigError);
  EXPECT_THROW(Make("add_noise", "sigma: 0.1\n", "mode"), ConfigError);
}

TEST_F(StreamProcessors, ScaleIsAffinePerFieldAndScalesTheCovariance) {
  auto s = Make("scale", "factor: [2, -1, 0.5]\noffset: [0, 1, 0]\n", "velocity");
  Collect c;
  Measurement m = At(1, Eigen::Vector3d(1, 2, 4));
  m.covariance = Eigen::Matrix3d::Identity();
  s->OnMeasurement(m, c);
  ASSERT_EQ(c.out.size(), 1u);
  EXPECT_EQ(c.out[0].values, Eigen::Vector3d(2, -1, 2));
  EXPECT_EQ(*c.out[0].covariance, Eigen::Vector3d(4, 1, 0.25).asDiagonal().toDenseMatrix());
  EXPECT_THROW(Make("scale", "factor: [1, 2]\n", "velocity"), ConfigError);
}

// SHOE on a synthetic IMU: still (specific force g, no rate), then a swing.
TEST_F(StreamProcessors, StationaryDetectorFlagsTheStillSpans) {
  auto d = Make("stationary_detector", "window: 5\nthreshold: 1.0e6\n", "imu");
  Collect c;
  std::vector<bool> truth;
  for (int k = 0; k < 600; ++k) {
    const double t = k / 200.0;
    const bool moving = t >= 1.0 && t < 2.0;
    Eigen::VectorXd v(6);
    if (moving)
      v << 3 * std::sin(10 * t), 0, 9.81 + 2 * std::cos(10 * t), 2, 4 * std::sin(7 * t) + 1, 1.5;  // turning throughout
    else
      v << 0.003 * std::sin(k), -0.002, 9.81 + 0.004 * std::cos(k), 0.0005, -0.0004, 0.0003;
    d->OnMeasurement(At(t, v), c);
    truth.push_back(!moving);
  }
  ASSERT_EQ(c.out.size(), 596u);  // from the 5th sample on
  EXPECT_EQ(c.dropped["window not yet full"], 4);
  int wrong = 0;
  for (std::size_t i = 0; i < c.out.size(); ++i) {
    const std::size_t k = i + 4;
    // The causal window lags the start of motion by up to 4 samples and still sees motion 4 samples after it ends.
    const bool near_edge = (k >= 200 && k < 204) || (k >= 400 && k < 404);
    if (!near_edge && (c.out[i].values(0) == 1.0) != truth[k]) {
      ++wrong;
      if (wrong < 5) ADD_FAILURE() << "sample " << k << " flag " << c.out[i].values(0);
    }
    EXPECT_EQ(c.out[i].stamp, FromSeconds(k / 200.0));
  }
  EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace kestrel
