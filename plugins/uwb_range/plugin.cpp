// Plugin "uwb_range": UWB ranges between two bodies (the UAV and the UGV),
// or from a body to a fixed anchor.
#include <map>
#include <tuple>

#include "kestrel/error.hpp"
#include "kestrel/plugin.hpp"
#include "range_residual.hpp"

namespace {

class UwbRange final : public kestrel::FactorPlugin {
 public:
  explicit UwbRange(const kestrel::FactorSetup& s)
      : instance_(s.instance),
        bodies_(s.body_ids),
        sigma_(s.params.Double("sigma")),
        l_a_(s.params.Vector3("antenna_a")),
        l_b_(s.params.Vector3("antenna_b")),
        has_anchor_(s.params.Has("anchor")) {
    if (has_anchor_) anchor_ = s.params.Vector3("anchor");
    if (s.params.Has("bias")) variables_.bias = s.Variable("bias", kestrel::VariableKind::kVector, 1).id;
    for (const auto& [key, fixed, constant, id] :
         {std::tuple{"antenna_a_from", "antenna_a", &l_a_, &variables_.antenna_a},
          std::tuple{"antenna_b_from", "antenna_b", &l_b_, &variables_.antenna_b}}) {
      if (!s.params.Has(key)) continue;
      if (constant->squaredNorm() > 0)
        s.params.Fail(key, std::string("the antenna's lever arm is the variable's: give no ") + fixed + " as well");
      *id = s.Variable(key, kestrel::VariableKind::kVector, 3).id;
    }
    if (variables_.antenna_b >= 0 && bodies_.size() != 2)
      s.params.Fail("antenna_b_from", "a second body's antenna goes with between: [a, b]; an anchor has none");
    if (s.params.Has("anchors")) {
      if (has_anchor_) s.params.Fail("anchors", "give one fixed anchor (anchor:) or a table of them (anchors:), not both");
      for (const auto& [id, a] : s.params.Map("anchors")) {
        anchors_[id] = a->Vector3("position");
        if (a->Has("bias")) {
          if (variables_.bias >= 0) a->Fail("bias", "give one bias for the instance (bias:) or one per anchor, not both");
          anchor_bias_[id] = kestrel::FindVariable(*a, "bias", s.variables, kestrel::VariableKind::kVector, 1).id;
        }
      }
      if (anchors_.empty()) s.params.Fail("anchors", "the table is empty: {<id>: {position: [x, y, z]}, ...}");
      if (bodies_.size() != 1) s.params.Fail("anchors", "fixed anchors go with body: <name>, not between: [a, b]");
    }
    if (has_anchor_ && bodies_.size() != 1)
      s.params.Fail("anchor", "a fixed anchor goes with body: <name>, not between: [a, b]");
    if (!has_anchor_ && anchors_.empty() && bodies_.size() != 2)
      s.params.Fail("sigma", "uwb_range needs between: [<body>, <body>], or body: <name> with anchor: [x, y, z] or "
                             "anchors: {<id>: {position: [x, y, z]}}");
  }

  void OnMeasurement(const kestrel::Measurement& m, kestrel::FactorContext& ctx) override {
    const double z = m.values[0];
    if (z < 0)
      throw kestrel::DataError(m.origin + ": factor '" + instance_ + "': range " + std::to_string(z) +
                               " m is negative");
    using kestrel::uwb_range::RangeResidual;
    kestrel::uwb_range::RangeVariables variables = variables_;
    std::unique_ptr<RangeResidual> range;
    if (!anchors_.empty()) {
      range = std::make_unique<RangeResidual>(RangeResidual::ToAnchor(z, sigma_, l_a_, AnchorOf(m)));
      if (auto it = anchor_bias_.find(m.id); it != anchor_bias_.end()) variables.bias = it->second;
    } else if (has_anchor_) {
      range = std::make_unique<RangeResidual>(RangeResidual::ToAnchor(z, sigma_, l_a_, anchor_));
    } else {
      range = std::make_unique<RangeResidual>(z, sigma_, l_a_, l_b_);
    }
    std::unique_ptr<kestrel::StateResidual> r;
    if (variables.any())
      r = std::make_unique<kestrel::uwb_range::VariableRangeResidual>(std::move(*range), variables);
    else
      r = std::move(range);
    ctx.AddAt(m.stamp, bodies_, std::move(r), &m);
  }

