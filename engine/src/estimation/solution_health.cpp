#include "estimation/solution_health.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "estimation/session.hpp"
#include "pipeline/pipeline.hpp"

namespace kestrel {

ParamSchema HealthSchema() {
  ParamSchema s;
  s.Double("max_speed", "m/s", "a state faster than this is diverged").Default(100.0).Min(0, false);
  s.Double("max_position", "m", "a state farther than this from the world origin is diverged").Default(1.0e6).Min(0, false);
  s.Double("max_accel_bias", "m/s^2", "an accelerometer bias larger than this (any axis) is diverged").Default(20.0).Min(0, false);
  s.Double("max_gyro_bias", "rad/s", "a gyroscope bias larger than this (any axis) is diverged").Default(2.0).Min(0, false);
  s.Double("bias_sigmas", "", "warn when a bias exceeds this many sigmas of its body's first-state prior").Default(5.0).Min(0, false);
  s.Vector("chi2_per_dof", 2, "", "warn when a factor instance's chi2/dof at the solution lies outside [low, high] "
           "(motion models and priors: above high only)")
      .Default({0.05, 10.0});
  s.Int("min_dof", "", "instances with fewer residual dimensions are not checked for chi2/dof").Default(10).Min(1);
  s.Double("chi2_per_redundancy", "", "warn when the solution's total chi2 over its redundancy (residual dimensions "
           "minus estimated parameters) exceeds this: a wrong minimum, or noise models far too optimistic")
      .Default(3.0).Min(0, false);
  s.Double("budget_fraction", "", "warn when more than this fraction of budgeted (fixed-lag) updates end without convergence")
      .Default(0.5).Min(0).Max(1);
  return s;
}

SolutionHealth::SolutionHealth(const Params& l, const std::vector<BodyConfig>& bodies)
    : max_speed_(l.Double("max_speed")),
      max_position_(l.Double("max_position")),
      max_accel_bias_(l.Double("max_accel_bias")),
      max_gyro_bias_(l.Double("max_gyro_bias")),
      bias_sigmas_(l.Double("bias_sigmas")),
      chi2_low_(l.Vector("chi2_per_dof")[0]),
      chi2_high_(l.Vector("chi2_per_dof")[1]),
      min_dof_(l.Int("min_dof")),
      budget_fraction_(l.Double("budget_fraction")),
      max_chi2_per_redundancy_(l.Double("chi2_per_redundancy")) {
  for (const auto& b : bodies) {
    ba_sigma_.push_back(b.prior.Vector3("accel_bias"));
    bg_sigma_.push_back(b.prior.Vector3("gyro_bias"));
  }
}

void SolutionHealth::Add(HealthFinding::Level level, const std::string& check, const std::string& subject,
                         const std::string& message) {
  auto key = std::make_pair(check, subject);
  auto it = index_.find(key);
  if (it != index_.end()) {
    HealthFinding& f = findings_[it->second];
    ++f.count;
    if (level > f.level) f.level = level;
    return;
  }
  index_[key] = findings_.size();
  findings_.push_back({level, check, subject, message, 1});
}

void SolutionHealth::CheckSolve(const std::string& stage, const SolveReport& r, bool budgeted) {
  if (r.empty) return;
  std::ostringstream os;
  if (!std::isfinite(r.final_cost) || !std::isfinite(r.initial_cost)) {
    os << stage << ": the cost is not finite (initial " << r.initial_cost << ", final " << r.final_cost << ")";
    Add(HealthFinding::kDiverged, "non_finite_cost", budgeted ? "updates" : stage, os.str());
    return;
  }
  if (!r.usable) {
    os << stage << ": the solver failed (" << r.termination << "): " << r.message;
    Add(HealthFinding::kDiverged, "termination", budgeted ? "updates" : stage, os.str());
    return;
  }
  if (budgeted) {
    ++budgeted_solves_;
    if (r.termination == "NO_CONVERGENCE") ++budget_hits_;
  } else if (r.termination == "NO_CONVERGENCE") {
    os << stage << ": the solver stopped at its iteration or time limit before converging (" << r.iterations
       << " iterations): " << r.message;
    Add(HealthFinding::kWarning, "termination", stage, os.str());
  }
  if (r.final_cost > r.initial_cost * (1 + 1e-9) + 1e-12) {
    std::ostringstream g;
    g << stage << ": the cost grew from " << r.initial_cost << " to " << r.final_cost;
    Add(HealthFinding::kWarning, "cost_growth", budgeted ? "updates" : stage, g.str());
  }
}

void SolutionHealth::CheckState(const Graph& g, int body, int index) {
  const auto& st = g.States(body)[index];
  const NavState x = g.Get(st.ref);
  const std::string& name = g.body(body).name;
  const bool position_only = g.body(body).position_only;
  auto where = [&] {
    std::ostringstream os;
    os << "state of " << name << " at " << FormatSeconds(st.stamp) << " s";
    return os.str();
  };
  const bool finite = x.p_W.allFinite() && x.v_W.allFinite() && x.ba.allFinite() && x.bg.allFinite() &&
                      x.q_WB.coeffs().allFinite();
  if (!finite) {
    Add(HealthFinding::kDiverged, "non_finite_state", name, where() + ": not finite");
    return;
  }
  std::ostringstream os;
  if (x.p_W.norm() > max_position_) {
    os << where() << ": position " << x.p_W.norm() << " m from the origin (limit estimator.health.max_position = "
       << max_position_ << " m)";
    Add(HealthFinding::kDiverged, "position", name, os.str());
    return;
  }
  if (position_only) return;
  if (x.v_W.norm() > max_speed_) {
    os << where() << ": speed " << x.v_W.norm() << " m/s (limit estimator.health.max_speed = " << max_speed_ << " m/s)";
    Add(HealthFinding::kDiverged, "speed", name, os.str());
    return;
  }
  if (x.ba.cwiseAbs().maxCoeff() > max_accel_bias_ || x.bg.cwiseAbs().maxCoeff() > max_gyro_bias_) {
    os << where() << ": IMU biases (" << x.ba.transpose() << ") m/s^2, (" << x.bg.transpose()
       << ") rad/s past estimator.health.max_accel_bias = " << max_accel_bias_
       << " / max_gyro_bias = " << max_gyro_bias_;
    Add(HealthFinding::kDiverged, "bias_limit", name, os.str());
    return;
  }
  auto far = [&](const Eigen::Vector3d& b, const Eigen::Vector3d& sigma) {
    for (int i = 0; i < 3; ++i)
      if (sigma[i] > 0 && std::abs(b[i]) > bias_sigmas_ * sigma[i]) return true;
    return false;
  };
  if (far(x.ba, ba_sigma_.at(body)) || far(x.bg, bg_sigma_.at(body))) {
    os << where() << ": IMU biases (" << x.ba.transpose() << ") m/s^2, (" << x.bg.transpose() << ") rad/s lie more than "
       << bias_sigmas_ << " sigmas of bodies." << name << ".prior from zero";
    Add(HealthFinding::kWarning, "bias_prior", name, os.str());
  }
}

void SolutionHealth::CheckStates(const Graph& g, const std::vector<int>& from, const std::vector<int>& to) {
  for (int b = 0; b < g.NumBodies(); ++b) {
    const int n = static_cast<int>(g.States(b).size());
    const int a = b < static_cast<int>(from.size()) ? from[b] : 0;
    const int e = b < static_cast<int>(to.size()) && to[b] >= 0 ? std::min(to[b], n) : n;
    for (int i = a; i < e; ++i) CheckState(g, b, i);
  }
}

void SolutionHealth::CheckNewest(const Graph& g) {
  for (int b = 0; b < g.NumBodies(); ++b)
    if (!g.States(b).empty()) CheckState(g, b, static_cast<int>(g.States(b).size()) - 1);
}

void SolutionHealth::CheckInstances(const std::vector<InstanceStats>& instances) {
  for (const auto& s : instances) {
    if (s.dof < min_dof_) continue;
    const double r = s.chi2 / static_cast<double>(s.dof);
    // The low bound only for factor instances: a motion model's bias random
    // walk, or a prior, is near zero whenever the data agree with it.
    const bool low = s.kind == "factor" && r < chi2_low_;
    if (!std::isfinite(r) || low || r > chi2_high_) {
      std::ostringstream os;
      os << s.kind << " '" << s.name << "': chi2/dof " << r << " over " << s.dof
         << " residuals, outside [" << chi2_low_ << ", " << chi2_high_
         << "] (estimator.health.chi2_per_dof): its sigma or the data may be wrong";
      Add(HealthFinding::kWarning, "chi2_per_dof", s.name, os.str());
    }
  }
}

void SolutionHealth::CheckFit(const std::vector<InstanceStats>& instances, long parameters) {
  double chi2 = 0;
  long dof = 0;
  for (const auto& s : instances) {
    chi2 += s.chi2;
    dof += s.dof;
  }
  redundancy_ = dof - parameters;
  if (redundancy_ < min_dof_) return;
  chi2_per_redundancy_ = chi2 / static_cast<double>(redundancy_);
  if (std::isfinite(chi2_per_redundancy_) && chi2_per_redundancy_ <= max_chi2_per_redundancy_) return;
  char msg[500];
  std::snprintf(msg, sizeof msg,
                "the solution fits its measurements badly: total chi2 %.6g over a redundancy of %ld (%ld residual "
                "dimensions, %ld estimated parameters) is %.3g, above %.3g (estimator.health.chi2_per_redundancy): "
                "a wrong minimum (compare another start, e.g. bodies.<name>.initial.guess: truth on simulated data), "
                "or noise models far too optimistic",
                chi2, redundancy_, dof, parameters, chi2_per_redundancy_, max_chi2_per_redundancy_);
  Add(HealthFinding::kWarning, "fit", "solution", msg);
}

void SolutionHealth::CheckStartDependence(double cost_fixed_lag, double cost_predict, long redundancy) {
  const double low = std::min(cost_fixed_lag, cost_predict);
  const double apart = std::abs(cost_fixed_lag - cost_predict);
  if (!(apart > 0.01 * low)) return;
  // A start whose solve fits as badly as the fit check's limit (chi2 = 2 cost)
  // did not find another minimum: it failed (dead reckoning kilometres off,
  // say). The kept solution's own fit is checked by CheckFit.
  const double high = std::max(cost_fixed_lag, cost_predict);
  if (redundancy >= min_dof_ && 2.0 * high / static_cast<double>(redundancy) > max_chi2_per_redundancy_) return;
  char msg[400];
  std::snprintf(msg, sizeof msg,
                "the solution depends on where the solver starts: from the fixed-lag pass it ends at cost %.6g, "
                "dead-reckoned at %.6g (%.1f %% apart); the lower is kept, and another start may end lower "
                "still (on simulated data, compare with bodies.<name>.initial.guess: truth)",
                cost_fixed_lag, cost_predict, 100.0 * apart / low);
  Add(HealthFinding::kWarning, "start_dependence", "solver", msg);
}

void SolutionHealth::CheckCovariance(const std::string& error) {
  if (!error.empty()) Add(HealthFinding::kWarning, "covariance", "covariance", "covariance: " + error);
}

void SolutionHealth::Finish() {
  if (budgeted_solves_ > 0 && budget_hits_ > budget_fraction_ * budgeted_solves_) {
    std::ostringstream os;
    os << budget_hits_ << " of " << budgeted_solves_
       << " fixed-lag updates stopped at their budget (estimator.update.max_iterations / max_time_s) before converging";
    Add(HealthFinding::kWarning, "update_budget", "updates", os.str());
  }
}

bool SolutionHealth::diverged() const {
  for (const auto& f : findings_)
    if (f.level == HealthFinding::kDiverged) return true;
  return false;
}

std::string SolutionHealth::Status() const {
  if (diverged()) return "diverged";
  return findings_.empty() ? "ok" : "warnings";
}

}  // namespace kestrel
