// Plugin "level_hover": during reported hover, roll and pitch near zero.
#include "kestrel/flag_signal.hpp"
#include "kestrel/plugin.hpp"
#include "level_residual.hpp"

namespace {

class LevelHover final : public kestrel::FactorPlugin {
 public:
  explicit LevelHover(const kestrel::FactorSetup& s)
      : instance_(s.instance),
        body_(s.body_ids.at(0)),
        sigma_(s.params.Double("sigma_deg") * M_PI / 180.0),
        signal_(kestrel::FromSeconds(s.params.Double("settle")), kestrel::FromSeconds(s.params.Double("max_age"))) {
    if (s.body_ids.size() != 1) s.params.Fail("sigma_deg", "level_hover acts on one body (body: <name>)");
  }
  void OnMeasurement(const kestrel::Measurement& m, kestrel::FactorContext&) override {
    const double v = m.values[0];
    if (v != 0.0 && v != 1.0)
      throw kestrel::DataError(m.origin + ": factor '" + instance_ + "': hover flag must be 0 or 1");
    signal_.Add(m.stamp, v == 1.0);
  }
  void OnNewState(const kestrel::StateInfo& s, kestrel::FactorContext& ctx) override {
    if (s.ref.body == body_ && signal_.On(s.stamp))
      ctx.AddOn({s.ref}, std::make_unique<level_hover::LevelResidual>(sigma_), nullptr);
  }

 private:
  std::string instance_;
  int body_;
  double sigma_;
  kestrel::FlagSignal signal_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "level_hover";
  d.version = "0.1.0";
  d.role = kestrel::PluginRole::kFactor;
  d.summary = "example out-of-tree plugin: roll and pitch near zero at states inside reported hover";
  d.description = "r = [e_x, e_y]^T R_WB e_z / sigma: the body z axis's horizontal part (about pitch, -roll).";
  d.accepted_types = {"flag"};
  d.schema.Double("sigma_deg", "deg", "standard deviation of roll and pitch during hover").Default(2.0).Min(0, false);
  d.schema.Double("settle", "s", "delay after hover starts").Default(1.0).Min(0);
  d.schema.Double("max_age", "s", "a flag sample older than this no longer counts").Default(1.0).Min(0, false);
  d.make_factor = [](const kestrel::FactorSetup& s) { return std::make_unique<LevelHover>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
