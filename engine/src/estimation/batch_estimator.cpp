#include "estimation/batch_estimator.hpp"

#include <array>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "estimation/fixed_lag_estimator.hpp"
#include "pipeline/pipeline.hpp"

namespace kestrel {

namespace {
/// Later states guessed from truth are set when the truth has been read (at
/// the end); a pass would predict them first. Such pipelines skip the pass.
bool AnyGuessFromTruth(const Pipeline& p) {
  for (const auto& b : p.bodies)
    if (b.initial.String("guess") == "truth") return true;
  return false;
}
}  // namespace

BatchEstimator::BatchEstimator(const Pipeline& pipeline)
    : pipeline_(pipeline), smoother_(pipeline.estimator.Struct("solver")) {
  const Params& est = pipeline.estimator;
  const Params& init = est.Struct("initialization");
  if (init.String("mode") == "fixed_lag" && !AnyGuessFromTruth(pipeline)) {
    FixedLagOptions o = FixedLagOptionsFrom(pipeline, /*release=*/false);
    o.window_s = init.Double("window_s");
    o.min_epochs = static_cast<int>(init.Int("min_epochs"));
    o.max_window_s = init.Double("max_window_s");
    o.function_tolerance = 0;  // the solver section's: the pass is unchanged by update.function_tolerance
    o.max_iterations = static_cast<int>(init.Int("max_iterations"));
    o.max_time_s = 0;
    o.covariance = false;
    pass_ = std::make_unique<FixedLagSmoother>(est.Struct("solver"), o);
  }
  period_ = FromSeconds(init.Double("every_s"));
}

void BatchEstimator::OnNewState(EstimatorHost& host, Time stamp) {
  if (!pass_ || stopped_ || stamp < next_update_) return;
  next_update_ = stamp + period_;
  auto t0 = std::chrono::steady_clock::now();
  host.InitialiseNewStates();
  CountEpochs(host, *pass_);
  SolveReport r = pass_->Update(host.graph(), stamp);
  RunReport& rep = host.report();
  ++rep.initialisation_updates;
  rep.initialisation_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  SolutionHealth& health = host.health();
  // Start-up updates may stop at their budget (the final solve goes on from
  // there); only a failed or non-finite one is a finding.
  if (!r.usable || !std::isfinite(r.final_cost))
    health.CheckSolve("initialisation update at " + FormatSeconds(stamp) + " s", r);
  health.CheckNewest(host.graph());
  if (health.diverged()) {
    stopped_ = true;
    rep.stopped_early = true;
  }
}

void BatchEstimator::Finish(EstimatorHost& host) {
  RunReport& rep = host.report();
  const bool had_pass = pass_ != nullptr;
  pass_.reset();
  if (stopped_) return;
  host.InitialiseNewStates();  // the states after the pass's last update (all of them without a pass)
  host.RefreshPredictors();
  Graph& g = host.graph();
  rep.start = had_pass ? "fixed_lag" : "predict";
  if (had_pass && pipeline_.estimator.Struct("initialization").Bool("compare_predict")) ChooseStart(host);
  Solve(host);
  // Chi2 per instance at the solution, over the factors in it.
  for (auto& f : g.factors()) {
    if (f.rejected || !f.cost) continue;
    InstanceStats& st = host.stats(f.instance);
    st.chi2 += g.SquaredResidual(f);
    st.dof += f.cost->num_residuals();
  }
  SolutionHealth& health = host.health();
  health.CheckStates(g, {}, {});
  if (pipeline_.estimator.Bool("covariance") && !health.diverged()) {
    rep.sigmas = smoother_.MarginalSigmas(g, &rep.covariance_error, &rep.variable_sigmas);
    health.CheckCovariance(rep.covariance_error);
  }
  health.CheckInstances(host.all_stats());
  health.CheckFit(host.all_stats(), g.TangentDimension());
  health.Finish();
}

namespace {
/// The estimate of every state and variable, to go back to.
struct Estimate {
  std::vector<std::vector<NavState>> states;  ///< per body
  std::vector<std::array<double, 9>> variables;
};
Estimate Snapshot(const Graph& g) {
  Estimate x;
  x.states.resize(g.NumBodies());
  for (int b = 0; b < g.NumBodies(); ++b)
    for (const auto& s : g.States(b)) x.states[b].push_back(g.Get(s.ref));
  for (int id = 0; id < g.NumVariables(); ++id) x.variables.push_back(g.variable(id).value);
  return x;
}
/// Residual dimensions of the factors in the solve minus the estimated parameters.
long Redundancy(const Graph& g) {
  long dims = 0;
  for (const auto& f : g.factors())
    if (f.cost && !f.rejected) dims += f.cost->num_residuals();
  return dims - g.TangentDimension();
}
void Restore(Graph& g, const Estimate& x) {
  for (int b = 0; b < g.NumBodies(); ++b)
    for (const auto& s : g.States(b)) g.Set(s.ref, x.states[b][s.ref.index]);
  for (int id = 0; id < g.NumVariables(); ++id) g.variable(id).value = x.variables[id];
}
/// Every variable back to its declared initial value (a start of its own).
void ResetVariables(Graph& g) {
  for (int id = 0; id < g.NumVariables(); ++id) {
    GraphVariable& v = g.variable(id);
    std::copy(v.initial.begin(), v.initial.end(), v.value.begin());
  }
}
}  // namespace

void BatchEstimator::ChooseStart(EstimatorHost& host) {
  Graph& g = host.graph();
  RunReport& rep = host.report();
  SolutionHealth& health = host.health();
  // With compare_iterations > 0 (off by default: on the paper experiment it
  // abandoned a rescue, uwb_alt_hover_0.01 seed 2, 0.198 -> 0.425 m), the
  // dead-reckoned start's solve is abandoned when, after that many
  // iterations, both (a) it still fits past the fit
  // check's limit (chi2 = 2 cost over the redundancy) and (b) its cost falls
  // too slowly to reach the first start's within the solver's iterations, at
  // its rate over the last kRateWindow iterations. Dead reckoning over the
  // study's 150 s falls by under 1 % an iteration from 1e11 and took 7 of the
  // batch's 9 s to end there. Either test alone would have abandoned the
  // rescue of study seed 5: that solve falls from 1.1e6 to 2828 between
  // iterations 20 and 30 (fast, but still a bad fit), then crawls (a good
  // fit, slowly), and converges at 1349 after 78, below the pass's 1574. A
  // comparison solve that stops early is not a finding (it is not the
  // answer; the final solves are checked); a failed or non-finite one is.
  constexpr int kRateWindow = 5;
  const Params& init = pipeline_.estimator.Struct("initialization");
  const int patience = static_cast<int>(init.Int("compare_iterations"));
  const int max_iterations = static_cast<int>(pipeline_.estimator.Struct("solver").Int("max_iterations"));
  const long redundancy = Redundancy(g);
  const double bad_fit = health.max_chi2_per_redundancy() * static_cast<double>(redundancy);
  auto solve = [&](const char* which, double target) {
    std::vector<double> costs;
    auto stop = [&](int iteration, double cost) {
      costs.push_back(cost);
      if (iteration < patience || cost <= target || costs.size() <= kRateWindow) return false;
      if (redundancy < health.min_dof() || !(2.0 * cost > bad_fit)) return false;  // as CheckStartDependence
      const double rate = std::log(costs[costs.size() - 1 - kRateWindow] / cost) / kRateWindow;  // e-folds per iteration
      const double needed = std::log(cost / target);
      return rate * static_cast<double>(max_iterations - iteration) < needed;
    };
    const bool may_stop = patience > 0 && target > 0;  // compare_iterations 0: run to the end
    SolveReport r = smoother_.Solve(g, may_stop ? BatchSmoother::StopFn(stop) : nullptr);
    rep.solves.push_back(r);
    if (!r.usable || !std::isfinite(r.final_cost)) health.CheckSolve(std::string("solve from the ") + which + " start", r);
    return r;
  };
  const SolveReport a = solve("fixed-lag", 0.0);
  const Estimate from_pass = Snapshot(g);
  host.InitialiseFromFirstStates();
  ResetVariables(g);  // the dead-reckoned start knows nothing the pass found
  host.RefreshPredictors();
  const SolveReport b = solve("dead-reckoned", a.usable && std::isfinite(a.final_cost) ? a.final_cost : 0.0);
  const bool a_ok = a.usable && std::isfinite(a.final_cost);
  const bool b_ok = b.usable && std::isfinite(b.final_cost);
  rep.start_cost_fixed_lag = a_ok ? a.final_cost : -1;
  rep.start_cost_predict = b_ok ? b.final_cost : -1;
  if (a_ok && b_ok) health.CheckStartDependence(a.final_cost, b.final_cost, redundancy);
  if (b_ok && (!a_ok || b.final_cost < a.final_cost)) {
    rep.start = "predict";
  } else {
    Restore(g, from_pass);
    host.RefreshPredictors();
    rep.start = "fixed_lag";
  }
}

void BatchEstimator::Solve(EstimatorHost& host) {
  Graph& g = host.graph();
  RunReport& rep = host.report();
  SolutionHealth& health = host.health();
  auto solve = [&]() {
    SolveReport r = smoother_.Solve(g);
    rep.solves.push_back(r);
    health.CheckSolve("final solve " + std::to_string(rep.solves.size()), r);
    if (!r.usable)
      throw Error("the solver failed (" + r.termination + "): " + r.message +
                  " -- the problem may be under-constrained (check that every state is observed, "
                  "and the first-state priors in bodies.<name>.prior)");
  };
  solve();
  // The gate, against the current estimate: reject factors whose r^T r
  // exceeds their chi-square quantile, re-admit rejected ones that now fit,
  // and solve again until the set is stable (a contaminated first estimate
  // inflates the residuals of good measurements near bad ones).
  constexpr int kGateRounds = 5;
  for (int round = 0; round < kGateRounds; ++round) {
    bool changed = false;
    for (auto& f : g.factors()) {
      if (f.gate <= 0 || !f.cost) continue;
      const double chi2 = g.SquaredResidual(f);
      const bool reject = chi2 > f.gate || chi2 < 0;
      changed = changed || reject != f.rejected;
      f.rejected = reject;
    }
    if (!changed) break;
    solve();
  }
  for (const auto& f : g.factors())
    if (f.rejected && f.cost) ++host.stats(f.instance).rejected;
  const int rounds = static_cast<int>(pipeline_.estimator.Int("relinearize_rounds"));
  for (int round = 1; round < rounds; ++round) {
    if (!host.Relinearize()) break;
    host.RefreshPredictors();
    solve();
  }
}

}  // namespace kestrel
