// The IMU's mounting rotation as a variable (issue 11): an IMU whose axes are
// turned by a small unknown rotation R_BS from the body frame that the other
// sensors use (docs/math.md, "Variables beyond the states").
//
// The samples reach the preintegration in the IMU's frame S (after any
// sensor_frame:, whose rotation is the nominal mounting; R_BS corrects it).
// The factors see the body state x = (R_WB, p, v, ba, bg) as the IMU state
//   x_S = (R_WB R_BS, p, v, ba, bg),
// i.e. the IMU's attitude; positions and velocities are the body origin's (the
// mounting rotates about it) and the biases stay in the IMU's frame, where
// they are constant. With the right perturbations R_WB Exp(d) and R_BS Exp(e):
//   d phi_S / d phi = R_BS^T,   d phi_S / d e = I.
#pragma once

#include <Eigen/Geometry>
#include <memory>

#include "imu_factor.hpp"
#include "kestrel/motion_model.hpp"
#include "kestrel/variable.hpp"
#include "preintegration.hpp"

namespace kestrel::imu {

/// The body state seen from an IMU mounted at q_BS (see above).
NavState ToImuFrame(const NavState& x, const Eigen::Quaterniond& q_BS);
/// The inverse: the body state whose IMU state is x_S.
NavState FromImuFrame(const NavState& x_S, const Eigen::Quaterniond& q_BS);

/// ImuFactor on (x_i, x_j) and the mounting variable R_BS (a rotation
/// variable): the ImuFactor residual at (ToImuFrame(x_i), ToImuFrame(x_j)),
/// whitened the same way. Jacobians: the ImuFactor's with their attitude
/// columns times R_BS^T; d r / d e = the sum of the two attitude columns.
class MountedImuFactor final : public VariableResidual {
 public:
  MountedImuFactor(std::shared_ptr<const Preintegration> pim, int mounting_variable)
      : VariableResidual({mounting_variable}), factor_(std::move(pim)) {}
  int Dimension() const override { return 9; }
  int NumStates() const override { return 2; }
  bool Evaluate(const NavState* const* states, const double* const* variables, double* residual,
                double* const* jacobians, double* const* variable_jacobians) const override;

 private:
  ImuFactor factor_;
};

/// Predicts the body state over a fixed preintegration of an IMU mounted at
/// q_BS (held at the estimate it was made with): the prediction of
/// ToImuFrame(x_a), taken back to the body. J_t_a = T^-1 J_S T, with T the
/// identity but R_BS^T on the attitude block.
class MountedPredictor final : public StatePredictor {
 public:
  MountedPredictor(Preintegration pim, const Eigen::Quaterniond& q_BS) : pim_(std::move(pim)), q_BS_(q_BS) {}
  bool Predict(const NavState& x_a, NavState* x_t, double* J_t_a) const override;

 private:
  Preintegration pim_;
  Eigen::Quaterniond q_BS_;
};

}  // namespace kestrel::imu
