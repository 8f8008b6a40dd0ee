// Plugin "hover": a zero-velocity factor at every state of the body that
// falls inside a hover interval reported by the autopilot's flag stream.
#include <deque>
#include <optional>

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
        max_age_(kestrel::FromSeconds(s.params.Double("max_age"))),
        signal_(kestrel::FromSeconds(s.params.Double("settle")), kestrel::FromSeconds(s.params.Double("max_age"))) {
    if (s.body_ids.size() != 1) s.params.Fail("sigma", "hover acts on one body (body: <name>)");
  }

  void OnMeasurement(const kestrel::Measurement& m, kestrel::FactorContext& ctx) override {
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
    // The states before this sample are decided by the report as it stood; a state at
    // this very stamp waits for it (a report of the same stamp may come after the state).
    Decide(ctx, [&](kestrel::Time t) { return t < m.stamp; });
    signal_.Add(m.stamp, hovering);
    last_report_ = m.stamp;
  }

  void OnNewState(const kestrel::StateInfo& s, kestrel::FactorContext& ctx) override {
    if (s.ref.body != body_) return;
    pending_.push_back(s);
    // Decided now: a state whose report at its own stamp has come already, and states
    // more than max_age past the newest (an older report no longer counts).
    Decide(ctx, [&](kestrel::Time t) { return (last_report_ && t == *last_report_) || s.stamp - t > max_age_; });
  }

  void Finish(kestrel::FactorContext& ctx) override {
    Decide(ctx, [](kestrel::Time) { return true; });
    if (lost_ > 0)
      ctx.Warn(std::to_string(lost_) + " state(s) left the fixed-lag window before the hover report at their stamp "
               "came; they got no hover factor (raise estimator.window_s or lower max_age)");
  }

 private:
  /// Decides the oldest pending states while `ready(stamp)` holds.
  template <typename Ready>
  void Decide(kestrel::FactorContext& ctx, Ready ready) {
    while (!pending_.empty() && ready(pending_.front().stamp)) {
      const kestrel::StateInfo s = pending_.front();
      pending_.pop_front();
      if (!signal_.On(s.stamp)) continue;
      if (static_cast<std::size_t>(s.ref.index) < ctx.States(body_).first()) {
        ++lost_;
        continue;
      }
      ctx.AddOn({s.ref}, std::make_unique<kestrel::hover::HoverResidual>(sigma_), nullptr);
    }
  }

 private:
  std::string instance_;
  int body_;
  Eigen::Vector3d sigma_;
  std::string hover_value_;
  bool mode_stream_;
  kestrel::Time max_age_;
  kestrel::FlagSignal signal_;
  std::deque<kestrel::StateInfo> pending_;  ///< states waiting for the report at their stamp
  std::optional<kestrel::Time> last_report_;  ///< stamp of the newest report
  long lost_ = 0;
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
most `max_age` old (a silent stream stops constraining). A state's decision waits for the
first report after its stamp (or at it), so the result does not depend on whether a report
and a state of the same stamp come in one order or the other (or on a detector stream
emitting its flags a few samples late).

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
