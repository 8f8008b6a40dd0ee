// Stream processor "time_window": keeps only the measurements of one time span.
#include <limits>

#include "kestrel/plugin.hpp"
#include "stream_time.hpp"

namespace {

class TimeWindow final : public kestrel::StreamProcessor {
 public:
  explicit TimeWindow(const kestrel::StreamSetup& s)
      : from_(s.params.Double("from_s")),
        to_(s.params.Has("to_s") ? s.params.Double("to_s") : std::numeric_limits<double>::infinity()) {
    if (!(to_ > from_)) s.params.Fail("to_s", "the window must end after it starts (to_s > from_s)");
  }
  void OnMeasurement(const kestrel::Measurement& m, kestrel::StreamOutput& out) override {
    const double t = clock_.SecondsSinceStart(m.stamp);
    if (t >= from_ && t < to_) out.Emit(m);
    else out.Drop(m, "outside the time window");
  }

 private:
  double from_, to_;
  kestrel::streams::StreamClock clock_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "time_window";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kStreamProcessor;
  d.summary = "keeps only the measurements in [from_s, to_s) after the stream's first";
  d.description = R"(Passes the measurements whose time since the stream's first measurement lies in
`[from_s, to_s)` (without `to_s`: to the end) and counts the others (`outside the time
window`). Any measurement type.)";
  d.schema.Double("from_s", "s", "start of the window, after the stream's first measurement").Default(0.0).Min(0);
  d.schema.Double("to_s", "s", "end of the window (exclusive); default: the end of the data").Min(0).Optional();
  d.make_stream = [](const kestrel::StreamSetup& s) { return std::make_unique<TimeWindow>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
