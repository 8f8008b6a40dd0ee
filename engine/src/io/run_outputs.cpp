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
#include "kestrel/so3.hpp"
#include "io/trajectory_archive.hpp"

namespace kestrel {
namespace {
std::string FormatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
}  // namespace
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json Stats(const AxisStats& s) { return {{"rms", s.rms}, {"max", s.max}}; }

json MetricsJson(const TrajectoryMetrics& m, bool position_only) {
  json j;
  j["samples"] = m.samples;
  j["position_m"] = {{"x", Stats(m.position_axes[0])}, {"y", Stats(m.position_axes[1])},
                     {"z", Stats(m.position_axes[2])}, {"3d", Stats(m.position_3d)}};
  j["alignment"] = AlignmentName(m.alignment);
  if (m.alignment != Alignment::kNone) {
    const Eigen::Vector3d rpy = so3::RollPitchYaw(m.R_align) * 180.0 / M_PI;
    j["alignment_transform"] = {{"rotation_rpy_deg", {rpy.x(), rpy.y(), rpy.z()}},
                                {"translation_m", {m.t_align.x(), m.t_align.y(), m.t_align.z()}},
                                {"scale", m.scale},
                                {"definition", "p_truth ~ scale * R * p_estimate + translation, least squares over the states"}};
  }
  if (position_only) return j;  // attitude and velocity are not estimated
  j["velocity_mps"] = {{"3d", Stats(m.velocity_3d)}};
  if (!m.attitude) {
    j["attitude_definition"] = "not compared: the truth has no attitude (a position truth topic)";
    return j;
  }
  j["attitude_rad"] = {{"roll", Stats(m.attitude_rpy[0])}, {"pitch", Stats(m.attitude_rpy[1])},
                       {"yaw", Stats(m.attitude_rpy[2])}, {"angle", Stats(m.attitude_angle)}};
  j["attitude_definition"] = "roll/pitch/yaw: Euler angles (R = Rz*Ry*Rx) of estimate minus truth, wrapped; angle: |Log(R_true^T R_est)|";
  return j;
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

std::vector<std::string> WriteRunOutputs(Session& session, const std::string& dir, std::string* summary_json) {
  EnsureDirectory(dir);
  const Pipeline& p = session.pipeline();
  const Graph& g = session.graph();
  const RunReport& rep = session.report();
  std::vector<std::string> written;

  json summary;
  summary["pipeline"] = p.name;
  summary["pipeline_file"] = p.file;
  for (const auto& path : session.archive().Commit(dir)) written.push_back(path);
  for (int b = 0; b < g.NumBodies(); ++b) {
    const auto& body = g.body(b);
    const TrajectoryRecorder* fin = session.archive().FinalOf(b);
    const TrajectoryRecorder* rt = session.archive().RealtimeOf(b);
    const bool has_truth = !session.truth(b).empty();
    json jb;
    jb["states"] = fin ? fin->count() : 0;
    if (rep.initial_notes.count(body.name)) jb["initial"] = rep.initial_notes.at(body.name);
    if (fin && fin->count() > 0) {
      jb["first_state_s"] = ToSeconds(fin->first_stamp());
      jb["last_state_s"] = ToSeconds(fin->last().stamp);
      const NavState& xl = fin->last().x;
      jb["final"] = {{"position", {xl.p_W.x(), xl.p_W.y(), xl.p_W.z()}},
                     {"accel_bias", {xl.ba.x(), xl.ba.y(), xl.ba.z()}},
                     {"gyro_bias", {xl.bg.x(), xl.bg.y(), xl.bg.z()}}};
      if (fin->last().sigma) {
        const auto& s = *fin->last().sigma;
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
    if (fin && has_truth) jb["metrics"] = MetricsJson(fin->metrics().Get(), body.position_only);
    if (rt) {
      jb["realtime_states"] = rt->count();
      if (has_truth && rt->count() > 0) jb["realtime_metrics"] = MetricsJson(rt->metrics().Get(), body.position_only);
      if (rt->nees_samples() > 0) {
        const int dim = rt->nees_dimension();
        jb["nees"] = {{"mean", rt->nees_sum() / static_cast<double>(rt->nees_samples())},
                      {"dimension", dim},
                      {"samples", rt->nees_samples()},
                      {"definition", dim == 3 ? "position error against truth, newest-state covariance"
                                              : "attitude (Log(R_est^T R_true)) and position error against truth, newest-state covariance"}};
      }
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
  if (!rep.source_dropped.empty()) summary["data_dropped"] = rep.source_dropped;
  for (const auto& st : rep.streams) {
    json js = {{"plugin", st.plugin}, {"input", st.input}, {"measurements", st.measurements},
               {"emitted", st.emitted}, {"dropped", st.dropped}};
    if (st.agreement) {
      const FlagAgreementCounts& a = *st.agreement;
      auto ratio = [](long num, long den) { return den > 0 ? json(static_cast<double>(num) / den) : json(nullptr); };
      js["reference"] = {
          {"topic", a.reference},
          {"compared", a.compared()},
          {"true_positive", a.true_positive},
          {"false_positive", a.false_positive},
          {"false_negative", a.false_negative},
          {"true_negative", a.true_negative},
          {"precision", ratio(a.true_positive, a.true_positive + a.false_positive)},
          {"recall", ratio(a.true_positive, a.true_positive + a.false_negative)},
          {"accuracy", ratio(a.true_positive + a.true_negative, a.compared())},
          {"flagged_fraction", ratio(a.true_positive + a.false_positive, a.compared())},
          {"reference_fraction", ratio(a.true_positive + a.false_negative, a.compared())},
          {"before_reference", a.before_reference},
          {"after_reference", a.after_reference},
          {"definition", "each flag against the reference's latest sample at or before its stamp; 1 is positive"}};
    }
    summary["streams"][st.name] = js;
  }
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
    je["updates"] = u.count();
    je["update_latency_ms"] = {{"median", 1e3 * u.Quantile(0.5)}, {"p99", 1e3 * u.Quantile(0.99)}, {"max", 1e3 * u.max()}};
    je["marginalized_states"] = rep.marginalized_states;
    je["update_seconds_by_part"] = rep.update_seconds_by_part;
    je["update_iterations"] = rep.update_iterations;
  }
  je["graph"] = {{"peak_states", rep.peak_graph_states}, {"peak_factors", rep.peak_graph_factors}};
  je["late_factors"] = rep.late_factors;
  summary["estimator"] = je;
  if (rep.health) summary["health"] = HealthJson(*rep.health);
  summary["stopped_early"] = rep.stopped_early;
  if (!rep.covariance_error.empty()) summary["covariance_error"] = rep.covariance_error;
  if (!rep.variables.empty()) {
    std::string csv = "name,kind,component,value,sigma,initial\n";
    for (const auto& v : rep.variables) {
      json jv = {{"kind", VariableKindName(v.info.kind)}, {"fixed", v.info.fixed}, {"value", v.value},
                 {"initial", v.initial}};
      jv["sigma"] = v.sigma.empty() ? json(nullptr) : json(v.sigma);
      std::vector<std::string> names;
      std::vector<double> values, sigmas, initial;
      if (v.info.kind == VariableKind::kRotation) {
        // Reported as roll, pitch, yaw (deg); sigma per axis of the right perturbation (deg).
        auto rpy = [](const std::vector<double>& q) {
          const Eigen::Vector3d a = so3::RollPitchYaw(Eigen::Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix());
          return std::vector<double>{a.x() * 180 / M_PI, a.y() * 180 / M_PI, a.z() * 180 / M_PI};
        };
        values = rpy(v.value);
        initial = rpy(v.initial);
        for (double sg : v.sigma) sigmas.push_back(sg * 180 / M_PI);
        names = {"roll_deg", "pitch_deg", "yaw_deg"};
        jv["rpy_deg"] = values;
        jv["sigma_deg"] = sigmas.empty() ? json(nullptr) : json(sigmas);
        jv.erase("sigma");
      } else {
        values = v.value;
        initial = v.initial;
        sigmas = v.sigma;
        for (int i = 0; i < v.info.dim; ++i) names.push_back(std::to_string(i));
      }
      for (std::size_t i = 0; i < names.size(); ++i)
        csv += v.info.name + "," + VariableKindName(v.info.kind) + "," + names[i] + "," + FormatNumber(values[i]) + "," +
               (i < sigmas.size() ? FormatNumber(sigmas[i]) : std::string()) + "," + FormatNumber(initial[i]) + "\n";
      summary["variables"][v.info.name] = jv;
    }
    const std::string path = (fs::path(dir) / "variables.csv").string();
    WriteFileAtomically(path, csv);
    written.push_back(path);
  }
  summary["wall_time_s"] = rep.wall_seconds;
  summary["read_time_s"] = rep.read_seconds;
  const std::string text = summary.dump(2) + "\n";
  if (summary_json) *summary_json = text;
  if (p.outputs.Bool("summary")) {
    std::string path = (fs::path(dir) / "summary.json").string();
    WriteFileAtomically(path, text);
    written.push_back(path);
  }
  return written;
}

}  // namespace kestrel
