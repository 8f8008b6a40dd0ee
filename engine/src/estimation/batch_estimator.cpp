#include "estimation/batch_estimator.hpp"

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
  Solve(host);
  Graph& g = host.graph();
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
    rep.sigmas = smoother_.MarginalSigmas(g, &rep.covariance_error);
    health.CheckCovariance(rep.covariance_error);
  }
  health.CheckInstances(host.all_stats());
  health.Finish();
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