 private:
  /// The anchors table's entry for the measurement's id.
  const Eigen::Vector3d& AnchorOf(const kestrel::Measurement& m) const {
    if (m.id.empty())
      throw kestrel::DataError(m.origin + ": factor '" + instance_ + "': the range has no anchor id; anchors: is keyed "
                               "by the measurement's id (the CSV topic's id_column: <column>)");
    const auto it = anchors_.find(m.id);
    if (it == anchors_.end()) {
      std::string known;
      for (const auto& [id, p] : anchors_) known += (known.empty() ? "" : ", ") + id;
      throw kestrel::DataError(m.origin + ": factor '" + instance_ + "': anchor id " + kestrel::Printable(m.id) +
                               " is not in the anchors table (" + known + ")");
    }
    return it->second;
  }

  std::string instance_;
  std::vector<int> bodies_;
  std::map<std::string, Eigen::Vector3d> anchors_;
  kestrel::uwb_range::RangeVariables variables_;  ///< the instance's bias and antenna variables
  std::map<std::string, int> anchor_bias_;  ///< per-anchor bias variables
  double sigma_;
  Eigen::Vector3d l_a_, l_b_, anchor_ = Eigen::Vector3d::Zero();
  bool has_anchor_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "uwb_range";
  d.version = "1.1.0";
  d.role = kestrel::PluginRole::kFactor;
  d.summary = "UWB range between the antennas of two bodies (between: [a, b]) or to a fixed anchor";
  d.accepted_types = {"range"};
  d.description = R"(Residual: `r = (|p_a + R_a * antenna_a - p_b - R_b * antenna_b| - z) / sigma`.

- `between: [uav, ugv]`: ranges between two bodies. In the study the UGV is a body of
  `kind: position` whose states follow the UAV's (`states: {follow: uav}`), with its own
  position priors from its odometry (a `position_prior` instance on the UGV).
- `body: uav` with `anchor: [x, y, z]`: ranges to one fixed, known anchor (world frame).
- `body: uav` with `anchors: {A1: {position: [x, y, z]}, A2: ...}`: ranges to several fixed
  anchors from one topic, one sigma for all; each range's anchor is its measurement id (a CSV
  topic with `id_column: anchor`). A range whose id is missing or not in the table stops the
  run, naming the file, line and the table's ids.

A negative range is a data error (the run stops, naming the file and line).
Add `robust: {loss: huber, scale: 3}` against non-line-of-sight outliers.

**Range bias.** `bias: <variable>` names a `variables:` entry (type vector, dim 1): a constant
bias of every range of the instance, estimated with the trajectory,
`r = (|...| + b - z) / sigma`. With an anchors table, each anchor may name its own
(`anchors: {A1: {position: [...], bias: bias_a1}}`) instead.

**Unknown antenna positions.** `antenna_a_from: <variable>` (and `antenna_b_from:` between two
bodies) names a `variables:` entry (type vector, dim 3, m) that replaces the constant
`antenna_a` (`antenna_b`): the antenna's lever arm in its body's frame, estimated with the
trajectory, `dr/dl_a = u^T R_a / sigma`, `dr/dl_b = -u^T R_b / sigma` (u the unit vector from
b's antenna to a's). It is observable when the body turns (the lever arm moves the antenna
differently at other attitudes).)";
  d.schema.Double("sigma", "m", "range standard deviation").Min(0, false);
  d.schema.Vector("antenna_a", 3, "m", "antenna position in the frame of the first body").Default({0, 0, 0});
  d.schema.Vector("antenna_b", 3, "m", "antenna position in the frame of the second body").Default({0, 0, 0});
  d.schema.String("antenna_a_from", "a vector variable of dim 3 (variables:, m): the first body's antenna position "
                  "in its frame, estimated (instead of antenna_a)").Optional();
  d.schema.String("antenna_b_from", "a vector variable of dim 3 (variables:, m): the second body's antenna position "
                  "in its frame, estimated (instead of antenna_b)").Optional();
  d.schema.Vector("anchor", 3, "m", "fixed anchor position in the world frame (with body: instead of between:)")
      .Optional();
  kestrel::ParamSchema anchor;
  anchor.Vector("position", 3, "m", "anchor position in the world frame");
  anchor.String("bias", "a vector variable of dim 1 (variables:): this anchor's constant range bias, m").Optional();
  d.schema.Map("anchors", anchor, "anchor id -> {position}: fixed anchors keyed by the measurement id (CSV id_column), "
               "with body: instead of between:").Optional();
  d.schema.String("bias", "a vector variable of dim 1 (variables:): a constant range bias of every range of the "
                  "instance (the link), m; the measured range is the true one plus the bias").Optional();
  d.make_factor = [](const kestrel::FactorSetup& s) { return std::make_unique<UwbRange>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
