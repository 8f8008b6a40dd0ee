// Plugin "position_prior": position measurements of a body, in the world frame
// (body: <name>) or relative to a second body (between: [a, b]).
#include "kestrel/plugin.hpp"
#include "kestrel/whitening.hpp"
#include "position_residual.hpp"

namespace {

class PositionPrior final : public kestrel::FactorPlugin {
 public:
  explicit PositionPrior(const kestrel::FactorSetup& s)
      : bodies_(s.body_ids),
        lever_arm_(s.params.Vector3("lever_arm")),
        in_b_frame_(s.params.String("frame") == "body_b"),
        from_message_(s.params.String("sigma_from") == "message") {
    if (bodies_.size() == 1 && in_b_frame_)
      s.params.Fail("frame", "frame: body_b needs between: [a, b]; with body: the measurement is in the world frame");
    if (auto sigma = kestrel::ConfiguredSigma(s.params, "sigma", "m")) sigma_ = *sigma;
    if (s.params.Has("lever_arm_from")) {
      if (s.params.Has("time_offset"))
        s.params.Fail("lever_arm_from", "give lever_arm_from or time_offset, not both (one variable per instance)");
      if (s.sensor_frame || lever_arm_.squaredNorm() > 0)
        s.params.Fail("lever_arm_from", "the lever arm is the variable's: give no lever_arm or sensor_frame as well");
      lever_arm_variable_ = s.Variable("lever_arm_from", kestrel::VariableKind::kVector, 3).id;
    }
    if (s.params.Has("time_offset")) {
      if (bodies_.size() != 1)
        s.params.Fail("time_offset", "a time offset goes with an absolute position (body:), not between: [a, b]");
      time_offset_ = s.Variable("time_offset", kestrel::VariableKind::kVector, 1).id;
    }
    if (s.sensor_frame) {
      if (s.sensor_frame->body != 0)
        s.params.Fail("lever_arm", "sensor_frame '" + s.sensor_frame->name + "' is fixed in body '" +
                                       s.bodies.at(static_cast<std::size_t>(s.sensor_frame->body)) +
                                       "': the measured point is on the first body (" + s.bodies.at(0) + ")");
      if (lever_arm_.squaredNorm() > 0)
        s.params.Fail("lever_arm", "give the measured point by lever_arm or by sensor_frame, not both");
      lever_arm_ = s.sensor_frame->t_BS;
    }
  }

  void OnMeasurement(const kestrel::Measurement& m, kestrel::FactorContext& ctx) override {
    using kestrel::position_prior::PositionResidual;
    const Eigen::Vector3d z = m.values.head<3>();
    auto r = bodies_.size() == 2
                 ? std::make_unique<PositionResidual>(PositionResidual::Relative(z, lever_arm_, sigma_, in_b_frame_))
                 : std::make_unique<PositionResidual>(z, lever_arm_, sigma_);
    if (from_message_) {
      if (!m.covariance) {
        ctx.Skip(m, kestrel::kNoMessageCovariance);
        return;
      }
      const Eigen::MatrixXd& C = *m.covariance;
      // A pose's 6x6 covariance: its position block.
      r->SetSqrtInformation(kestrel::SqrtInformation(C.rows() == 6 ? Eigen::MatrixXd(C.topLeftCorner(3, 3)) : C, 3, m.origin));
    }
    if (lever_arm_variable_ >= 0) {
      ctx.AddAt(m.stamp, bodies_,
                std::make_unique<kestrel::position_prior::LeverArmPositionResidual>(std::move(*r), lever_arm_variable_),
                &m);
      return;
    }
    if (time_offset_ >= 0) {
      ctx.AddAt(m.stamp, bodies_,
                std::make_unique<kestrel::position_prior::TimeOffsetPositionResidual>(std::move(*r), time_offset_), &m);
      return;
    }
    ctx.AddAt(m.stamp, bodies_, std::move(r), &m);
  }

 private:
  std::vector<int> bodies_;
  Eigen::Vector3d sigma_ = Eigen::Vector3d::Ones(), lever_arm_;
  bool in_b_frame_;
  bool from_message_;
  int time_offset_ = -1;  ///< a time-offset variable, or -1
  int lever_arm_variable_ = -1;  ///< a lever-arm variable, or -1
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "position_prior";
  d.version = "1.3.0";
  d.role = kestrel::PluginRole::kFactor;
  d.summary =
      "position of a point on a body: in the world frame (body:; the study's LiDAR 'GPS factor'), or "
      "relative to a second body (between: [a, b])";
  d.accepted_types = {"position", "pose"};
  d.takes_sensor_frame = true;
  d.description = R"(Residual, whitened by the per-axis `sigma`:

- `body: a` (absolute): `r = (p_a + R_a * lever_arm - z) / sigma`, with `z` the measured
  world-frame position. This is the study's LiDAR "GPS factor": the UGV's LiDAR detection
  of the UAV, already expressed in the world frame.
- `between: [a, b]` (relative): `r = (F * (p_a + R_a * lever_arm - p_b) - z) / sigma`,
  with `F = I` (`frame: world`) or `F = R_b^T` (`frame: body_b`, the measurement is in
  b's body frame). For a `kind: position` body b, R_b is the identity.

`sigma_from: message` whitens by each message's covariance instead (the 3x3 position block;
a message without one is skipped and counted). The measured point is given by `lever_arm` or,
equivalently, by the instance's `sensor_frame:` (its translation in the first body's frame,
e.g. a GNSS antenna declared under `frames:`). Measurements of type `pose` use their position part. Each measurement is applied at its
own stamp (exact association) unless the instance sets `association: nearest`.

**Clock offset.** `time_offset: <variable>` names a `variables:` entry (type vector, dim 1,
seconds): the sensor's clock is that much behind the IMU's, so a position stamped t was
measured at t + dt. To first order, `r = (p + R * lever_arm + v * dt - z) / sigma`, with the
body's velocity at the stamp (the rotation rate's share of a lever arm's motion is neglected):
good for offsets of tens of milliseconds; `time_offset_s` on the topic applies a known one
exactly. Absolute positions only.

**Unknown lever arm.** `lever_arm_from: <variable>` names a `variables:` entry (type vector,
dim 3, m, in the first body's frame) that is the measured point's lever arm, estimated:
a GNSS antenna or a LiDAR target whose mounting was not measured. Give its nominal value
as the variable's `initial` and its uncertainty as its prior.)";
  d.schema.Vector("sigma", 3, "m", "standard deviation per axis (x, y, z of the measurement frame), or one for all")
      .Broadcast()
      .Min(0, false)
      .Optional();
  d.schema.Enum("sigma_from", {"config", "message"}, "config: `sigma`; message: each message's covariance")
      .Default("config");
  d.schema.Vector("lever_arm", 3, "m", "measured point in the (first) body's frame").Default({0, 0, 0});
  d.schema.Enum("frame", {"world", "body_b"},
                "relative mode: the measurement is a - b in the world frame, or in body b's frame")
      .Default("world");
  d.schema.String("lever_arm_from", "a vector variable of dim 3 (variables:, m): the measured point's lever arm in "
                  "the first body's frame, estimated (instead of lever_arm)").Optional();
  d.schema.String("time_offset", "a vector variable of dim 1 (variables:, s): the sensor's clock offset behind the "
                  "IMU's, estimated").Optional();
  d.make_factor = [](const kestrel::FactorSetup& s) { return std::make_unique<PositionPrior>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
