// Numeric-vs-analytic Jacobian checks (kestrel/testing/jacobian_check.hpp).
//
// Central differences in NavState's tangent space: column d of the numeric
// Jacobian of f with respect to state k is
//   (f(x_k [+] h e_d) - f(x_k [+] -h e_d)) / (2 h),
// with [+] = NavState::Plus. For a predictor the output difference is taken in
// the output's tangent space too: (x_t(+) [-] x_t(x)) - (x_t(-) [-] x_t(x)),
// with [-] = NavState::Minus.
#include "kestrel/testing/jacobian_check.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>

#include "kestrel/so3.hpp"

namespace kestrel::testing {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// "dphi_x", "dp_y", ... for a tangent column.
std::string TangentName(int col) {
  static const char* const kBlocks[] = {"dphi", "dp", "dv", "dba", "dbg"};
  static const char kAxes[] = {'x', 'y', 'z'};
  if (col < 0 || col >= NavState::kTangentDim) return "?";
  return std::string(kBlocks[col / 3]) + "_" + kAxes[col % 3];
}

/// Comparison of one analytic Jacobian block with its numeric counterpart.
struct BlockError {
  double relative = 0.0;  ///< max |A - N| / max(1, max |N|); +inf when not finite
  double scale = 1.0;     ///< max(1, max |N|)
  int row = 0, col = 0;   ///< element with the largest |A - N|
};

BlockError Compare(const RowMatrix& analytic, const RowMatrix& numeric) {
  BlockError e;
  e.scale = std::max(1.0, numeric.size() ? numeric.cwiseAbs().maxCoeff() : 0.0);
  double worst = -1.0;
  for (Eigen::Index r = 0; r < analytic.rows(); ++r) {
    for (Eigen::Index c = 0; c < analytic.cols(); ++c) {
      double d = std::abs(analytic(r, c) - numeric(r, c));
      if (!std::isfinite(d)) d = std::numeric_limits<double>::infinity();
      if (d > worst) {
        worst = d;
        e.row = static_cast<int>(r);
        e.col = static_cast<int>(c);
      }
    }
  }
  e.relative = worst < 0 ? 0.0 : worst / e.scale;
  if (!std::isfinite(e.scale)) e.relative = std::numeric_limits<double>::infinity();
  return e;
}

std::string FormatMatrix(const RowMatrix& m) {
  std::ostringstream os;
  os << std::setprecision(4) << std::scientific;
  os << "        ";
  for (Eigen::Index c = 0; c < m.cols(); ++c)
    os << std::setw(12) << TangentName(static_cast<int>(c));
  os << '\n';
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    os << "  r" << std::setw(3) << std::left << r << std::right << "  ";
    for (Eigen::Index c = 0; c < m.cols(); ++c) os << std::setw(12) << m(r, c);
    os << '\n';
  }
  return os.str();
}

/// Appends one state's line (and, when failing, its matrices) to `os`.
void ReportBlock(std::ostringstream& os, const std::string& what, const BlockError& e,
                 const RowMatrix& analytic, const RowMatrix& numeric, double tolerance) {
  const bool ok = e.relative <= tolerance;
  os << "  " << what << ": max relative error " << std::setprecision(3) << std::scientific
     << e.relative << " at row " << e.row << ", col " << e.col << " (" << TangentName(e.col)
     << "): analytic " << std::setprecision(9) << analytic(e.row, e.col) << ", numeric "
     << numeric(e.row, e.col) << ", scale " << std::setprecision(3) << e.scale
     << (ok ? "" : "  <-- FAILS") << '\n';
  if (!ok) {
    os << "  analytic:\n" << FormatMatrix(analytic);
    os << "  numeric:\n" << FormatMatrix(numeric);
    os << "  analytic - numeric:\n" << FormatMatrix(analytic - numeric);
  }
}

NavState::Tangent Unit(int d, double h) {
  NavState::Tangent t = NavState::Tangent::Zero();
  t(d) = h;
  return t;
}

/// Uniform in [lo, hi) from the raw 32-bit output of mt19937 (std's
/// distributions are implementation-defined, this is the same everywhere).
double Uniform(std::mt19937& gen, double lo, double hi) {
  const double u = static_cast<double>(gen()) / 4294967296.0;
  return lo + (hi - lo) * u;
}

}  // namespace

