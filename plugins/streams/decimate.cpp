// Stream processor "decimate": keeps one measurement per period (rate_hz), or every n-th.
#include <cmath>

#include "kestrel/plugin.hpp"
#include "stream_time.hpp"

namespace {

class Decimate final : public kestrel::StreamProcessor {
 public:
  explicit Decimate(const kestrel::StreamSetup& s) {
    const bool rate = s.params.Has("rate_hz"), every = s.params.Has("every");
    if (rate == every) s.params.Fail("rate_hz", "give rate_hz (Hz) or every (n), one of them");
    if (rate) period_s_ = 1.0 / s.params.Double("rate_hz");
    if (every) every_ = s.params.Int("every");
  }
  void OnMeasurement(const kestrel::Measurement& m, kestrel::StreamOutput& out) override {
    bool keep;
    if (every_ > 0) {
      keep = count_++ % every_ == 0;
    } else {
      // The first measurement of each period since the stream's first; a
      // stamp up to 1 % of the period early counts for its period (jitter).
      const double t = clock_.SecondsSinceStart(m.stamp);
      const long bin = static_cast<long>(std::floor(t / period_s_ + 0.01));
      keep = bin > last_bin_;
      if (keep) last_bin_ = bin;
    }
    if (keep) out.Emit(m);
    else out.Drop(m, "decimated");
  }

 private:
  double period_s_ = 0;
  long every_ = 0, count_ = 0, last_bin_ = -1;
  kestrel::streams::StreamClock clock_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "decimate";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kStreamProcessor;
  d.summary = "keeps one measurement per period (rate_hz) or every n-th (every)";
  d.description = R"(`rate_hz: f`: the first measurement of each period `1/f` counted from the stream's
first measurement is kept (a stamp up to 1 % of the period early counts for its period, so
a 10 Hz stream decimated to 1 Hz keeps the samples nearest whole seconds despite jitter);
`every: n`: the first of every n measurements. Dropped ones are counted (`decimated`).
Any measurement type.)";
  d.schema.Double("rate_hz", "Hz", "the output rate").Min(1e-3).Max(1e6).Optional();
  d.schema.Int("every", "", "keep every n-th measurement").Min(1).Max(1000000000).Optional();
  d.make_stream = [](const kestrel::StreamSetup& s) { return std::make_unique<Decimate>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
