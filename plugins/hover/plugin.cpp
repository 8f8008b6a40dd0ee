// Plugin "hover": a zero-velocity factor at every state of the body that
// falls inside a hover interval reported by the autopilot's flag stream.
#include "hover_residual.hpp"
#include "kestrel/flag_signal.hpp"
#include "kestrel/plugin.hpp"

namespace {

class Hover final : public kestrel::FactorPlugin {
 public:
  explicit Hover(const kestrel::FactorSetup& s)
      : instance_(s.instance),
        body_(s.body_ids.at(0)),
        sigma_(s.params.Vector3("sigma")),
        hover_value_(s.params.String("hover_value")),
        mode_stream_(s.topic_type == "mode"),
        signal_(kestrel::FromSeconds(s.params.Double("settle")), kestrel::FromSeconds(s.params.Double("max_age"))) {
    if (s.body_ids.size() != 1) s.params.Fail("sigma", "hover acts on one body (body: <name>)");
  }

  void OnMeasurement(const kestrel::Measurement& m, kestrel::FactorContext&) override {
    bool hovering;
    if (mode_stream_) {
      hovering = m.label == hover_value_;
    } else {
      const double v = m.values[0];
      if (v != 0.0 && v != 1.0)
        throw kestrel::DataError(m.origin + ": factor '" + instance_ + "': hover flag must be 0 or 1, found " +
                                 std::to_string(v));
      hovering = v == 1.0;
    }
    signal_.Add(m.stamp, hovering);
  }

  void OnNewState(const kestrel::StateInfo& s, kestrel::FactorContext& ctx) override {
    if (s.ref.body != body_ || !signal_.On(s.stamp)) return;
    ctx.AddOn({s.ref}, std::make_unique<kestrel::hover::HoverResidual>(sigma_), nullptr);
  }

 private:
  std::string instance_;
  int body_;
  Eigen::Vector3d sigma_;
  std::string hover_value_;
  bool mode_stream_;
  kestrel::FlagSignal signal_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "hover";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kFactor;
  d.summary = "zero-velocity factor ||v||^2/sigma^2 at every state inside a reported hover interval";
  d.accepted_types = {"flag", "mode"};
  d.description = R"(The study's hover constraint: a unary factor `r = v_W / sigma` (cost
`sum_k v_k^2 / sigma_k^2`, i.e. `||v||^2 / sigma_h^2` for an isotropic sigma) on every state of
the body that lies inside a hover interval reported by the autopilot.

The topic is the autopilot's hover report, a piecewise-constant signal: each sample holds
until the next. Type `flag`: 1 = hover, 0 = not (anything else is a data error). Type `mode`:
hover when the mode string equals `hover_value`. A state at time t is constrained when the
report says hover at t, has said so for at least `settle` seconds, and its last sample is at
most `max_age` old (a silent stream stops constraining).

Hover is not zero velocity: position-hold jitter is real motion, so `sigma` trades the
constraint's strength against realism (the study tests 0.01, 0.05 and 0.1 m/s).)";
  d.schema.Vector("sigma", 3, "m/s", "hover velocity standard deviation per world axis, or one for all")
      .Broadcast()
      .Min(0, false);
  d.schema.String("hover_value", "mode streams: the mode string that means hover").Default("HOVER");
  d.schema.Double("settle", "s", "delay after hover starts before states are constrained").Default(0.0).Min(0);
  d.schema.Double("max_age", "s", "a flag sample older than this no longer counts (stream dropouts)")
      .Default(1.0)
      .Min(0, false);
  d.make_factor = [](const kestrel::FactorSetup& s) { return std::make_unique<Hover>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
