// Role "motion model": creates the factors between consecutive states of a
// body, and predicts the state at any time from the state before it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/factor_context.hpp"
#include "kestrel/measurement.hpp"
#include "kestrel/nav_state.hpp"
#include "kestrel/params.hpp"
#include "kestrel/sensor_frame.hpp"
#include "kestrel/variable.hpp"

namespace kestrel {

/// x_t = f(x_a): the state at time t predicted from the state at t_a.
class StatePredictor {
 public:
  virtual ~StatePredictor() = default;
  /// Fills x_t and, if J_t_a is not nullptr, the row-major 15 x 15 Jacobian
  /// d(tangent of x_t) / d(tangent of x_a). Returns false when it cannot
  /// predict at x_a. Never throws (called from inside the solver).
  virtual bool Predict(const NavState& x_a, NavState* x_t, double* J_t_a) const = 0;
};

struct MotionSetup {
  std::string body;    ///< the body whose motion this models
  int body_id = -1;
  std::string topic;   ///< e.g. the IMU topic
  std::string topic_type;
  Params params;
  /// `sensor_frame:` of the motion section resolved to the body's frame
  /// (e.g. the IMU's mounting); empty when the measurements are in the body frame.
  std::optional<SensorFrame> sensor_frame;
  /// Every variable declared under `variables:`; find one a parameter names
  /// with Variable() (e.g. an IMU's mounting rotation).
  std::vector<VariableInfo> variables;

  /// The variable that the string parameter `key` names, of `kind` and
  /// dimension `dim` (0: any); a ConfigError at the key otherwise.
  const VariableInfo& Variable(const std::string& key, VariableKind kind, int dim = 0) const {
    return FindVariable(params, key, variables, kind, dim);
  }
};

class MotionModel {
 public:
  virtual ~MotionModel() = default;

  /// Every measurement of the model's topic, in time order.
  virtual void OnMeasurement(const Measurement& measurement) = 0;

  /// Called when state `b` of the body is created right after state `a`
  /// (a.stamp < b.stamp). Every measurement with stamp < b.stamp has been
  /// delivered. Adds the factors between a and b with ctx.AddOn.
  virtual void OnNewState(const StateInfo& a, const StateInfo& b, FactorContext& ctx) = 0;

  /// A predictor from the state at t_a to time t (t_a <= t), linearised at
  /// `x_a_bar` (the current estimate of the state at t_a). Uses the
  /// measurements delivered so far. nullptr when there is no measurement at
  /// or before t_a (the engine itself skips times past the motion data's end).
  virtual std::unique_ptr<StatePredictor> Predictor(Time t_a, Time t,
                                                    const NavState& x_a_bar) const = 0;

  /// Called after a solve. Re-linearises what needs it at the new estimate and
  /// returns true when the problem should be solved again (e.g. IMU biases moved
  /// far from the preintegration point). Default: nothing to do.
  virtual bool Relinearize(const FactorContext& /*ctx*/) { return false; }

  /// The body's angular rate (rad/s, body frame) at time t as the model's
  /// data gives it, corrected with the state estimate `x` (e.g. the measured
  /// rate minus the gyro bias), for factors whose sensors sit away from the
  /// body origin (omega x r). Default: not known.
  virtual std::optional<Eigen::Vector3d> AngularRate(Time /*t*/, const NavState& /*x*/) const {
    return std::nullopt;
  }
};

}  // namespace kestrel
