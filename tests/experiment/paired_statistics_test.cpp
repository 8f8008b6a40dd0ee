// The paired statistics of the experiment tables against published tables
// and a well-kept implementation: Wilcoxon signed-rank critical values
// (two-sided, alpha 0.05), scipy.stats.wilcoxon's p-values, Student t
// quantiles, and the paired mean's interval in a closed-form case.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "experiment/paired_statistics.hpp"
#include "test_support.hpp"

namespace kestrel {
namespace {

// Differences with ranks 1..n whose negative ranks sum to t (so W- = t).
std::vector<double> WithNegativeRankSum(int n, int t) {
  std::vector<double> d;
  for (int r = n; r >= 1; --r) {
    const bool negative = r <= t;
    if (negative) t -= r;
    d.push_back(negative ? -r : r);
  }
  return d;
}

TEST(Wilcoxon, MatchesThePublishedCriticalValues) {
  // Two-sided alpha = 0.05: reject when min(W+, W-) <= T_crit (standard tables,
  // e.g. Wilcoxon, Katti and Wilcox 1963).
  const std::pair<int, int> table[] = {{6, 0},   {7, 2},   {8, 3},   {9, 5},   {10, 8},  {11, 10},
                                       {12, 13}, {13, 17}, {14, 21}, {15, 25}, {16, 29}, {17, 34},
                                       {18, 40}, {19, 46}, {20, 52}, {25, 89}, {30, 137}};
  for (auto [n, crit] : table) {
    const WilcoxonResult at = WilcoxonSignedRank(WithNegativeRankSum(n, crit));
    const WilcoxonResult above = WilcoxonSignedRank(WithNegativeRankSum(n, crit + 1));
    EXPECT_TRUE(at.exact) << n;
    EXPECT_LE(at.p, 0.05) << "n " << n << " T " << crit;
    EXPECT_GT(above.p, 0.05) << "n " << n << " T " << crit + 1;
  }
}

TEST(Wilcoxon, MatchesScipy) {
  // scipy 1.10.1: scipy.stats.wilcoxon(d).pvalue (defaults: zero_method wilcox,
  // no continuity correction, method auto).
  struct Case {
    const char* name;
    std::vector<double> d;
    double p;
    bool exact;
  };
  const Case cases[] = {
      {"exact n 8", {0.5, -1.2, 2.3, 0.7, -0.1, 1.9, 3.1, 0.25}, 0.109375, true},
      {"exact n 20",
       {0.645584, 1.121618, 0.630437, -1.003157, 1.205356, 0.746375, -0.236953, 0.881118, 0.664572, 0.594132,
        0.328422, 0.846713, -0.436454, 0.13709, -0.182119, 0.898846, 0.339722, 0.007543, -0.481908, 0.042808},
       0.021484375, true},
      {"zeros: normal approximation", {0.0, 0.4, -0.2, 1.1, 0.0, 0.9, 1.5, -0.3, 0.8, 0.6}, 0.03569190011680441, false},
      {"n 60: normal approximation",
       {0.389053,  -0.322748, -0.213064, -2.241467, 1.999707,  1.344166,  -0.125423, 0.973807,  0.481211,  -0.353823,
        1.177567,  -0.110557, -0.128824, -0.592147, 0.654958,  0.100802,  0.745289,  -0.407186, 0.326828,  -0.692274,
        1.041465,  0.388035,  0.530571,  0.610504,  -0.810758, 0.983181,  2.256703,  -1.438443, -1.529411, -1.304831,
        1.041459,  0.328716,  1.278342,  0.922431,  0.410572,  0.484038,  0.03024,   1.06846,   -0.929716, -0.221859,
        0.442939,  2.001421,  -0.564464, -0.87906,  -0.363287, 1.169272,  -0.035006, 1.524347,  -1.67253,  1.328523,
        1.234866,  -1.218666, 0.353582,  1.415758,  0.287919,  1.199701,  2.574887,  0.473932,  -0.080382, -0.571052},
       0.03461959700142556, false},
      {"all positive n 10", {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0}, 0.001953125, true},
  };
  for (const Case& c : cases) {
    const WilcoxonResult r = WilcoxonSignedRank(c.d);
    EXPECT_NEAR(r.p, c.p, 1e-12 * std::max(1.0, c.p)) << c.name;
    EXPECT_EQ(r.exact, c.exact) << c.name;
  }
}

TEST(Wilcoxon, TiesUseTheCorrectedNormalApproximation) {
  // |d| = 1, 1, 2, 3, 3, 3: average ranks 1.5, 1.5, 3, 5, 5, 5; W+ = 1.5 + 3 + 5 + 5 = 14.5.
  const WilcoxonResult r = WilcoxonSignedRank({1, -1, 2, 3, 3, -3});
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.w_plus, 14.5);
  const double var = (6.0 * 7 * 13 - 0.5 * (2 * 3 + 3 * 8)) / 24;  // tie groups of 2 and 3
  const double z = (std::min(14.5, 21 - 14.5) - 10.5) / std::sqrt(var);
  EXPECT_NEAR(r.p, std::erfc(std::fabs(z) / std::sqrt(2.0)), 1e-12);
}

TEST(Wilcoxon, NoDifferencesGiveNoPValue) {
  const WilcoxonResult r = WilcoxonSignedRank({0, 0, 0});
  EXPECT_EQ(r.n, 0);
  EXPECT_TRUE(std::isnan(r.p));
}

// Where Debian's python3-scipy is installed, random samples against it as well.
TEST(Wilcoxon, MatchesScipyOnRandomSamplesWhereInstalled) {
  if (test::RunCommand("/usr/bin/python3 -c 'import scipy.stats'").exit_code != 0)
    GTEST_SKIP() << "python3-scipy is not installed: the stored scipy values above still ran";
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.2, 1.0);
  std::ostringstream script;
  script << "import warnings\nwarnings.simplefilter('ignore')\nfrom scipy.stats import wilcoxon\n";
  std::vector<std::vector<double>> samples;
  for (int k = 0; k < 40; ++k) {
    const int n = 5 + k * 2;  // 5 .. 83: exact and approximate
    std::vector<double> d;
    for (int i = 0; i < n; ++i) d.push_back(std::round(g(rng) * 1e6) / 1e6);
    // Some with a zero, where every scipy uses the normal approximation
    // (n > 50; later scipys than bookworm's 1.10 treat zeros at small n otherwise).
    if (k % 7 == 3 && n > 50) d[0] = 0;
    samples.push_back(d);
    script << "print(repr(float(wilcoxon([";
    for (double x : d) {
      char b[40];
      std::snprintf(b, sizeof b, "%.17g,", x);
      script << b;
    }
    script << "]).pvalue)))\n";
  }
  test::TempDir dir;
  test::WriteText(dir.File("w.py"), script.str());
  const auto r = test::RunCommand("/usr/bin/python3 " + dir.File("w.py"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream in(r.output);
  for (const auto& d : samples) {
    double p = 0;
    ASSERT_TRUE(in >> p) << r.output;
    EXPECT_NEAR(WilcoxonSignedRank(d).p, p, 1e-9 * std::max(1e-3, p)) << "n " << d.size();
  }
}

TEST(StudentT, MatchesThePublishedQuantiles) {
  EXPECT_NEAR(StudentTQuantile(0.95, 1), 12.7062047, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.95, 9), 2.2621572, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.95, 29), 2.0452296, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.99, 19), 2.8609346, 1e-6);
  EXPECT_TRUE(std::isnan(StudentTQuantile(0.95, 0)));
}

