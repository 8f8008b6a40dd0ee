// Plugin "position_prior": position measurements of a body, in the world frame
// (body: <name>) or relative to a second body (between: [a, b]).
#include "kestrel/plugin.hpp"
#include "position_residual.hpp"

namespace {

class PositionPrior final : public kestrel::FactorPlugin {
 public:
  explicit PositionPrior(const kestrel::FactorSetup& s)
      : bodies_(s.body_ids),
        sigma_(s.params.Vector3("sigma")),
        lever_arm_(s.params.Vector3("lever_arm")),
        in_b_frame_(s.params.String("frame") == "body_b") {
    if (bodies_.size() == 1 && in_b_frame_)
      s.params.Fail("frame", "frame: body_b needs between: [a, b]; with body: the measurement is in the world frame");
  }

  void OnMeasurement(const kestrel::Measurement& m, kestrel::FactorContext& ctx) override {
    using kestrel::position_prior::PositionResidual;
    const Eigen::Vector3d z = m.values.head<3>();
    auto r = bodies_.size() == 2
                 ? std::make_unique<PositionResidual>(PositionResidual::Relative(z, lever_arm_, sigma_, in_b_frame_))
                 : std::make_unique<PositionResidual>(z, lever_arm_, sigma_);
    ctx.AddAt(m.stamp, bodies_, std::move(r), &m);
  }

 private:
  std::vector<int> bodies_;
  Eigen::Vector3d sigma_, lever_arm_;
  bool in_b_frame_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "position_prior";
  d.version = "1.1.0";
  d.role = kestrel::PluginRole::kFactor;
  d.summary =
      "position of a point on a body: in the world frame (body:; the study's LiDAR 'GPS factor'), or "
      "relative to a second body (between: [a, b])";
  d.accepted_types = {"position", "pose"};
  d.description = R"(Residual, whitened by the per-axis `sigma`:

- `body: a` (absolute): `r = (p_a + R_a * lever_arm - z) / sigma`, with `z` the measured
  world-frame position. This is the study's LiDAR "GPS factor": the UGV's LiDAR detection
  of the UAV, already expressed in the world frame.
- `between: [a, b]` (relative): `r = (F * (p_a + R_a * lever_arm - p_b) - z) / sigma`,
  with `F = I` (`frame: world`) or `F = R_b^T` (`frame: body_b`, the measurement is in
  b's body frame). For a `kind: position` body b, R_b is the identity.

Measurements of type `pose` use their position part. Each measurement is applied at its
own stamp (exact association) unless the instance sets `association: nearest`.)";
  d.schema.Vector("sigma", 3, "m", "standard deviation per axis (x, y, z of the measurement frame), or one for all")
      .Broadcast()
      .Min(0, false);
  d.schema.Vector("lever_arm", 3, "m", "measured point in the (first) body's frame").Default({0, 0, 0});
  d.schema.Enum("frame", {"world", "body_b"},
                "relative mode: the measurement is a - b in the world frame, or in body b's frame")
      .Default("world");
  d.make_factor = [](const kestrel::FactorSetup& s) { return std::make_unique<PositionPrior>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