namespace {

/// The residual at states and variables (values as ambient arrays), with the
/// Jacobians wanted: the VariableResidual's Evaluate when there are variables.
bool EvaluateAt(const StateResidual& residual, const std::vector<const NavState*>& states,
                const std::vector<std::vector<double>>& variables, double* r, double* const* J_states,
                double* const* J_variables) {
  if (variables.empty()) return residual.Evaluate(states.data(), r, J_states);
  std::vector<const double*> v;
  for (const auto& x : variables) v.push_back(x.data());
  return static_cast<const VariableResidual&>(residual).Evaluate(states.data(), v.data(), r, J_states, J_variables);
}

/// variable [+] h e_d: a vector's component d, or a rotation's right perturbation.
std::vector<double> PlusVariable(const TestVariable& v, int d, double h) {
  std::vector<double> out = v.value;
  if (v.kind == VariableKind::kRotation) {
    const Eigen::Quaterniond q(v.value[3], v.value[0], v.value[1], v.value[2]);
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
    delta(d) = h;
    const Eigen::Quaterniond p = q * so3::ExpQ(delta);
    out = {p.x(), p.y(), p.z(), p.w()};
  } else {
    out[static_cast<std::size_t>(d)] += h;
  }
  return out;
}

JacobianCheck Check(const StateResidual& residual, const std::vector<NavState>& states,
                    const std::vector<TestVariable>& variables, double tolerance, double step) {
  JacobianCheck out;
  std::ostringstream os;
  const int n = residual.NumStates();
  const int m = residual.Dimension();
  const int nv = static_cast<int>(variables.size());
  constexpr int kD = NavState::kTangentDim;
  if (static_cast<int>(states.size()) != n) {
    out.max_relative_error = std::numeric_limits<double>::infinity();
    out.report = "CheckJacobians: the residual takes " + std::to_string(n) + " states, " +
                 std::to_string(states.size()) + " were given";
    return out;
  }
  if (nv != static_cast<int>(residual.VariableIds().size()) ||
      (nv > 0 && !dynamic_cast<const VariableResidual*>(&residual))) {
    out.max_relative_error = std::numeric_limits<double>::infinity();
    out.report = "CheckJacobians: the residual takes " + std::to_string(residual.VariableIds().size()) +
                 " variables (a VariableResidual's), " + std::to_string(nv) + " were given";
    return out;
  }
  std::vector<std::vector<double>> values;
  std::vector<int> dims;
  for (const auto& v : variables) {
    values.push_back(v.value);
    dims.push_back(v.kind == VariableKind::kRotation ? 3 : static_cast<int>(v.value.size()));
  }

  std::vector<const NavState*> ptrs(n);
  for (int k = 0; k < n; ++k) ptrs[k] = &states[k];

  Eigen::VectorXd r0(m);
  std::vector<RowMatrix> analytic(n, RowMatrix::Constant(m, kD, std::nan("")));
  std::vector<double*> jac(n);
  for (int k = 0; k < n; ++k) jac[k] = analytic[k].data();
  std::vector<RowMatrix> analytic_v;
  std::vector<double*> jac_v;
  for (int k = 0; k < nv; ++k) analytic_v.push_back(RowMatrix::Constant(m, dims[k], std::nan("")));
  for (int k = 0; k < nv; ++k) jac_v.push_back(analytic_v[k].data());
  if (!EvaluateAt(residual, ptrs, values, r0.data(), jac.data(), jac_v.data())) {
    out.max_relative_error = std::numeric_limits<double>::infinity();
    out.report = "CheckJacobians: Evaluate returned false at the given states";
    return out;
  }
  // The residual alone (no Jacobians) must agree with the one computed with them.
  Eigen::VectorXd r_plain(m);
  const bool plain_ok = EvaluateAt(residual, ptrs, values, r_plain.data(), nullptr, nullptr);

  os << "CheckJacobians (" << m << " residuals, " << n << " states, " << nv << " variables, step " << step
     << ", tolerance " << tolerance << ")\n";
  bool ok = true;
  const double r_scale = std::max(1.0, r0.cwiseAbs().maxCoeff());
  if (!plain_ok || !((r_plain - r0).cwiseAbs().maxCoeff() <= 1e-9 * r_scale)) {
    ok = false;
    os << "  Evaluate without Jacobians "
       << (plain_ok ? "gives a different residual" : "returned false") << "  <-- FAILS\n";
  }

  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    RowMatrix numeric(m, kD);
    std::vector<NavState> perturbed = states;
    std::vector<const NavState*> pp(n);
    for (int q = 0; q < n; ++q) pp[q] = &perturbed[q];
    bool eval_ok = true;
    for (int d = 0; d < kD; ++d) {
      Eigen::VectorXd rp(m), rm(m);
      perturbed[k] = states[k].Plus(Unit(d, step));
      eval_ok = EvaluateAt(residual, pp, values, rp.data(), nullptr, nullptr) && eval_ok;
      perturbed[k] = states[k].Plus(Unit(d, -step));
      eval_ok = EvaluateAt(residual, pp, values, rm.data(), nullptr, nullptr) && eval_ok;
      numeric.col(d) = (rp - rm) / (2.0 * step);
    }
    perturbed[k] = states[k];
    BlockError e = Compare(analytic[k], numeric);
    if (!eval_ok) {
      os << "  state " << k << ": Evaluate returned false at a perturbed state  <-- FAILS\n";
      e.relative = std::numeric_limits<double>::infinity();
    }
    ReportBlock(os, "state " + std::to_string(k), e, analytic[k], numeric, tolerance);
    if (!(e.relative <= worst)) worst = e.relative;
  }
  for (int k = 0; k < nv; ++k) {
    RowMatrix numeric(m, dims[k]);
    std::vector<std::vector<double>> perturbed = values;
    bool eval_ok = true;
    for (int d = 0; d < dims[k]; ++d) {
      Eigen::VectorXd rp(m), rm(m);
      perturbed[k] = PlusVariable(variables[k], d, step);
      eval_ok = EvaluateAt(residual, ptrs, perturbed, rp.data(), nullptr, nullptr) && eval_ok;
      perturbed[k] = PlusVariable(variables[k], d, -step);
      eval_ok = EvaluateAt(residual, ptrs, perturbed, rm.data(), nullptr, nullptr) && eval_ok;
      numeric.col(d) = (rp - rm) / (2.0 * step);
    }
    BlockError e = Compare(analytic_v[k], numeric);
    if (!eval_ok) {
      os << "  variable " << k << ": Evaluate returned false at a perturbed value  <-- FAILS\n";
      e.relative = std::numeric_limits<double>::infinity();
    }
    ReportBlock(os, "variable " + std::to_string(k), e, analytic_v[k], numeric, tolerance);
    if (!(e.relative <= worst)) worst = e.relative;
  }
  out.max_relative_error = worst;
  out.ok = ok && worst <= tolerance;
  os << (out.ok ? "  ok" : "  NOT ok") << '\n';
  out.report = os.str();
  return out;
}

}  // namespace

