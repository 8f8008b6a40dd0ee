// The fixed-lag updates' latency summary in constant memory: its quantiles
// against the exact order statistics of the same sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "estimation/latency_histogram.hpp"

namespace kestrel {
namespace {

TEST(LatencyHistogram, QuantilesWithinHalfABinOfTheExactOnesAndTheExactMaximum) {
  std::mt19937 rng(11);
  std::lognormal_distribution<double> d(std::log(2e-3), 0.6);  // about 2 ms, a long tail
  LatencyHistogram h;
  std::vector<double> v;
  for (int k = 0; k < 100001; ++k) {
    v.push_back(d(rng));
    h.Add(v.back());
  }
  std::sort(v.begin(), v.end());
  EXPECT_EQ(h.count(), 100001);
  EXPECT_EQ(h.max(), v.back());
  for (double q : {0.0, 0.1, 0.5, 0.9, 0.99, 0.999}) {
    const double exact = v[static_cast<std::size_t>(std::ceil(q * (v.size() - 1)))];
    EXPECT_NEAR(h.Quantile(q), exact, 0.0051 * exact) << q;
  }
  EXPECT_EQ(h.Quantile(1.0), v.back());
}

TEST(LatencyHistogram, EmptyTinyAndHugeDurations) {
  LatencyHistogram h;
  EXPECT_EQ(h.Quantile(0.5), 0.0);
  h.Add(0.0);
  h.Add(1e-9);
  h.Add(1e4);  // past the last bin: counted there, the maximum exact
  EXPECT_EQ(h.count(), 3);
  EXPECT_LT(h.Quantile(0.0), 1.01e-7);  // below the first bin: counted in it
  EXPECT_EQ(h.max(), 1e4);
  EXPECT_EQ(h.Quantile(1.0), 1e4);
}

}  // namespace
}  // namespace kestrel
