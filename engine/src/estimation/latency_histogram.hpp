// Durations (the fixed-lag updates' latencies) summarised in constant memory:
// a histogram of logarithmic bins 1 % wide from 100 ns to about 300 s, so that a
// run of any length reports its median and p99 to within half a bin (0.5 %),
// and its maximum exactly.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace kestrel {

class LatencyHistogram {
 public:
  LatencyHistogram() : bins_(kBins, 0) {}

  void Add(double seconds) {
    ++count_;
    max_ = std::max(max_, seconds);
    ++bins_[Bin(seconds)];
  }
  std::int64_t count() const { return count_; }
  double max() const { return max_; }

  /// The q-quantile (0 <= q <= 1), within half a bin: the geometric centre
  /// of the bin holding the ceil(q (n - 1)) + 1-th smallest value (the
  /// largest: exact); 0 when empty.
  double Quantile(double q) const {
    if (count_ == 0) return 0.0;
    const auto rank = static_cast<std::int64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_ - 1)));
    if (rank == count_ - 1) return max_;
    std::int64_t seen = 0;
    for (int b = 0; b < kBins; ++b) {
      seen += bins_[b];
      if (seen > rank) return std::min(max_, kMin * std::pow(kRatio, b + 0.5));
    }
    return max_;
  }

 private:
  static constexpr double kMin = 1e-7;      ///< s: the lower edge of bin 0 (and below it)
  static constexpr double kRatio = 1.01;    ///< bin width
  static constexpr int kBins = 2200;        ///< up to kMin * 1.01^2200 = 320 s (and above it)
  static int Bin(double s) {
    if (!(s > kMin)) return 0;
    const int b = static_cast<int>(std::log(s / kMin) / std::log(kRatio));
    return std::min(b, kBins - 1);
  }

  std::vector<std::int64_t> bins_;
  std::int64_t count_ = 0;
  double max_ = 0;
};

}  // namespace kestrel
