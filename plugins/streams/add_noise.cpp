// Stream processor "add_noise": adds seeded Gaussian noise to every value.
#include <random>

#include "kestrel/plugin.hpp"

namespace {

class AddNoise final : public kestrel::StreamProcessor {
 public:
  explicit AddNoise(const kestrel::StreamSetup& s)
      : sigma_(s.params.Vector("sigma")), gen_(static_cast<std::uint64_t>(s.params.Int("seed"))) {
    const kestrel::MeasurementType* t = kestrel::FindMeasurementType(s.input_type);
    const long n = t ? static_cast<long>(t->fields.size()) : 0;
    if (n == 0) s.params.Fail("sigma", "type " + s.input_type + " has no numeric fields to add noise to");
    if (sigma_.size() == 1) sigma_ = Eigen::VectorXd::Constant(n, sigma_(0));
    if (sigma_.size() != n)
      s.params.Fail("sigma", "expected one sigma, or " + std::to_string(n) + " (one per field of " + s.input_type +
                                 "), found " + std::to_string(sigma_.size()));
    for (Eigen::Index i = 0; i < sigma_.size(); ++i)
      if (!(sigma_(i) >= 0)) s.params.Fail("sigma", "sigmas must be >= 0");
  }
  void OnMeasurement(const kestrel::Measurement& m, kestrel::StreamOutput& out) override {
    kestrel::Measurement d = m;
    for (Eigen::Index i = 0; i < d.values.size(); ++i) d.values(i) += sigma_(i) * normal_(gen_);
    out.Emit(std::move(d));
  }

 private:
  Eigen::VectorXd sigma_;
  std::mt19937_64 gen_;
  std::normal_distribution<double> normal_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "add_noise";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kStreamProcessor;
  d.summary = "adds zero-mean Gaussian noise (per-field sigma, seeded) to every measurement";
  d.description = R"(`values[i] += sigma[i] * n`, `n ~ N(0, 1)` from a 64-bit Mersenne Twister seeded with
`seed` (the same seed and data give the same stream on the same build). `sigma`: one value
for every field, or one per field of the input's type, in the type's units (e.g. `imu`:
m/s^2 for ax..az, rad/s for wx..wz). The covariance the measurement carries is not changed:
set the consuming factor's sigma. Numeric types only.)";
  d.schema.Vector("sigma", 0, "the type's units", "standard deviation per field, or one for all").Broadcast();
  d.schema.Int("seed", "", "random seed").Default(1).Min(0);
  d.make_stream = [](const kestrel::StreamSetup& s) { return std::make_unique<AddNoise>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
