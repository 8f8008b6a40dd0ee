// Plugin "position_prior": world-frame position measurements of a body.
#include "kestrel/plugin.hpp"
#include "position_residual.hpp"

namespace {

class PositionPrior final : public kestrel::FactorPlugin {
 public:
  explicit PositionPrior(const kestrel::FactorSetup& s)
      : body_(s.body_ids.at(0)),
        sigma_(s.params.Vector3("sigma")),
        lever_arm_(s.params.Vector3("lever_arm")) {
    if (s.body_ids.size() != 1)
      s.params.Fail("sigma", "position_prior acts on one body (body: <name>), not between two");
  }

  void OnMeasurement(const kestrel::Measurement& m, kestrel::FactorContext& ctx) override {
    ctx.AddAt(m.stamp, {body_},
              std::make_unique<kestrel::position_prior::PositionResidual>(m.values.head<3>(), lever_arm_, sigma_),
              &m);
  }

 private:
  int body_;
  Eigen::Vector3d sigma_, lever_arm_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "position_prior";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kFactor;
  d.summary = "world-frame position of a point on the body, per-axis sigmas (the study's LiDAR 'GPS factor')";
  d.accepted_types = {"position", "pose"};
  d.schema.Vector("sigma", 3, "m", "standard deviation per world axis (x, y, z), or one for all")
      .Broadcast()
      .Min(0, false);
  d.schema.Vector("lever_arm", 3, "m", "measured point in the body frame").Default({0, 0, 0});
  d.make_factor = [](const kestrel::FactorSetup& s) { return std::make_unique<PositionPrior>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
