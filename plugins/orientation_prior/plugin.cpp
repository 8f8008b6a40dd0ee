// Plugin "orientation_prior": the attitude of a body from an orientation
// measurement (an IMU's own filter, a pose, attitude columns), in full or as
// roll and pitch only (yaw free, for IMUs whose yaw is not referenced).
#include <cmath>

#include "kestrel/plugin.hpp"
#include "kestrel/whitening.hpp"
#include "orientation_residual.hpp"

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

class OrientationPrior final : public kestrel::FactorPlugin {
 public:
  explicit OrientationPrior(const kestrel::FactorSetup& s)
      : body_(s.body_ids.at(0)),
        roll_pitch_(s.params.String("mode") == "roll_pitch"),
        from_message_(s.params.String("sigma_from") == "message"),
        pose_(s.topic_type == "pose"),
        frame_(s.sensor_frame.value_or(kestrel::SensorFrame{})) {
    if (s.body_ids.size() != 1) s.params.Fail("mode", "orientation_prior acts on one body (body: <name>)");
    if (auto configured = kestrel::ConfiguredSigma(s.params, "sigma_deg", "", kDegToRad)) {
      const Eigen::Vector3d& sigma = *configured;
      if (roll_pitch_ && !(sigma.x() == sigma.y() && sigma.y() == sigma.z()))
        s.params.Fail("sigma_deg", "mode roll_pitch takes one tilt sigma (the same for every axis)");
      W_ = roll_pitch_ ? Eigen::MatrixXd(Eigen::Matrix2d::Identity() / sigma.x())
                       : Eigen::MatrixXd(sigma.cwiseInverse().asDiagonal());
    }
  }

  void OnMeasurement(const kestrel::Measurement& m, kestrel::FactorContext& ctx) override {
    const int at = pose_ ? 3 : 0;
    const Eigen::Vector4d v = m.values.segment<4>(at);
    const double norm = v.norm();
    if (norm == 0.0) {
      ctx.Skip(m, "no orientation in the message (zero quaternion or covariance -1)");
      return;
    }
    if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-3)
      throw kestrel::DataError(m.origin + ": the orientation quaternion (x y z w) has norm " + std::to_string(norm) +
                               ", not 1");
    const Eigen::Quaterniond q_WS(v(3), v(0), v(1), v(2));
    const Eigen::Quaterniond q_WB = (q_WS.normalized() * frame_.q_BS.conjugate()).normalized();
    Eigen::MatrixXd W = W_;
    if (from_message_) {
      if (!m.covariance) {
        ctx.Skip(m, kestrel::kNoMessageCovariance);
        return;
      }
      const Eigen::MatrixXd& C = *m.covariance;
      // The rotation block, taken about the sensor's axes, turned to the body's.
      const Eigen::Matrix3d C_S = C.rows() == 6 ? Eigen::Matrix3d(C.bottomRightCorner(3, 3)) : Eigen::Matrix3d(C);
      const Eigen::Matrix3d R = frame_.R_BS();
      const Eigen::Matrix3d C_B = R * C_S * R.transpose();
      if (roll_pitch_) {
        kestrel::orientation_prior::OrientationResidual probe(q_WB, Eigen::Matrix2d::Identity(), true);
        const Eigen::Matrix<double, 3, 2>& B = probe.TiltBasis();
        W = kestrel::SqrtInformation(B.transpose() * C_B * B, 2, m.origin);
      } else {
        W = kestrel::SqrtInformation(C_B, 3, m.origin);
      }
    }
    ctx.AddAt(m.stamp, {body_}, std::make_unique<kestrel::orientation_prior::OrientationResidual>(q_WB, W, roll_pitch_),
              &m);
  }

 private:
  int body_;
  bool roll_pitch_, from_message_, pose_;
  kestrel::SensorFrame frame_;
  Eigen::MatrixXd W_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "orientation_prior";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kFactor;
  d.summary = "attitude of a body from an orientation measurement: full, or roll and pitch only (yaw free)";
  d.accepted_types = {"orientation", "pose"};
  d.takes_sensor_frame = true;
  d.description = R"(The measured attitude `R_WS` of the sensor frame (an IMU's own filter output,
sensor_msgs/Imu `orientation`; the attitude of a `pose`; quaternion columns) gives the body's,
`Z = R_WS R_BS^T` (`R_BS` from the instance's `sensor_frame:`, identity without one).

- `mode: full`: `r = W Log(Z^T R_WB)`, the rotation error about the body's axes.
- `mode: roll_pitch`: `r = W B^T (g x g_Z)` with `g = R_WB^T e_z`, `g_Z = Z^T e_z` the world's
  vertical seen in the body, and `B` two unit vectors orthogonal to `g_Z`: the tilt error
  only (2 rows), so a yaw that the sensor does not reference (no magnetometer, or one that a
  vehicle disturbs) is left free.

`W` is `1 / sigma_deg` (in radians; per body axis for `full`, one tilt sigma for `roll_pitch`)
or, with `sigma_from: message`, from each message's covariance (3x3; a pose's rotation block),
taken about the sensor's axes and turned to the body's; for `roll_pitch` its projection on
`B`. A message whose quaternion is zero (ROS: orientation covariance -1, "no orientation") is
skipped and counted; a quaternion whose norm is not 1 is an error naming the message.

The world frame of the measurement must be the pipeline's: an IMU's filter references yaw to
magnetic north and the vertical (ENU for ROS, REP 103); applied at the measurement's own time.)";
  d.schema.Enum("mode", {"full", "roll_pitch"}, "full attitude, or roll and pitch only (yaw free)").Default("full");
  d.schema.Vector("sigma_deg", 3, "deg", "standard deviation per body axis (full) or of the tilt (roll_pitch: one value)")
      .Broadcast()
      .Min(0, false)
      .Optional();
  d.schema.Enum("sigma_from", {"config", "message"}, "config: `sigma_deg`; message: each message's covariance")
      .Default("config");
  d.make_factor = [](const kestrel::FactorSetup& s) { return std::make_unique<OrientationPrior>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
