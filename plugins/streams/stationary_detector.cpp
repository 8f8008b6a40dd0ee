// Stream processor "stationary_detector": a zero-velocity detector on an IMU
// stream (the SHOE generalized likelihood-ratio test, Skog, Handel, Nilsson,
// Rantakokko, "Zero-velocity detection: an algorithm evaluation", IEEE T-BME
// 2010), emitting the flag stream the hover factor takes from an autopilot.
#include <cmath>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "kestrel/plugin.hpp"

namespace {

class StationaryDetector final : public kestrel::StreamProcessor {
 public:
  explicit StationaryDetector(const kestrel::StreamSetup& s)
      : window_(static_cast<std::size_t>(s.params.Int("window"))),
        blocks_(s.params.String("windowing") == "blocks"),
        inv_var_a_(1.0 / std::pow(s.params.Double("sigma_accel"), 2)),
        inv_var_g_(1.0 / std::pow(s.params.Double("sigma_gyro"), 2)),
        threshold_(s.params.Double("threshold")),
        gravity_(s.params.Double("gravity")) {}

  void OnMeasurement(const kestrel::Measurement& m, kestrel::StreamOutput& out) override {
    samples_.push_back(m.values);
    if (blocks_) {
      block_.push_back({m.stamp, m.origin});
      if (samples_.size() < window_) return;
      // One statistic per block of `window` samples, given to each of them.
      const bool still = Statistic() < threshold_;
      for (const auto& [stamp, origin] : block_) out.Emit(Flag(stamp, origin, still));
      samples_.clear();
      block_.clear();
      return;
    }
    if (samples_.size() > window_) samples_.pop_front();
    if (samples_.size() < window_) {
      out.Drop(m, "window not yet full");
      return;
    }
    out.Emit(Flag(m.stamp, m.origin, Statistic() < threshold_));  // causal: the window ends at this sample
  }

  void Finish(kestrel::StreamOutput& out) override {
    kestrel::Measurement last;
    for (const auto& [stamp, origin] : block_) {
      last.origin = origin;
      out.Drop(last, "in the incomplete last block (windowing: blocks)");
    }
  }

  static kestrel::Measurement Flag(kestrel::Time stamp, const std::string& origin, bool still) {
    kestrel::Measurement flag;
    flag.stamp = stamp;
    flag.values = Eigen::VectorXd::Constant(1, still ? 1.0 : 0.0);
    flag.origin = origin;
    return flag;
  }

  /// T = 1/W sum_k ( |a_k - g a_mean/|a_mean||^2 / sigma_a^2 + |w_k|^2 / sigma_g^2 ).
  double Statistic() const {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& v : samples_) mean += v.head<3>();
    mean /= static_cast<double>(samples_.size());
    const double n = mean.norm();
    const Eigen::Vector3d up = n > 0 ? Eigen::Vector3d(mean / n) : Eigen::Vector3d::UnitZ();
    double t = 0;
    for (const auto& v : samples_)
      t += inv_var_a_ * (v.head<3>() - gravity_ * up).squaredNorm() + inv_var_g_ * v.tail<3>().squaredNorm();
    return t / static_cast<double>(samples_.size());
  }

 private:
  std::size_t window_;
  bool blocks_;
  double inv_var_a_, inv_var_g_, threshold_, gravity_;
  std::deque<Eigen::VectorXd> samples_;
  std::vector<std::pair<kestrel::Time, std::string>> block_;  ///< windowing: blocks: the block's stamps and origins
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "stationary_detector";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kStreamProcessor;
  d.summary = "zero-velocity detector on an IMU stream (SHOE GLRT), emitting a flag stream (1: still)";
  d.accepted_types = {"imu"};
  d.output_type = "flag";
  d.description = R"(The SHOE detector (Skog et al., IEEE T-BME 2010): over the last `window` IMU samples,

`T = 1/W sum_k ( |a_k - g a_mean / |a_mean||^2 / sigma_accel^2 + |w_k|^2 / sigma_gyro^2 )`,

and the emitted flag is 1 (still) when `T < threshold`, else 0.

- `windowing: sliding` (the default): one flag per IMU sample from the `window`-th on, over
  the `window` samples ending at it and stamped with it (a causal detector, so the flag can
  be used online; it lags a start of motion by up to `window` samples).
- `windowing: blocks`: the samples are cut into consecutive blocks of `window` from the first
  on, and every sample of a block gets the block's flag, emitted when the block is complete
  (PyShoe's implementation; it looks up to `window - 1` samples ahead). The samples of an
  incomplete last block get no flag (counted as dropped). Feed it to the `hover`
factor (`topic:` the stream) for zero-velocity updates on a vehicle or a foot that has no
autopilot to say so. `sigma_accel`, `sigma_gyro` and `threshold` are the detector's tuning, not
the IMU's noise densities: PyShoe's grid-searched thresholds for a foot-mounted IMU at 200 Hz
(window 5, sigma_accel 0.01 m/s^2, sigma_gyro 0.1 deg/s) lie between 1e6 and 1e8; for its
VICON set PyShoe uses sigma_accel 0.00098 m/s^2, sigma_gyro 8.7266463e-5 rad/s and gravity
9.8029 with the per-trial threshold `G_shoe_opt` (configs/datasets/pyshoe_vicon_zupt.yaml).

With `reference:` (a flag topic, e.g. stance labels) summary.json gives the flags' precision
and recall against it (docs/pipeline.md, "streams").)";
  d.schema.Int("window", "samples", "samples in the test window").Default(5).Min(1).Max(100000);
  d.schema.Double("sigma_accel", "m/s^2", "accelerometer sigma of the test").Default(0.01).Min(0, false);
  d.schema.Double("sigma_gyro", "rad/s", "gyroscope sigma of the test").Default(0.1 * 3.14159265358979323846 / 180.0).Min(0, false);
  d.schema.Double("threshold", "", "T below this is still").Default(1e7).Min(0, false);
  d.schema.Double("gravity", "m/s^2", "magnitude of gravity").Default(9.81).Min(0, false);
  d.schema.Enum("windowing", {"sliding", "blocks"}, "sliding: a causal window ending at each sample; blocks: "
                "consecutive blocks of window samples, each sample gets its block's flag (PyShoe)").Default("sliding");
  d.make_stream = [](const kestrel::StreamSetup& s) { return std::make_unique<StationaryDetector>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