JacobianCheck CheckJacobians(const StateResidual& residual, const std::vector<NavState>& states,
                             double tolerance, double step) {
  return Check(residual, states, {}, tolerance, step);
}

JacobianCheck CheckJacobians(const VariableResidual& residual, const std::vector<NavState>& states,
                             const std::vector<TestVariable>& variables, double tolerance, double step) {
  return Check(residual, states, variables, tolerance, step);
}

JacobianCheck CheckPredictorJacobian(const StatePredictor& predictor, const NavState& x_a,
                                     double tolerance, double step) {
  JacobianCheck out;
  std::ostringstream os;
  constexpr int kD = NavState::kTangentDim;
  NavState x_t;
  RowMatrix analytic = RowMatrix::Constant(kD, kD, std::nan(""));
  if (!predictor.Predict(x_a, &x_t, analytic.data())) {
    out.max_relative_error = std::numeric_limits<double>::infinity();
    out.report = "CheckPredictorJacobian: Predict returned false at x_a";
    return out;
  }
  os << "CheckPredictorJacobian (step " << step << ", tolerance " << tolerance << ")\n";
  bool ok = true;
  NavState x_plain;
  if (!predictor.Predict(x_a, &x_plain, nullptr) ||
      !(x_plain.Minus(x_t).cwiseAbs().maxCoeff() <= 1e-9)) {
    ok = false;
    os << "  Predict without the Jacobian gives a different state  <-- FAILS\n";
  }
  RowMatrix numeric(kD, kD);
  bool eval_ok = true;
  for (int d = 0; d < kD; ++d) {
    NavState xp, xm;
    eval_ok = predictor.Predict(x_a.Plus(Unit(d, step)), &xp, nullptr) && eval_ok;
    eval_ok = predictor.Predict(x_a.Plus(Unit(d, -step)), &xm, nullptr) && eval_ok;
    numeric.col(d) = (xp.Minus(x_t) - xm.Minus(x_t)) / (2.0 * step);
  }
  BlockError e = Compare(analytic, numeric);
  if (!eval_ok) {
    os << "  Predict returned false at a perturbed x_a  <-- FAILS\n";
    e.relative = std::numeric_limits<double>::infinity();
  }
  ReportBlock(os, "d x_t / d x_a (rows: tangent of x_t)", e, analytic, numeric, tolerance);
  out.max_relative_error = e.relative;
  out.ok = ok && e.relative <= tolerance;
  os << (out.ok ? "  ok" : "  NOT ok") << '\n';
  out.report = os.str();
  return out;
}

NavState RandomState(unsigned seed) {
  std::mt19937 gen(seed);
  NavState x;
  const double roll = Uniform(gen, -1.0, 1.0);
  const double pitch = Uniform(gen, -1.0, 1.0);
  const double yaw = Uniform(gen, -1.0, 1.0);
  x.q_WB = Eigen::Quaterniond(so3::FromRollPitchYaw(roll, pitch, yaw)).normalized();
  for (int i = 0; i < 3; ++i) x.p_W(i) = Uniform(gen, -3.0, 3.0);
  // Velocity: a direction uniform on the sphere (uniform z and azimuth),
  // magnitude 1..2 m/s.
  const double z = Uniform(gen, -1.0, 1.0);
  const double az = Uniform(gen, -M_PI, M_PI);
  const double speed = Uniform(gen, 1.0, 2.0);
  const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
  x.v_W = speed * Eigen::Vector3d(s * std::cos(az), s * std::sin(az), z);
  for (int i = 0; i < 3; ++i) x.ba(i) = Uniform(gen, -0.1, 0.1);
  for (int i = 0; i < 3; ++i) x.bg(i) = Uniform(gen, -0.01, 0.01);
  return x;
}

}  // namespace kestrel::testing
