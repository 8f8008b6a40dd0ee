// The study's tables from a set of runs: per variant, the RMS and the max of
// the position error per axis (N, E, D or x, y, z) and in 3D, and of roll,
// pitch and yaw, as mean (and standard deviation over seeds).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace kestrel {

/// Column order of every table: three axes, 3D, roll, pitch, yaw.
constexpr int kMetricColumns = 7;

struct RunMetrics {
  std::string variant;
  long seed = 0;
  bool ok = false;
  std::array<double, kMetricColumns> rms{};
  std::array<double, kMetricColumns> max{};
};

/// Reads a run's summary.json (metrics of `body`); ok = false when absent.
/// frame "ned": N = y, E = x, D = -z of an ENU world (magnitudes: RMS and
/// max |e| are the same for an axis and its negation).
RunMetrics ReadRunMetrics(const std::string& summary_json, const std::string& body, const std::string& frame);

struct TableSet {
  std::string markdown, csv, latex;
};

/// `which` is "rms" or "max". Rows in `variants` order; mean ± std when a
/// variant has more than one successful seed.
TableSet MakeTables(const std::vector<RunMetrics>& runs, const std::vector<std::string>& variants,
                    const std::string& which, const std::string& frame, const std::string& title);

/// Paired comparison of every variant with `baseline` over the seeds where
/// both succeeded (experiment/paired_statistics.hpp): per column the mean of
/// (variant - baseline), its `confidence` interval, the Wilcoxon signed-rank
/// p-value and "better on k of n seeds" (lower error is better).
TableSet MakePairedTables(const std::vector<RunMetrics>& runs, const std::vector<std::string>& variants,
                          const std::string& baseline, const std::string& which, const std::string& frame,
                          double confidence);

/// One CSV row per run (variant, seed, status, every RMS then every max).
std::string RunMetricsCsv(const std::vector<RunMetrics>& runs, const std::string& frame);

}  // namespace kestrel
