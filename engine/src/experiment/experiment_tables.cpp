#include "experiment/experiment_tables.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "experiment/paired_statistics.hpp"

namespace kestrel {
using nlohmann::json;

namespace {

std::vector<std::string> Headers(const std::string& frame) {
  if (frame == "ned") return {"N (m)", "E (m)", "D (m)", "3D (m)", "roll (rad)", "pitch (rad)", "yaw (rad)"};
  return {"x (m)", "y (m)", "z (m)", "3D (m)", "roll (rad)", "pitch (rad)", "yaw (rad)"};
}
std::vector<std::string> Keys(const std::string& frame) {
  if (frame == "ned") return {"N", "E", "D", "3D", "roll", "pitch", "yaw"};
  return {"x", "y", "z", "3D", "roll", "pitch", "yaw"};
}

std::string Fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

struct Cell {
  double mean = 0, std = 0;
  int n = 0;
};

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '_' || c == '&' || c == '%' || c == '#') o += '\\';
    o += c;
  }
  return o;
}

// "| title | n | h1 | ... |" and its rule: the head of every Markdown table.
std::string MarkdownHead(const std::string& title, const std::vector<std::string>& headers) {
  std::string md = "| " + title + " | n |";
  for (const auto& h : headers) md += " " + h + " |";
  md += "\n|---|---|";
  for (std::size_t i = 0; i < headers.size(); ++i) md += "---|";
  return md + "\n";
}

// " & h1 & ... \\ \midrule": the column heads after "Measurement updates".
std::string LatexHeads(const std::vector<std::string>& headers) {
  std::string tex;
  for (const auto& h : headers) tex += " & " + h;
  return tex + " \\\\\n\\midrule\n";
}

std::string Fmt4(double v) {
  if (!std::isfinite(v)) return "--";
  char b[32];
  std::snprintf(b, sizeof b, "%+.4f", v);
  return b;
}

std::string FmtP(double p) {
  if (!std::isfinite(p)) return "--";
  if (p < 0.001) return "<0.001";
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", p);
  return b;
}

}  // namespace

RunMetrics ReadRunMetrics(const std::string& path, const std::string& body, const std::string& frame) {
  RunMetrics r;
  std::ifstream in(path);
  if (!in) return r;
  json s;
  try {
    s = json::parse(in);
  } catch (const json::exception&) {
    return r;
  }
  if (!s.contains("bodies") || !s["bodies"].contains(body) || !s["bodies"][body].contains("metrics")) return r;
  const json& m = s["bodies"][body]["metrics"];
  if (!m.contains("position_m") || !m.contains("attitude_rad")) return r;
  const json& p = m["position_m"];
  const json& a = m["attitude_rad"];
  const char* axes_ned[] = {"y", "x", "z"};
  const char* axes_enu[] = {"x", "y", "z"};
  const char** axes = frame == "ned" ? axes_ned : axes_enu;
  const json* cols[kMetricColumns] = {&p[axes[0]], &p[axes[1]], &p[axes[2]], &p["3d"], &a["roll"], &a["pitch"], &a["yaw"]};
  for (int i = 0; i < kMetricColumns; ++i) {
    r.rms[i] = (*cols[i])["rms"];
    r.max[i] = (*cols[i])["max"];
  }
  r.ok = true;
  return r;
}

TableSet MakeTables(const std::vector<RunMetrics>& runs, const std::vector<std::string>& variants,
                    const std::string& which, const std::string& frame, const std::string& title) {
  const auto headers = Headers(frame);
  const auto keys = Keys(frame);
  TableSet t;
  t.markdown = MarkdownHead(title, headers);
  t.csv = "variant,n";
  for (const auto& k : keys) t.csv += "," + k + "_mean," + k + "_std";
  t.csv += "\n";
  t.latex = "% " + title + " (mean, with the standard deviation over seeds in parentheses)\n"
            "\\begin{tabular}{l" + std::string(kMetricColumns, 'r') + "}\n\\toprule\nMeasurement updates";
  t.latex += LatexHeads(headers);
  for (const auto& v : variants) {
    Cell cells[kMetricColumns];
    int n = 0;
    for (const auto& r : runs)
      if (r.ok && r.variant == v) ++n;
    for (int i = 0; i < kMetricColumns; ++i) {
      double sum = 0, sum2 = 0;
      for (const auto& r : runs) {
        if (!r.ok || r.variant != v) continue;
        const double x = which == "max" ? r.max[i] : r.rms[i];
        sum += x;
        sum2 += x * x;
      }
      cells[i].n = n;
      if (n > 0) cells[i].mean = sum / n;
      if (n > 1) cells[i].std = std::sqrt(std::max(0.0, (sum2 - n * cells[i].mean * cells[i].mean) / (n - 1)));
    }
    t.markdown += "| " + v + " | " + std::to_string(n) + " |";
    t.csv += v + "," + std::to_string(n);
    t.latex += Escape(v);
    for (int i = 0; i < kMetricColumns; ++i) {
      const std::string mean = n ? Fmt(cells[i].mean) : "--";
      const std::string sd = n > 1 ? Fmt(cells[i].std) : "";
      t.markdown += " " + mean + (sd.empty() ? "" : " ± " + sd) + " |";
      t.csv += "," + (n ? Fmt(cells[i].mean) : std::string()) + "," + sd;
      t.latex += " & " + mean + (sd.empty() ? "" : " (" + sd + ")");
    }
    t.markdown += "\n";
    t.csv += "\n";
    t.latex += " \\\\\n";
  }
  t.latex += "\\bottomrule\n\\end{tabular}\n";
  return t;
}

