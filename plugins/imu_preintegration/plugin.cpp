// Registration of the "imu_preintegration" motion model (see imu_motion_model.hpp).
//
// Pipeline example:
//   motion:
//     uav:
//       plugin: imu_preintegration
//       topic: /uav/imu
//       noise: { accel: 0.02, gyro: 0.002, accel_bias_rw: 1.0e-4, gyro_bias_rw: 1.0e-5 }
//       gravity: [0, 0, -9.81]
//       relinearize: { accel_bias: 0.1, gyro_bias: 0.01 }
#include "kestrel/plugin.hpp"

#include <memory>

#include "imu_motion_model.hpp"

namespace {

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "imu_preintegration";
  d.version = "1.1.0";
  d.role = kestrel::PluginRole::kMotionModel;
  d.summary = "preintegrated IMU factors (Forster et al. 2017) and bias random walk between states";
  d.description = R"(The body's motion model. Between consecutive states i and j it adds

- an IMU preintegration factor (Forster, Carlone, Dellaert, Scaramuzza, "On-Manifold
  Preintegration for Real-Time Visual-Inertial Odometry", T-RO 2017): residual
  `[r_R, r_v, r_p]` of docs/math.md, whitened by the preintegrated covariance propagated from
  `noise.accel` and `noise.gyro`, with first-order bias correction;
- a bias random-walk factor `(b_j - b_i) / (sigma_b * sqrt(dt_ij))`.

Measurements are type `imu`: specific force (m/s^2) and angular rate (rad/s) in the body
frame, or in the frame the motion section names with `sensor_frame:` (the IMU's mounting,
declared under `frames:`). With a sensor frame, each sample is taken to the body origin before
preintegration: `w_B = R_BS w_S`, `f_B = R_BS f_S - w_B x (w_B x t_BS)` (the lever arm's
centripetal term; its angular-acceleration term `dw/dt x t_BS` is neglected, an error of
|dw/dt| |t_BS|). The biases are then estimated in the body frame. Each sample is held from its stamp to the next (zero-order hold); samples that
straddle a state or measurement time are split. The same preintegration predicts the state
at any measurement's own time (exact-time association), with its Jacobian.

**Mounting rotation.** `mounting: <variable>` names a `variables:` entry of type rotation: the
IMU's small unknown rotation `R_BS` in the body frame (after `sensor_frame:`, whose rotation is
then the nominal mounting that `R_BS` corrects), for an IMU not aligned with the frame of the
other sensors. The factors see the IMU's attitude `R_WB R_BS`; the mounting turns about the
body origin, and the biases stay in the IMU's frame. It is observable only through a sensor
that sees the body's own attitude: an orientation prior, lever arms, or body-frame velocities
(docs/math.md, "Variables beyond the states"). Exact-time predictions use the estimate held at the last re-linearisation;
when it moves more than 1 mrad, they are made again and the problem is solved again.

After a solve, intervals whose bias estimate moved more than `relinearize.accel_bias` or
`relinearize.gyro_bias` from the preintegration point are re-preintegrated and the problem
is solved again (`estimator.relinearize_rounds`).

Noise densities are continuous-time: a sample of period dt has covariance `sigma^2 / dt`.
Bias random walks are per sqrt(s).

Plausibility (a health warning, `plausibility`, after the first 2 s of data): a mean specific
force of about 1 (logged in g?) or outside [0.5 g, 1.5 g]; rates past 35 rad/s (2000 deg/s)
or a mean rate above 5 rad/s (logged in deg/s?). Data in g or deg/s read as SI gives a wrong
solution with no error; declare the units (csv source: `units:`). Small rates of a still IMU
in deg/s are not caught: from the IMU alone they look like a steady yaw turn.)";
  d.accepted_types = {"imu"};
  d.takes_sensor_frame = true;

  kestrel::ParamSchema noise;
  noise.Double("accel", "m/s^2/sqrt(Hz)", "accelerometer white-noise density sigma_a")
      .Default(0.02)
      .Min(0, false);
  noise.Double("gyro", "rad/s/sqrt(Hz)", "gyroscope white-noise density sigma_g")
      .Default(0.002)
      .Min(0, false);
  noise
      .Double("accel_bias_rw", "m/s^3/sqrt(Hz)",
              "accelerometer bias random walk sigma_ba: ba_j - ba_i ~ N(0, sigma_ba^2 dt)")
      .Default(1e-4)
      .Min(0, false);
  noise
      .Double("gyro_bias_rw", "rad/s^2/sqrt(Hz)",
              "gyroscope bias random walk sigma_bg: bg_j - bg_i ~ N(0, sigma_bg^2 dt)")
      .Default(1e-5)
      .Min(0, false);
  d.schema.Struct("noise", noise, "continuous-time IMU noise densities");

  d.schema.Vector("gravity", 3, "m/s^2", "gravity vector g_W in the world frame")
      .Default(std::vector<double>{0.0, 0.0, -9.81});

  kestrel::ParamSchema relin;
  relin
      .Double("accel_bias", "m/s^2",
              "re-preintegrate an interval when its start state's accelerometer bias "
              "estimate moves further than this from the linearisation point")
      .Default(0.1)
      .Min(0, false);
  relin
      .Double("gyro_bias", "rad/s",
              "re-preintegrate an interval when its start state's gyroscope bias "
              "estimate moves further than this from the linearisation point")
      .Default(0.01)
      .Min(0, false);
  d.schema.Struct("relinearize", relin,
                  "bias change thresholds (Euclidean norm) that trigger re-preintegration");

  d.schema
      .String("mounting",
              "a rotation variable (variables:): the IMU's unknown mounting rotation R_BS in the body frame, "
              "estimated with the trajectory")
      .Optional();

  d.make_motion = [](const kestrel::MotionSetup& setup) -> std::unique_ptr<kestrel::MotionModel> {
    return std::make_unique<kestrel::imu::ImuMotionModel>(setup);
  };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
