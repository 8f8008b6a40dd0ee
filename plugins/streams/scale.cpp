// Stream processor "scale": values[i] = factor[i] * values[i] + offset[i].
#include "kestrel/plugin.hpp"

namespace {

Eigen::VectorXd PerField(const kestrel::Params& p, const std::string& key, long n, const std::string& type) {
  Eigen::VectorXd v = p.Vector(key);
  if (v.size() == 1) v = Eigen::VectorXd::Constant(n, v(0));
  if (v.size() != n)
    p.Fail(key, "expected one value, or " + std::to_string(n) + " (one per field of " + type + "), found " +
                    std::to_string(v.size()));
  return v;
}

class Scale final : public kestrel::StreamProcessor {
 public:
  explicit Scale(const kestrel::StreamSetup& s) {
    const kestrel::MeasurementType* t = kestrel::FindMeasurementType(s.input_type);
    const long n = t ? static_cast<long>(t->fields.size()) : 0;
    if (n == 0) s.params.Fail("factor", "type " + s.input_type + " has no numeric fields to scale");
    factor_ = PerField(s.params, "factor", n, s.input_type);
    offset_ = PerField(s.params, "offset", n, s.input_type);
  }
  void OnMeasurement(const kestrel::Measurement& m, kestrel::StreamOutput& out) override {
    kestrel::Measurement d = m;
    d.values = factor_.cwiseProduct(m.values) + offset_;
    if (d.covariance) d.covariance = factor_.asDiagonal() * *d.covariance * factor_.asDiagonal();
    out.Emit(std::move(d));
  }

 private:
  Eigen::VectorXd factor_, offset_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "scale";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kStreamProcessor;
  d.summary = "values[i] = factor[i] * values[i] + offset[i] (per field, or one for all)";
  d.description = R"(An affine change of every value, per field of the input's type or one for all: a
unit change the csv source's `units:` does not know, a sign flip of an axis, a bias
added for a sensitivity study. A covariance the measurement carries is scaled with it
(`F C F`). Numeric types only; quaternion fields are not renormalised, so do not scale
`pose` or `orientation` attitudes.)";
  d.schema.Vector("factor", 0, "", "per-field factor, or one for all").Broadcast().Default({1.0});
  d.schema.Vector("offset", 0, "the type's units", "per-field offset, added after the factor").Broadcast().Default({0.0});
  d.make_stream = [](const kestrel::StreamSetup& s) { return std::make_unique<Scale>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
