// Plugin "velocity": velocity priors (e.g. visual odometry) in the body or world frame.
#include "kestrel/plugin.hpp"
#include "velocity_residual.hpp"

namespace {

class Velocity final : public kestrel::FactorPlugin {
 public:
  explicit Velocity(const kestrel::FactorSetup& s)
      : body_(s.body_ids.at(0)), sigma_(s.params.Vector3("sigma")), body_frame_(s.params.String("frame") == "body") {
    if (s.body_ids.size() != 1) s.params.Fail("frame", "velocity acts on one body (body: <name>)");
  }
  void OnMeasurement(const kestrel::Measurement& m, kestrel::FactorContext& ctx) override {
    ctx.AddAt(m.stamp, {body_},
              std::make_unique<kestrel::velocity::VelocityResidual>(m.values.head<3>(), sigma_, body_frame_), &m);
  }

 private:
  int body_;
  Eigen::Vector3d sigma_;
  bool body_frame_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "velocity";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kFactor;
  d.summary = "velocity prior (e.g. visual odometry) in the body or world frame, per-axis sigmas";
  d.accepted_types = {"velocity"};
  d.description = R"(Velocity prior, e.g. from visual odometry, per-axis `sigma`:

- `frame: body`: `r = (R^T * v_W - z) / sigma`, the velocity in the body (IMU) frame.
- `frame: world`: `r = (v_W - z) / sigma`.

Applied at the measurement's own time.)";
  d.schema.Vector("sigma", 3, "m/s", "standard deviation per axis of `frame`, or one for all").Broadcast().Min(0, false);
  d.schema.Enum("frame", {"body", "world"}, "frame the measured velocity is expressed in").Default("body");
  d.make_factor = [](const kestrel::FactorSetup& s) { return std::make_unique<Velocity>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
