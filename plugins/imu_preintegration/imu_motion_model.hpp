// Motion model "imu_preintegration": connects consecutive states of a body with
// a preintegrated IMU factor and a bias random-walk factor, and predicts states
// at measurement times from the IMU samples.
//
// Input: measurements of type "imu", values (ax ay az wx wy wz): specific force
// in m/s^2 and angular rate in rad/s, body (= IMU) frame, stamps in ns
// (kestrel::Time), strictly increasing.
//
// Sample timing: zero-order hold. Sample k (stamp t_k) is held over
// [t_k, t_{k+1}); the newest sample is held until whatever time is asked for.
// An interval [t_a, t_b] starts with the last sample whose stamp is <= t_a;
// samples straddling t_a or t_b are split (IntegrateSamples).
//
// Pipeline parameters (schema in plugin.cpp; units as there):
//   noise:       { accel: 0.02 m/s^2/sqrt(Hz), gyro: 0.002 rad/s/sqrt(Hz),
//                  accel_bias_rw: 1e-4 m/s^3/sqrt(Hz), gyro_bias_rw: 1e-5 rad/s^2/sqrt(Hz) }
//   gravity:     [0, 0, -9.81] m/s^2, world frame
//   relinearize: { accel_bias: 0.1 m/s^2, gyro_bias: 0.01 rad/s }
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/motion_model.hpp"
#include "kestrel/params.hpp"
#include "imu_plausibility.hpp"
#include "preintegration.hpp"

namespace kestrel::imu {

/// Everything the motion model is configured with.
struct ImuMotionOptions {
  ImuNoise noise;
  /// Re-preintegrate an interval when |ba_estimate(a) - ba_bar| exceeds this, m/s^2.
  double relinearize_accel_bias = 0.1;
  /// Re-preintegrate an interval when |bg_estimate(a) - bg_bar| exceeds this, rad/s.
  double relinearize_gyro_bias = 0.01;
  std::string body;   ///< for messages
  std::string topic;  ///< for messages
  /// The IMU's mounting in the body frame (the motion section's sensor_frame):
  /// each sample is expressed at the body origin before preintegration,
  /// w_B = R_BS w_S and f_B = R_BS f_S - w_B x (w_B x t_BS) (docs/math.md 9.2).
  std::optional<SensorFrame> sensor_frame;
  /// The id of the rotation variable R_BS that corrects the IMU's mounting
  /// (`mounting:`, imu_mounting.hpp), or -1: the IMU frame is the body frame
  /// (after sensor_frame).
  int mounting = -1;
  /// Solve again (Relinearize) when the mounting estimate moved further than
  /// this from the one the predictions were made with, rad.
  double relinearize_mounting = 1e-3;
};

/// Reads the validated plugin parameters (see the header comment). Parameters
/// that are absent take the schema defaults. Throws ConfigError naming the key
/// when a value is out of range.
ImuMotionOptions OptionsFromParams(const Params& params);

/// A StatePredictor over a fixed preintegration (Preintegration::Predict).
/// Owns its copy: later samples or re-preintegrations do not affect it.
class PreintegrationPredictor final : public StatePredictor {
 public:
  explicit PreintegrationPredictor(Preintegration pim) : pim_(std::move(pim)) {}
  bool Predict(const NavState& x_a, NavState* x_t, double* J_t_a) const override {
    return pim_.Predict(x_a, x_t, J_t_a);
  }
  const Preintegration& preintegration() const { return pim_; }

 private:
  Preintegration pim_;
};

class ImuMotionModel final : public MotionModel {
 public:
  explicit ImuMotionModel(const MotionSetup& setup);
  explicit ImuMotionModel(ImuMotionOptions options);

  /// Buffers one sample. Throws DataError naming measurement.origin when the
  /// type is not "imu", there are not 6 values, a value is not finite, or the
  /// stamp is not after the previous sample's.
  void OnMeasurement(const Measurement& measurement) override;

  /// Preintegrates [a.stamp, b.stamp] at the biases of ctx.Estimate(a.ref) and
  /// adds, on (a.ref, b.ref), an ImuFactor and a BiasRandomWalkFactor over
  /// dt = b.stamp - a.stamp. When no sample is at or before a.stamp (the IMU
  /// starts after the first state), the first sample is held back to a.stamp.
  /// Throws DataError when there is no IMU sample before b.stamp at all, and
  /// kestrel::Error when b.stamp <= a.stamp (engine misuse).
  void OnNewState(const StateInfo& a, const StateInfo& b, FactorContext& ctx) override;

  /// A PreintegrationPredictor over [t_a, t] at the biases of x_a_bar; nullptr
  /// when t < t_a or no sample is at or before t_a.
  std::unique_ptr<StatePredictor> Predictor(Time t_a, Time t,
                                            const NavState& x_a_bar) const override;

  /// For every interval whose factor is still alive: when the estimated biases
  /// of its start state moved further than the thresholds (Euclidean norms)
  /// from its linearisation point, re-preintegrates it in place at the
  /// estimate. Returns true when any interval was re-preintegrated.
  bool Relinearize(const FactorContext& ctx) override;

  /// The held sample's angular rate at t minus x's gyro bias, turned into the
  /// body frame by the mounting estimate; empty before the first sample or
  /// past the newest.
  std::optional<Eigen::Vector3d> AngularRate(Time t, const NavState& x) const override;

  const ImuMotionOptions& options() const { return options_; }
  /// The buffered samples (older ones are dropped once no live factor or
  /// prediction can need them).
  const std::vector<ImuSample>& samples() const { return samples_; }
  /// How many intervals Relinearize has re-preintegrated so far.
  int num_repreintegrations() const { return num_repreintegrations_; }
  /// The mounting estimate R_BS that predictions and AngularRate use
  /// (identity without `mounting:`).
  const Eigen::Quaterniond& mounting_estimate() const { return q_BS_; }

 private:
  struct Interval {
    StateRef a, b;
    Time t_a = 0, t_b = 0;
    std::shared_ptr<Preintegration> pim;  ///< shared with the interval's ImuFactor
  };
  /// Forgets intervals whose factor the engine destroyed and the samples only
  /// they needed.
  void Prune();
  /// Reads the mounting variable's estimate from ctx and holds it for the
  /// predictions when it is the first read or moved further than `threshold`
  /// (rad) from the one held; returns whether it did (false without `mounting:`).
  bool UpdateMounting(const FactorContext& ctx, double threshold);

  ImuMotionOptions options_;
  ImuPlausibility plausibility_;  ///< the first seconds of data, reported once
  bool plausibility_reported_ = false;
  std::vector<ImuSample> samples_;
  std::deque<Interval> intervals_;
  std::size_t scanned_size_ = 64;  ///< intervals_ after the last full look (Prune)
  Time newest_state_stamp_ = 0;
  bool have_state_ = false;
  int num_repreintegrations_ = 0;
  Eigen::Quaterniond q_BS_ = Eigen::Quaterniond::Identity();  ///< the predictions' mounting
  bool mounting_read_ = false;
};

}  // namespace kestrel::imu
