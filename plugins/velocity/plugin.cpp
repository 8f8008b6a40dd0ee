// Plugin "velocity": velocity priors (visual or wheel odometry) in the body or world frame.
#include <optional>

#include "kestrel/plugin.hpp"
#include "kestrel/whitening.hpp"
#include "velocity_residual.hpp"

namespace {

class Velocity final : public kestrel::FactorPlugin {
 public:
  explicit Velocity(const kestrel::FactorSetup& s)
      : body_(s.body_ids.at(0)),
        body_frame_(s.params.String("frame") == "body"),
        from_message_(s.params.String("sigma_from") == "message"),
        frame_(s.sensor_frame.value_or(kestrel::SensorFrame{})) {
    if (s.body_ids.size() != 1) s.params.Fail("frame", "velocity acts on one body (body: <name>)");
    if (auto sigma = kestrel::ConfiguredSigma(s.params, "sigma", "m/s")) W_ = kestrel::SqrtInformationFromSigma(*sigma);
    if (!body_frame_ && frame_.HasRotation())
      s.params.Fail("frame", "frame: world takes world-frame velocities; sensor_frame '" + frame_.name +
                                 "' has a rotation, which applies to body-frame ones (frame: body)");
  }

  void OnMeasurement(const kestrel::Measurement& m, kestrel::FactorContext& ctx) override {
    Eigen::Matrix3d W = W_;
    if (from_message_) {
      if (!m.covariance) {
        ctx.Skip(m, kestrel::kNoMessageCovariance);
        return;
      }
      W = kestrel::SqrtInformation(*m.covariance, 3, m.origin);
    }
    Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
    if (frame_.HasLeverArm()) {
      std::optional<Eigen::Vector3d> w = ctx.AngularRate(body_, m.stamp);
      if (!w) {
        ctx.Skip(m, "no angular rate at the stamp for the lever arm (outside the motion data)");
        return;
      }
      w_B = *w;
    }
    ctx.AddAt(m.stamp, {body_},
              std::make_unique<kestrel::velocity::VelocityResidual>(m.values.head<3>(), W, body_frame_, frame_, w_B),
              &m);
  }

 private:
  int body_;
  bool body_frame_;
  bool from_message_;
  kestrel::SensorFrame frame_;
  Eigen::Matrix3d W_ = Eigen::Matrix3d::Identity();
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "velocity";
  d.version = "1.1.0";
  d.role = kestrel::PluginRole::kFactor;
  d.summary = "velocity prior (visual or wheel odometry) in the body or world frame, per-axis sigmas or the message's covariance";
  d.accepted_types = {"velocity"};
  d.takes_sensor_frame = true;
  d.description = R"(Velocity prior, e.g. from visual or wheel odometry, whitened by per-axis `sigma`
or, with `sigma_from: message`, by each message's 3x3 covariance (nav_msgs/Odometry's twist
covariance; a message without one is skipped and counted):

- `frame: body`: `r = W (R_BS^T (R^T v_W + w_B x t_BS) - z)`, the velocity in the sensor's frame.
- `frame: world`: `r = W (v_W + R (w_B x t_BS) - z)`.

`R_BS`, `t_BS` come from the instance's `sensor_frame:` (identity and zero without one: the
measurement is of the body origin, in the body frame). With a lever arm, `w_B` is the body's
angular rate at the stamp from its motion model (the IMU's rate minus the gyro bias estimate
when the factor is made), held constant in the factor. Applied at the measurement's own time.)";
  d.schema.Vector("sigma", 3, "m/s", "standard deviation per axis of `frame`, or one for all").Broadcast().Min(0, false).Optional();
  d.schema.Enum("sigma_from", {"config", "message"},
                "config: `sigma`; message: each message's covariance (of the sensor frame's axes)")
      .Default("config");
  d.schema.Enum("frame", {"body", "world"}, "frame the measured velocity is expressed in").Default("body");
  d.make_factor = [](const kestrel::FactorSetup& s) { return std::make_unique<Velocity>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
