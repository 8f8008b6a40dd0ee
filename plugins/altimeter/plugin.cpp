// Plugin "altimeter": elevation above a reference level, or a downward range finder.
#include "altimeter_residual.hpp"
#include "kestrel/plugin.hpp"

namespace {

class Altimeter final : public kestrel::FactorPlugin {
 public:
  explicit Altimeter(const kestrel::FactorSetup& s)
      : instance_(s.instance), body_(s.body_ids.at(0)), sigma_(s.params.Double("sigma")) {
    if (s.body_ids.size() != 1) s.params.Fail("sigma", "altimeter acts on one body (body: <name>)");
    Eigen::Vector3d up = s.params.Vector3("up");
    if (up.norm() < 1e-9) s.params.Fail("up", "must be a non-zero direction");
    model_.up = up.normalized();
    model_.reference_height = s.params.Double("reference_height");
    model_.lever_arm = s.params.Vector3("lever_arm");
    model_.range_finder = s.params.String("mode") == "range_finder";
    Eigen::Vector3d beam = s.params.Vector3("beam_axis");
    if (beam.norm() < 1e-9) s.params.Fail("beam_axis", "must be a non-zero direction");
    model_.beam_axis = beam.normalized();
    if (s.params.Has("reference_height_sigma")) {
      // The plugin's own variable: the user declares nothing under variables:.
      kestrel::VariableRequest r;
      r.name = "reference_height";
      r.initial = {model_.reference_height};
      r.prior_sigma = {s.params.Double("reference_height_sigma")};
      reference_ = s.DeclareVariable(r).id;
    }
  }
  void OnMeasurement(const kestrel::Measurement& m, kestrel::FactorContext& ctx) override {
    const double z = m.values[0];
    if (model_.range_finder && z < 0)
      throw kestrel::DataError(m.origin + ": factor '" + instance_ + "': range " + std::to_string(z) +
                               " m is negative");
    kestrel::altimeter::AltimeterResidual r(z, sigma_, model_);
    if (reference_ >= 0)
      ctx.AddAt(m.stamp, {body_}, std::make_unique<kestrel::altimeter::ReferenceHeightResidual>(r, reference_), &m);
    else
      ctx.AddAt(m.stamp, {body_}, std::make_unique<kestrel::altimeter::AltimeterResidual>(r), &m);
  }

 private:
  std::string instance_;
  int body_;
  double sigma_;
  kestrel::altimeter::AltimeterResidual::Model model_;
  int reference_ = -1;  ///< the estimated reference height's variable, or -1: reference_height is known
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "altimeter";
  d.version = "1.1.0";
  d.role = kestrel::PluginRole::kFactor;
  d.summary = "height above a flat reference level (elevation), or a downward range finder (height / cos tilt)";
  d.accepted_types = {"range", "scalar"};
  d.description = R"(Height of the sensor above a flat reference level,
`h = up . (p + R * lever_arm) - reference_height`.

- `mode: elevation`: `r = (h - z) / sigma` (barometric or other elevation sensors).
- `mode: range_finder`: a beam along `beam_axis` (body frame, down when level) meets the
  floor at range `h / c`, `c = -up . (R * beam_axis)` the cosine of its tilt:
  `r = (h / c - z) / sigma`. Below a cosine of 0.2 (tilt > 78 deg) c is held at 0.2.

`up` is the world's up direction: `[0, 0, 1]` in ENU (the default), `[0, 0, -1]` in NED.
A negative range-finder reading is a data error.

**Unknown reference.** With `reference_height_sigma`, the reference height is estimated with
the trajectory (a barometer's zero level, a floor's height): the instance declares its own
variable `<instance>.reference_height` (no `variables:` entry needed), with a prior of that
sigma around `reference_height`; summary.json and variables.csv report it. `dr/dh0 = -1/sigma`
(elevation), `-1/(c sigma)` (range finder).)";
  d.schema.Double("sigma", "m", "standard deviation of the measured height or range").Min(0, false);
  d.schema.Enum("mode", {"elevation", "range_finder"}, "what the sensor measures").Default("elevation");
  d.schema.Vector("up", 3, "", "the world's up direction: [0, 0, 1] for ENU, [0, 0, -1] for NED").Default({0, 0, 1});
  d.schema.Double("reference_height", "m", "height of the reference level (floor) along up").Default(0.0);
  d.schema.Double("reference_height_sigma", "m", "estimate the reference height: the sigma of its prior around "
                  "reference_height (declares the variable <instance>.reference_height)").Min(0, false).Optional();
  d.schema.Vector("lever_arm", 3, "m", "sensor position in the body frame").Default({0, 0, 0});
  d.schema.Vector("beam_axis", 3, "", "range finder: beam direction in the body frame").Default({0, 0, -1});
  d.make_factor = [](const kestrel::FactorSetup& s) { return std::make_unique<Altimeter>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
