// Stream processor "stationary_detector": a zero-velocity detector on an IMU
// stream (the SHOE generalized likelihood-ratio test, Skog, Handel, Nilsson,
// Rantakokko, "Zero-velocity detection: an algorithm evaluation", IEEE T-BME
// 2010), emitting the flag stream the hover factor takes from an autopilot.
#include <cmath>
#include <deque>

#include "kestrel/plugin.hpp"

namespace {

class StationaryDetector final : public kestrel::StreamProcessor {
 public:
  explicit StationaryDetector(const kestrel::StreamSetup& s)
      : window_(static_cast<std::size_t>(s.params.Int("window"))),
        inv_var_a_(1.0 / std::pow(s.params.Double("sigma_accel"), 2)),
        inv_var_g_(1.0 / std::pow(s.params.Double("sigma_gyro"), 2)),
        threshold_(s.params.Double("threshold")),
        gravity_(s.params.Double("gravity")) {}

  void OnMeasurement(const kestrel::Measurement& m, kestrel::StreamOutput& out) override {
    samples_.push_back(m.values);
    if (samples_.size() > window_) samples_.pop_front();
    if (samples_.size() < window_) {
      out.Drop(m, "window not yet full");
      return;
    }
    last_statistic_ = Statistic();
    kestrel::Measurement flag;
    flag.stamp = m.stamp;  // causal: the window ends at this sample
    flag.values = Eigen::VectorXd::Constant(1, last_statistic_ < threshold_ ? 1.0 : 0.0);
    flag.origin = m.origin;
    out.Emit(std::move(flag));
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
  double inv_var_a_, inv_var_g_, threshold_, gravity_;
  std::deque<Eigen::VectorXd> samples_;
  double last_statistic_ = 0;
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

and the emitted flag is 1 (still) when `T < threshold`, else 0: one flag per IMU sample from
the `window`-th on, stamped with the window's last sample (a causal detector, so the flag can
be used online; it lags a start of motion by up to `window` samples). Feed it to the `hover`
factor (`topic:` the stream) for zero-velocity updates on a vehicle or a foot that has no
autopilot to say so. `sigma_accel`, `sigma_gyro` and `threshold` are the detector's tuning, not
the IMU's noise densities: PyShoe's grid-searched thresholds for a foot-mounted IMU at 200 Hz
(window 5, sigma_accel 0.01 m/s^2, sigma_gyro 0.1 deg/s) lie between 1e6 and 1e8.)";
  d.schema.Int("window", "samples", "samples in the test window").Default(5).Min(1).Max(100000);
  d.schema.Double("sigma_accel", "m/s^2", "accelerometer sigma of the test").Default(0.01).Min(0, false);
  d.schema.Double("sigma_gyro", "rad/s", "gyroscope sigma of the test").Default(0.1 * 3.14159265358979323846 / 180.0).Min(0, false);
  d.schema.Double("threshold", "", "T below this is still").Default(1e7).Min(0, false);
  d.schema.Double("gravity", "m/s^2", "magnitude of gravity").Default(9.81).Min(0, false);
  d.make_stream = [](const kestrel::StreamSetup& s) { return std::make_unique<StationaryDetector>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
