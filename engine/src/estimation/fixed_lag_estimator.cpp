#include "estimation/fixed_lag_estimator.hpp"


#include <Eigen/Cholesky>
#include <cmath>

#include "kestrel/so3.hpp"
#include "pipeline/pipeline.hpp"

namespace kestrel {

FixedLagOptions FixedLagOptionsFrom(const Pipeline& pipeline, bool release) {
  const Params& est = pipeline.estimator;
  FixedLagOptions o;
  for (const auto& b : pipeline.bodies) o.hold_newest.push_back(!b.motion);
  o.window_s = est.Double("window_s");
  o.min_epochs = static_cast<int>(est.Int("min_epochs"));
  o.max_window_s = est.Double("max_window_s");
  const Params& u = est.Struct("update");
  o.max_iterations = static_cast<int>(u.Int("max_iterations"));
  o.max_time_s = u.Double("max_time_s");
  o.initial_trust_region_radius = u.Double("initial_trust_region_radius");
  o.function_tolerance = u.Double("function_tolerance");
  o.covariance = est.Bool("covariance") && est.String("type") == "fixed_lag";
  o.release = release;
  return o;
}

FixedLagSmoother::LeaveFn CountLeaving(EstimatorHost& host) {
  return [&host](const GraphFactor& f, double chi2, int dof, bool rejected) {
    InstanceStats& st = host.stats(f.instance);
    if (rejected) {
      ++st.rejected;
    } else if (chi2 >= 0) {
      st.chi2 += chi2;
      st.dof += dof;
    }
  };
}

void CountEpochs(EstimatorHost& host, FixedLagSmoother& smoother) {
  if (smoother.HasEpochTest()) return;
  smoother.SetEpochTest([&host](const GraphFactor& f) { return host.stats(f.instance).kind == "factor"; });
}

FixedLagEstimator::FixedLagEstimator(const Pipeline& pipeline)
    : smoother_(pipeline.estimator.Struct("solver"), FixedLagOptionsFrom(pipeline, /*release=*/true)),
      period_(FromSeconds(pipeline.estimator.Struct("update").Double("period_s"))),
      covariance_(pipeline.estimator.Bool("covariance")) {}

void FixedLagEstimator::OnNewState(EstimatorHost& host, Time stamp) {
  if (stopped_) return;
  pending_ = true;
  last_stamp_ = std::max(last_stamp_, stamp);
  if (stamp < next_update_) return;
  next_update_ = stamp + period_;
  Update(host, stamp);
}

void FixedLagEstimator::Update(EstimatorHost& host, Time stamp) {
  pending_ = false;
  host.InitialiseNewStates();
  Graph& g = host.graph();
  const auto leave = CountLeaving(host);
  CountEpochs(host, smoother_);
  auto t0 = std::chrono::steady_clock::now();
  SolveReport r = smoother_.Update(g, stamp, leave);
  const auto tr = std::chrono::steady_clock::now();
  const bool relinearized = r.usable && !r.empty && host.Relinearize();
  relinearize_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - tr).count();
  if (relinearized) {
    // IMU re-preintegrated at new biases, or a motion model's variable (an IMU
    // mounting) moved: its factors changed, and the window's exact-time
    // predictions are made again at the estimate; solve again.
    host.RefreshPredictors();
    SolveReport again = smoother_.Update(g, stamp, leave);
    again.iterations += r.iterations;
    again.initial_cost = r.initial_cost;
    r = again;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RunReport& rep = host.report();
  rep.update_seconds.Add(seconds);
  SolutionHealth& health = host.health();
  health.CheckSolve("fixed-lag update at " + FormatSeconds(stamp) + " s", r, /*budgeted=*/true);
  health.CheckNewest(g);
  RecordNewest(host);
  Retire(host);
  if (health.diverged()) {
    stopped_ = true;
    rep.stopped_early = true;
  }
}

void FixedLagEstimator::RecordNewest(EstimatorHost& host) {
  Graph& g = host.graph();
  recorded_.resize(g.NumBodies(), 0);
  const Eigen::MatrixXd& P = smoother_.NewestCovariance();
  const auto& offsets = smoother_.NewestCovarianceOffsets();
  for (int b = 0; b < g.NumBodies(); ++b) {
    const auto& st = g.States(b);
    const int newest = smoother_.NewestEstimated(b);
    if (newest < 0 || newest < recorded_[b]) continue;
    RecordedState rs;
    rs.stamp = st[newest].stamp;
    rs.x = g.Get(st[newest].ref);
    if (covariance_) {
      rs.sigma = NavState::Tangent::Constant(std::numeric_limits<double>::quiet_NaN());
      if (P.size() > 0 && b < static_cast<int>(offsets.size()) && offsets[b] >= 0) {
        const int o = offsets[b];
        const int n = g.body(b).position_only ? 3 : NavState::kTangentDim;
        for (int i = 0; i < n; ++i)
          (*rs.sigma)[(n == 3 ? NavState::kP : 0) + i] = std::sqrt(std::max(0.0, P(o + i, o + i)));
        // The pose block, for the NEES once the truth at this time has arrived.
        rs.pose_cov = n == 3 ? Eigen::MatrixXd(P.block(o, o, 3, 3)) : Eigen::MatrixXd(P.block(o, o, 6, 6));
      }
    }
    host.RecordRealtime(b, std::move(rs));
    recorded_[b] = newest + 1;
  }
}

void FixedLagEstimator::RecordVariableSigmas(EstimatorHost& host) {
  Graph& g = host.graph();
  const Eigen::MatrixXd& P = smoother_.NewestCovariance();
  const auto& offsets = smoother_.NewestVariableOffsets();
  auto& out = host.report().variable_sigmas;
  out.assign(static_cast<std::size_t>(g.NumVariables()), {});
  if (P.size() == 0) return;
  for (int id = 0; id < g.NumVariables(); ++id) {
    GraphVariable& v = g.variable(id);
    const auto it = offsets.find(v.value.data());
    if (it == offsets.end()) continue;  // fixed, or in no factor
    for (int i = 0; i < v.info.dim; ++i)
      out[id].push_back(std::sqrt(std::max(0.0, P(it->second + i, it->second + i))));
  }
}

void FixedLagEstimator::Retire(EstimatorHost& host) {
  std::vector<int> end(host.graph().NumBodies());
  for (int b = 0; b < host.graph().NumBodies(); ++b) end[b] = smoother_.FirstLive(b);
  host.Retire(end, smoother_.NextFactor());
}

void FixedLagEstimator::Finish(EstimatorHost& host) {
  if (!stopped_ && pending_) Update(host, last_stamp_);
  const auto leave = CountLeaving(host);
  smoother_.Finish(host.graph(), leave);
  RunReport& rep = host.report();
  rep.marginalized_states = smoother_.marginalized_states();
  const auto& t = smoother_.timing();
  rep.update_seconds_by_part = {{"add", t.add}, {"solve", t.solve}, {"gate", t.gate}, {"covariance", t.covariance},
                                {"marginalize", t.marginalize}, {"relinearize", relinearize_seconds_}};
  rep.update_iterations = t.iterations;
  rep.late_factors += smoother_.dropped_factors();
  if (covariance_) {
    host.health().CheckCovariance(smoother_.covariance_error());
    RecordVariableSigmas(host);
  }
  host.health().CheckInstances(host.all_stats());
  host.health().CheckFit(host.all_stats(), host.graph().TangentDimension());
  host.health().Finish();
}

}  // namespace kestrel
