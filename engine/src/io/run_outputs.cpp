#include "io/run_outputs.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <algorithm>

#include "estimation/solution_health.hpp"
#include "evaluation/trajectory_metrics.hpp"
#include "io/atomic_file.hpp"

namespace kestrel {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

json Stats(const AxisStats& s) { return {{"rms", s.rms}, {"max", s.max}}; }

json MetricsJson(const TrajectoryMetrics& m, bool position_only) {
  json j;
  j["samples"] = m.samples;
  j["position_m"] = {{"x", Stats(m.position_axes[0])}, {"y", Stats(m.position_axes[1])},
                     {"z", Stats(m.position_axes[2])}, {"3d", Stats(m.position_3d)}};
  if (position_only) return j;  // attitude and velocity are not estimated
  j["velocity_mps"] = {{"3d", Stats(m.velocity_3d)}};
  j["attitude_rad"] = {{"roll", Stats(m.attitude_rpy[0])}, {"pitch", Stats(m.attitude_rpy[1])},
                       {"yaw", Stats(m.attitude_rpy[2])}, {"angle", Stats(m.attitude_angle)}};
  j["attitude_definition"] = "roll/pitch/yaw: Euler angles (R = Rz*Ry*Rx) of estimate minus truth, wrapped; angle: |Log(R_true^T R_est)|";
  return j;
}

std::string TumText(const std::vector<EstimatedState>& est) {
  std::ostringstream os;
  for (const auto& e : est) {
    os << FormatSeconds(e.stamp) << ' ' << Num(e.x.p_W.x()) << ' ' << Num(e.x.p_W.y()) << ' '
       << Num(e.x.p_W.z()) << ' ' << Num(e.x.q_WB.x()) << ' ' << Num(e.x.q_WB.y()) << ' '
       << Num(e.x.q_WB.z()) << ' ' << Num(e.x.q_WB.w()) << '\n';
  }
  return os.str();
}

/// `sigmas` (one per state) and `nees` (one per state) are optional.
std::string StatesCsv(const std::vector<EstimatedState>& est, const std::vector<NavState::Tangent>* sigmas,
                      const std::vector<double>* nees) {
  std::ostringstream os;
  os << "t,px,py,pz,qx,qy,qz,qw,vx,vy,vz,bax,bay,baz,bgx,bgy,bgz";
  if (sigmas)
    os << ",sig_rx,sig_ry,sig_rz,sig_px,sig_py,sig_pz,sig_vx,sig_vy,sig_vz,sig_bax,sig_bay,sig_baz,sig_bgx,sig_bgy,sig_bgz";
  if (nees) os << ",nees";
  os << '\n';
  for (std::size_t k = 0; k < est.size(); ++k) {
    const NavState& x = est[k].x;
    os << FormatSeconds(est[k].stamp);
    for (double v : {x.p_W.x(), x.p_W.y(), x.p_W.z(), x.q_WB.x(), x.q_WB.y(), x.q_WB.z(), x.q_WB.w(),
                     x.v_W.x(), x.v_W.y(), x.v_W.z(), x.ba.x(), x.ba.y(), x.ba.z(), x.bg.x(),
                     x.bg.y(), x.bg.z()})
      os << ',' << Num(v);
    if (sigmas)
      for (int i = 0; i < NavState::kTangentDim; ++i) os << ',' << Num((*sigmas)[k][i]);
    if (nees) os << ',' << Num((*nees)[k]);
    os << '\n';
  }
  return os.str();
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

json HealthJson(const SolutionHealth& h) {
  json j;
  j["status"] = h.Status();
  json fs = json::array();
  for (const auto& f : h.findings())
    fs.push_back({{"level", f.level == HealthFinding::kDiverged ? "diverged" : "warning"},
                  {"check", f.check},
                  {"subject", f.subject},
                  {"message", f.message},
                  {"count", f.count}});
  j["findings"] = fs;
  j["budgeted_solves"] = h.budgeted_solves();
  j["budget_hits"] = h.budget_hits();
  if (h.redundancy() > 0) j["redundancy"] = h.redundancy();
  if (std::isfinite(h.chi2_per_redundancy())) j["chi2_per_redundancy"] = h.chi2_per_redundancy();
  return j;
}

}  // namespace

namespace {

config::Node* NodeAt(config::Node& root, const std::string& key_path) {
  config::Node* cur = &root;
  std::size_t start = 0;
  while (cur) {
    const std::size_t dot = key_path.find('.', start);
    cur = cur->Find(key_path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return cur;
    start = dot + 1;
  }
  return nullptr;
}

/// Writes every path parameter's absolute value into the tree, so that the
/// resolved pipeline runs from wherever it is.
void AbsolutePaths(config::Node& root, const Params& params) {
  for (const auto& [name, v] : params.values()) {
    if (v.type == ParamType::kPath) {
      if (config::Node* n = NodeAt(root, params.KeyPath(name))) *n = config::Node::Scalar(v.s, n->where);
      else if (config::Node* parent = NodeAt(root, params.key_path()); parent && parent->IsMap())
        parent->Set(name, config::Node::Scalar(v.s, parent->where));  // a default, written out
    } else if (v.type == ParamType::kStruct && v.sub) {
      AbsolutePaths(root, *v.sub);
    } else if (v.type == ParamType::kMap) {
      for (const auto& [key, sub] : v.map) AbsolutePaths(root, *sub);
    }
  }
}

}  // namespace

std::string WriteResolvedPipeline(const Pipeline& pipeline, const std::string& dir, const std::string& name) {
  EnsureDirectory(dir);
  config::Node tree = pipeline.tree;
  AbsolutePaths(tree, pipeline.data.params);
  for (const auto& b : pipeline.bodies)
    if (b.motion) AbsolutePaths(tree, b.motion->params);
  for (const auto& f : pipeline.factors) AbsolutePaths(tree, f.params);
  if (!pipeline.plugin_paths.empty()) {
    config::Node list;
    list.kind = config::Node::Kind::kSequence;
    for (const auto& p : pipeline.plugin_paths) list.items.push_back(config::Node::Scalar(p, {}));
    tree.Set("plugin_paths", list);
  }
  std::string path = (fs::path(dir) / name).string();
  WriteFileAtomically(path, "# resolved from " + pipeline.file +
                                " (extends merged, --set applied, paths made absolute)\n" + config::ToYaml(tree));
  return path;
}

std::vector<std::string> WriteRunOutputs(const Session& session, const std::string& dir) {
  EnsureDirectory(dir);
  const Pipeline& p = session.pipeline();
  const Graph& g = session.graph();
  const RunReport& rep = session.report();
  std::vector<std::string> written;
  std::vector<std::string> formats = p.outputs.StringList("trajectory");
  auto wants = [&](const char* f) { return std::find(formats.begin(), formats.end(), f) != formats.end(); };

  json summary;
  summary["pipeline"] = p.name;
  summary["pipeline_file"] = p.file;
  for (int b = 0; b < g.NumBodies(); ++b) {
    const auto& body = g.body(b);
    const auto& states = g.States(b);
    std::vector<EstimatedState> est;
    for (const auto& s : states) est.push_back({s.stamp, g.Get(s.ref)});
    const bool with_sigma = !rep.sigmas.empty() && rep.sigmas[b].size() == states.size();
    if (wants("tum")) {
      std::string path = (fs::path(dir) / ("trajectory_" + body.name + ".tum")).string();
      WriteFileAtomically(path, TumText(est));
      written.push_back(path);
    }
    if (wants("csv")) {
      std::string path = (fs::path(dir) / ("states_" + body.name + ".csv")).string();
      WriteFileAtomically(path, StatesCsv(est, with_sigma ? &rep.sigmas[b] : nullptr, nullptr));
      written.push_back(path);
    }
    // Fixed-lag: each state as estimated when it was its body's newest.
    const bool realtime = b < static_cast<int>(rep.realtime.size());
    std::vector<EstimatedState> rt;
    std::vector<NavState::Tangent> rt_sigma;
    std::vector<double> rt_nees;
    double nees_sum = 0;
    long nees_n = 0;
    int nees_dim = 0;
    if (realtime) {
      for (const auto& r : rep.realtime[b]) {
        rt.push_back({r.stamp, r.x});
        rt_sigma.push_back(r.sigma);
        rt_nees.push_back(r.nees);
        if (std::isfinite(r.nees)) {
          nees_sum += r.nees;
          ++nees_n;
          nees_dim = r.nees_dim;
        }
      }
      if (wants("tum")) {
        std::string path = (fs::path(dir) / ("trajectory_" + body.name + ".realtime.tum")).string();
        WriteFileAtomically(path, TumText(rt));
        written.push_back(path);
      }
      if (wants("csv")) {
        const bool cov = p.estimator.Bool("covariance");
        std::string path = (fs::path(dir) / ("states_" + body.name + ".realtime.csv")).string();
        WriteFileAtomically(path, StatesCsv(rt, cov ? &rt_sigma : nullptr, cov ? &rt_nees : nullptr));
        written.push_back(path);
      }
    }
    json jb;
    jb["states"] = states.size();
    if (!states.empty()) {
      jb["first_state_s"] = ToSeconds(states.front().stamp);
      jb["last_state_s"] = ToSeconds(states.back().stamp);
      const NavState& xl = est.back().x;
      jb["final"] = {{"position", {xl.p_W.x(), xl.p_W.y(), xl.p_W.z()}},
                     {"accel_bias", {xl.ba.x(), xl.ba.y(), xl.ba.z()}},
                     {"gyro_bias", {xl.bg.x(), xl.bg.y(), xl.bg.z()}}};
      if (with_sigma) {
        const auto& s = rep.sigmas[b].back();
        auto arr = [&](int o) {
          json a = json::array();
          for (int i = 0; i < 3; ++i) a.push_back(std::isfinite(s[o + i]) ? json(s[o + i]) : json(nullptr));
          return a;
        };
        jb["final"]["accel_bias_sigma"] = arr(NavState::kBa);
        jb["final"]["gyro_bias_sigma"] = arr(NavState::kBg);
        jb["final"]["position_sigma"] = arr(NavState::kP);
      }
    }
    const TruthTrack& truth = session.truth(b);
    if (!truth.empty()) jb["metrics"] = MetricsJson(ComputeMetrics(est, truth), body.position_only);
    if (realtime) {
      jb["realtime_states"] = rt.size();
      if (!truth.empty() && !rt.empty()) jb["realtime_metrics"] = MetricsJson(ComputeMetrics(rt, truth), body.position_only);
      if (nees_n > 0)
        jb["nees"] = {{"mean", nees_sum / static_cast<double>(nees_n)},
                      {"dimension", nees_dim},
                      {"samples", nees_n},
                      {"definition", nees_dim == 3 ? "position error against truth, newest-state covariance"
                                                   : "attitude (Log(R_est^T R_true)) and position error against truth, newest-state covariance"}};
    }
    summary["bodies"][body.name] = jb;
  }
  long total_factors = 0;
  for (const auto& st : rep.instances) {
    json ji;
    ji["plugin"] = st.plugin;
    ji["kind"] = st.kind;
    ji["measurements"] = st.measurements;
    ji["factors"] = st.factors;
    ji["rejected"] = st.rejected;
    ji["skipped"] = st.skipped;
    ji["chi2_per_dof"] = st.dof ? json(st.chi2 / st.dof) : json(nullptr);
    summary["factors"][st.name] = ji;
    total_factors += st.factors;
  }
  summary["total_factors"] = total_factors;
  summary["measurements"] = rep.measurements;
  summary["data_span_s"] = {ToSeconds(rep.first_stamp), ToSeconds(rep.last_stamp)};
  json solves = json::array();
  int iterations = 0;
  for (const auto& s : rep.solves) {
    solves.push_back({{"iterations", s.iterations}, {"initial_cost", s.initial_cost},
                      {"final_cost", s.final_cost}, {"termination", s.termination},
                      {"seconds", s.seconds}});
    iterations += s.iterations;
  }
  summary["solver"] = {{"solves", solves},
                       {"iterations", iterations},
                       {"initial_cost", rep.solves.empty() ? 0.0 : rep.solves.front().initial_cost},
                       {"final_cost", rep.solves.empty() ? 0.0 : rep.solves.back().final_cost},
                       {"initialisation_updates", rep.initialisation_updates},
                       {"start", rep.start},
                       {"start_costs", {{"fixed_lag", rep.start_cost_fixed_lag >= 0 ? json(rep.start_cost_fixed_lag) : json(nullptr)},
                                        {"predict", rep.start_cost_predict >= 0 ? json(rep.start_cost_predict) : json(nullptr)}}},
                       {"initialisation_seconds", rep.initialisation_seconds}};
  json je;
  je["type"] = rep.estimator;
  je["window_s"] = p.estimator.Double("window_s");
  if (rep.estimator == "fixed_lag") {
    const auto& u = rep.update_seconds;
    je["updates"] = u.size();
    je["update_latency_ms"] = {{"median", 1e3 * Quantile(u, 0.5)},
                               {"p99", 1e3 * Quantile(u, 0.99)},
                               {"max", u.empty() ? 0.0 : 1e3 * *std::max_element(u.begin(), u.end())}};
    je["marginalized_states"] = rep.marginalized_states;
    je["update_seconds_by_part"] = rep.update_seconds_by_part;
    je["update_iterations"] = rep.update_iterations;
  }
  je["late_factors"] = rep.late_factors;
  summary["estimator"] = je;
  if (rep.health) summary["health"] = HealthJson(*rep.health);
  summary["stopped_early"] = rep.stopped_early;
  if (!rep.covariance_error.empty()) summary["covariance_error"] = rep.covariance_error;
  summary["wall_time_s"] = rep.wall_seconds;
  summary["read_time_s"] = rep.read_seconds;
  if (p.outputs.Bool("summary")) {
    std::string path = (fs::path(dir) / "summary.json").string();
    WriteFileAtomically(path, summary.dump(2) + "\n");
    written.push_back(path);
  }
  return written;
}

}  // namespace kestrel