TableSet MakePairedTables(const std::vector<RunMetrics>& runs, const std::vector<std::string>& variants,
                          const std::string& baseline, const std::string& which, const std::string& frame,
                          double confidence) {
  const auto headers = Headers(frame);
  const auto keys = Keys(frame);
  char level[16];
  std::snprintf(level, sizeof level, "%g %%", 100 * confidence);
  std::map<long, const RunMetrics*> base;
  for (const auto& r : runs)
    if (r.ok && r.variant == baseline) base[r.seed] = &r;
  const std::string title = std::string(which == "max" ? "max" : "RMS") + " error minus " + baseline + "'s, paired by seed";
  TableSet t;
  t.markdown = MarkdownHead(title, headers);
  t.csv = "variant,baseline,n";
  for (const auto& k : keys)
    t.csv += "," + k + "_diff_mean," + k + "_ci_low," + k + "_ci_high," + k + "_wilcoxon_p," + k + "_better";
  t.csv += "\n";
  t.latex = "% " + title + ": mean difference [" + level + " confidence interval], Wilcoxon signed-rank p-value,\n"
            "% seeds on which the variant is better (lower error) of the seeds paired\n"
            "\\begin{tabular}{l" + std::string(kMetricColumns, 'l') + "}\n\\toprule\nMeasurement updates";
  t.latex += LatexHeads(headers);
  for (const auto& v : variants) {
    if (v == baseline) continue;
    PairedComparison c[kMetricColumns];
    int n = 0;
    for (int i = 0; i < kMetricColumns; ++i) {
      std::vector<double> a, b;
      for (const auto& r : runs) {
        if (!r.ok || r.variant != v) continue;
        auto it = base.find(r.seed);
        if (it == base.end()) continue;
        a.push_back(which == "max" ? r.max[i] : r.rms[i]);
        b.push_back(which == "max" ? it->second->max[i] : it->second->rms[i]);
      }
      c[i] = ComparePaired(a, b, confidence);
      n = std::max(n, c[i].n);
    }
    t.markdown += "| " + v + " | " + std::to_string(n) + " |";
    t.csv += v + "," + baseline + "," + std::to_string(n);
    t.latex += Escape(v);
    for (int i = 0; i < kMetricColumns; ++i) {
      const std::string better = std::to_string(c[i].better) + "/" + std::to_string(c[i].n);
      const std::string ci = "[" + Fmt4(c[i].ci_low) + ", " + Fmt4(c[i].ci_high) + "]";
      if (c[i].n == 0) {
        t.markdown += " -- |";
        t.latex += " & --";
      } else {
        t.markdown += " " + Fmt4(c[i].mean_difference) + " " + ci + ", p " + FmtP(c[i].wilcoxon.p) + ", " + better + " |";
        auto math = [](double x) { return std::isfinite(x) ? "$" + Fmt4(x) + "$" : std::string("--"); };
        t.latex += " & " + math(c[i].mean_difference) + " [" + math(c[i].ci_low) + ", " + math(c[i].ci_high) + "], $p$ " +
                   (c[i].wilcoxon.p < 0.001 ? "$<$0.001" : FmtP(c[i].wilcoxon.p)) + ", " + better;
      }
      auto num = [](double x) { return std::isfinite(x) ? Fmt4(x) : std::string(); };
      char p[32] = "";
      if (std::isfinite(c[i].wilcoxon.p)) std::snprintf(p, sizeof p, "%.6g", c[i].wilcoxon.p);
      t.csv += "," + num(c[i].mean_difference) + "," + num(c[i].ci_low) + "," + num(c[i].ci_high) + "," + p + "," +
               (c[i].n ? std::to_string(c[i].better) : std::string());
    }
    t.markdown += "\n";
    t.csv += "\n";
    t.latex += " \\\\\n";
  }
  t.markdown += "\nEach cell: mean of (variant - " + baseline + ") over the paired seeds [" + level +
                " confidence interval, Student t], two-sided Wilcoxon signed-rank p-value, seeds on which the variant "
                "is better (lower) / seeds paired. Negative is better.\n";
  t.latex += "\\bottomrule\n\\end{tabular}\n";
  return t;
}

std::string RunMetricsCsv(const std::vector<RunMetrics>& runs, const std::string& frame) {
  const auto keys = Keys(frame);
  std::string csv = "variant,seed,status";
  for (const auto& k : keys) csv += "," + k + "_rms";
  for (const auto& k : keys) csv += "," + k + "_max";
  csv += "\n";
  for (const auto& r : runs) {
    csv += r.variant + "," + std::to_string(r.seed) + "," + (r.ok ? "ok" : "failed");
    // Six significant digits: the figures read these (an RMS of 0.002 rad at %.3f would plot in steps of 1 mrad).
    auto num = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%.6g", v);
      return std::string(b);
    };
    for (double v : r.rms) csv += "," + (r.ok ? num(v) : std::string());
    for (double v : r.max) csv += "," + (r.ok ? num(v) : std::string());
    csv += "\n";
  }
  return csv;
}

}  // namespace kestrel
