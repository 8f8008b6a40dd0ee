// Stream processor "outage": removes the measurements of time spans (sensor outages).
#include "kestrel/plugin.hpp"
#include "stream_time.hpp"

namespace {

class Outage final : public kestrel::StreamProcessor {
 public:
  explicit Outage(const kestrel::StreamSetup& s) : from_(s.params.Double("from_s")), to_(s.params.Double("to_s")) {
    if (!(to_ > from_)) s.params.Fail("to_s", "the outage must end after it starts (to_s > from_s)");
  }
  void OnMeasurement(const kestrel::Measurement& m, kestrel::StreamOutput& out) override {
    const double t = clock_.SecondsSinceStart(m.stamp);
    if (t >= from_ && t < to_) out.Drop(m, "in the outage");
    else out.Emit(m);
  }

 private:
  double from_, to_;
  kestrel::streams::StreamClock clock_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "outage";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kStreamProcessor;
  d.summary = "removes the measurements in [from_s, to_s) after the stream's first (a simulated outage)";
  d.description = R"(Drops the measurements whose time since the stream's first measurement lies in
`[from_s, to_s)` (counted, `in the outage`); passes the others unchanged. Chain two for two
outages. Any measurement type.)";
  d.schema.Double("from_s", "s", "start of the outage, after the stream's first measurement").Min(0);
  d.schema.Double("to_s", "s", "end of the outage (exclusive)").Min(0);
  d.make_stream = [](const kestrel::StreamSetup& s) { return std::make_unique<Outage>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