TEST(PairedComparison, IntervalAndCountsInAClosedFormCase) {
  // Differences 1, 2, 3, 4 (variant - baseline): mean 2.5, s = sqrt(5/3), half width t_{0.975,3} s / 2.
  const PairedComparison c = ComparePaired({2, 4, 6, 8}, {1, 2, 3, 4}, 0.95);
  EXPECT_EQ(c.n, 4);
  EXPECT_DOUBLE_EQ(c.mean_difference, 2.5);
  const double half = 3.1824463 * std::sqrt(5.0 / 3.0) / 2;
  EXPECT_NEAR(c.ci_low, 2.5 - half, 1e-6);
  EXPECT_NEAR(c.ci_high, 2.5 + half, 1e-6);
  EXPECT_EQ(c.better, 0);
  EXPECT_NEAR(c.wilcoxon.p, 0.125, 1e-15);  // exact, n 4, all positive: 2 / 16

  const PairedComparison b = ComparePaired({0.5, 1.0, NAN}, {1.0, 0.8, 2.0}, 0.95);  // a failed run is left out
  EXPECT_EQ(b.n, 2);
  EXPECT_EQ(b.better, 1);
  const PairedComparison one = ComparePaired({1}, {2}, 0.95);
  EXPECT_EQ(one.n, 1);
  EXPECT_TRUE(std::isnan(one.ci_low));
}

}  // namespace
}  // namespace kestrel
