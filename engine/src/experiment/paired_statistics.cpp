#include "experiment/paired_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace kestrel {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxExact = 50;
}  // namespace

WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences) {
  WilcoxonResult r;
  std::vector<double> d;
  bool zeros = false;
  for (double x : differences) {
    if (!std::isfinite(x)) continue;
    if (x == 0) zeros = true;
    else d.push_back(x);
  }
  r.n = static_cast<int>(d.size());
  if (r.n == 0) {
    r.p = kNaN;
    return r;
  }
  // Average ranks of |d|.
  std::vector<int> order(d.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return std::fabs(d[a]) < std::fabs(d[b]); });
  std::vector<double> rank(d.size());
  double tie_term = 0;  // sum of t (t^2 - 1) over groups of t tied values
  bool ties = false;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && std::fabs(d[order[j + 1]]) == std::fabs(d[order[i]])) ++j;
    const double avg = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = avg;
    const double t = static_cast<double>(j - i + 1);
    if (t > 1) ties = true;
    tie_term += t * (t * t - 1);
    i = j + 1;
  }
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i] > 0) r.w_plus += rank[i];
  const int n = r.n;
  const double total = n * (n + 1) / 2.0;
  if (n <= kMaxExact && !ties && !zeros) {
    // counts[s] = number of subsets of {1..n} with rank sum s (the null distribution of W+).
    std::vector<double> counts(static_cast<std::size_t>(total) + 1, 0.0);
    counts[0] = 1;
    for (int k = 1; k <= n; ++k)
      for (int s = static_cast<int>(total); s >= k; --s) counts[s] += counts[s - k];
    const int w = static_cast<int>(std::lround(r.w_plus));
    const double all = std::ldexp(1.0, n);
    double lower = 0, upper = 0;
    for (int s = 0; s <= w; ++s) lower += counts[s];
    for (int s = w; s <= static_cast<int>(total); ++s) upper += counts[s];
    r.p = 2 * w == static_cast<int>(total) ? 1.0 : std::min(1.0, 2.0 * std::min(lower, upper) / all);
    r.exact = true;
    return r;
  }
  const double t_stat = std::min(r.w_plus, total - r.w_plus);
  const double mean = n * (n + 1) / 4.0;
  const double var = (n * (n + 1.0) * (2.0 * n + 1.0) - 0.5 * tie_term) / 24.0;
  if (var <= 0) {
    r.p = 1.0;
    return r;
  }
  const double z = (t_stat - mean) / std::sqrt(var);
  r.p = std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(boost::math::normal(), std::fabs(z))));
  return r;
}

double StudentTQuantile(double confidence, int dof) {
  if (dof < 1 || !(confidence > 0 && confidence < 1)) return kNaN;
  return boost::math::quantile(boost::math::students_t(dof), 0.5 + 0.5 * confidence);
}

PairedComparison ComparePaired(const std::vector<double>& variant, const std::vector<double>& baseline, double confidence) {
  PairedComparison c;
  std::vector<double> d;
  for (std::size_t i = 0; i < variant.size() && i < baseline.size(); ++i) {
    if (!std::isfinite(variant[i]) || !std::isfinite(baseline[i])) continue;
    d.push_back(variant[i] - baseline[i]);
    if (variant[i] < baseline[i]) ++c.better;
  }
  c.n = static_cast<int>(d.size());
  c.mean_difference = c.ci_low = c.ci_high = kNaN;
  c.wilcoxon = WilcoxonSignedRank(d);
  if (c.n == 0) return c;
  c.mean_difference = std::accumulate(d.begin(), d.end(), 0.0) / c.n;
  if (c.n < 2) return c;
  double ss = 0;
  for (double x : d) ss += (x - c.mean_difference) * (x - c.mean_difference);
  const double se = std::sqrt(ss / (c.n - 1) / c.n);
  const double half = StudentTQuantile(confidence, c.n - 1) * se;
  c.ci_low = c.mean_difference - half;
  c.ci_high = c.mean_difference + half;
  return c;
}

}  // namespace kestrel
