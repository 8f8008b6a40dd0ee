// Paired comparison of two variants over the same seeds (docs/experiments.md,
// "Paired statistics"): the mean of the per-seed differences with its
// Student-t confidence interval, the two-sided Wilcoxon signed-rank p-value,
// and on how many seeds the variant was better (lower error).
#pragma once

#include <string>
#include <vector>

namespace kestrel {

struct WilcoxonResult {
  int n = 0;               ///< non-zero differences (zeros are dropped, Wilcoxon's method)
  double w_plus = 0;       ///< sum of the ranks of the positive differences
  double p = 0;            ///< two-sided; NaN when n == 0
  bool exact = false;      ///< exact null distribution (n <= 50, no zeros, no ties); else the normal approximation
};

/// The two-sided Wilcoxon signed-rank test of `differences` against a zero
/// median. Zeros are dropped; average ranks for ties. Exact when there are at
/// most 50 differences, none zero and none tied (scipy.stats.wilcoxon's
/// default, which also goes to the approximation on zeros), else the normal
/// approximation with the tie correction and no continuity correction.
WilcoxonResult WilcoxonSignedRank(const std::vector<double>& differences);

/// The two-sided quantile t_{(1+confidence)/2, dof} of Student's t.
double StudentTQuantile(double confidence, int dof);

struct PairedComparison {
  int n = 0;                 ///< seeds where both runs succeeded
  double mean_difference = 0;  ///< mean of (variant - baseline); NaN when n == 0
  double ci_low = 0, ci_high = 0;  ///< confidence interval of the mean; NaN when n < 2
  WilcoxonResult wilcoxon;
  int better = 0;            ///< seeds with variant < baseline
};

/// `variant[i]` and `baseline[i]` are the same seed's values.
PairedComparison ComparePaired(const std::vector<double>& variant, const std::vector<double>& baseline, double confidence);

}  // namespace kestrel
