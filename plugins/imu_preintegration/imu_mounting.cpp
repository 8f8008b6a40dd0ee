#include "imu_mounting.hpp"

namespace kestrel::imu {

NavState ToImuFrame(const NavState& x, const Eigen::Quaterniond& q_BS) {
  NavState s = x;
  s.q_WB = (x.q_WB * q_BS).normalized();
  return s;
}

NavState FromImuFrame(const NavState& x_S, const Eigen::Quaterniond& q_BS) {
  NavState x = x_S;
  x.q_WB = (x_S.q_WB * q_BS.conjugate()).normalized();
  return x;
}

bool MountedImuFactor::Evaluate(const NavState* const* states, const double* const* variables, double* residual,
                                double* const* jacobians, double* const* variable_jacobians) const {
  const Eigen::Quaterniond q_BS(variables[0][3], variables[0][0], variables[0][1], variables[0][2]);
  const NavState s_i = ToImuFrame(*states[0], q_BS), s_j = ToImuFrame(*states[1], q_BS);
  const NavState* s[2] = {&s_i, &s_j};
  const bool want_e = variable_jacobians && variable_jacobians[0];
  const bool want[2] = {want_e || (jacobians && jacobians[0]), want_e || (jacobians && jacobians[1])};
  if (!want[0] && !want[1]) return factor_.Evaluate(s, residual, nullptr);

  using Jacobian9 = Eigen::Matrix<double, 9, 15, Eigen::RowMajor>;
  Jacobian9 J_S[2];
  double* jac[2] = {J_S[0].data(), J_S[1].data()};
  if (!factor_.Evaluate(s, residual, jac)) return false;
  const Eigen::Matrix3d R_SB = q_BS.toRotationMatrix().transpose();
  for (int k = 0; k < 2; ++k) {
    if (!jacobians || !jacobians[k]) continue;
    Eigen::Map<Jacobian9> J(jacobians[k]);
    J = J_S[k];
    J.middleCols<3>(NavState::kPhi) = J_S[k].middleCols<3>(NavState::kPhi) * R_SB;
  }
  if (want_e) {
    Eigen::Map<Eigen::Matrix<double, 9, 3, Eigen::RowMajor>> J(variable_jacobians[0]);
    J = J_S[0].middleCols<3>(NavState::kPhi) + J_S[1].middleCols<3>(NavState::kPhi);
  }
  return true;
}

bool MountedPredictor::Predict(const NavState& x_a, NavState* x_t, double* J_t_a) const {
  NavState s_t;
  if (!pim_.Predict(ToImuFrame(x_a, q_BS_), &s_t, J_t_a)) return false;
  *x_t = FromImuFrame(s_t, q_BS_);
  if (J_t_a) {
    // d phi_t = R_BS d phi_S,t and d phi_S,a = R_BS^T d phi_a.
    Eigen::Map<NavState::Jacobian> J(J_t_a);
    const Eigen::Matrix3d R_BS = q_BS_.toRotationMatrix();
    J.middleRows<3>(NavState::kPhi) = (R_BS * J.middleRows<3>(NavState::kPhi)).eval();
    J.middleCols<3>(NavState::kPhi) = (J.middleCols<3>(NavState::kPhi) * R_BS.transpose()).eval();
  }
  return true;
}

}  // namespace kestrel::imu
