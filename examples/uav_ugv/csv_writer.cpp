#include "csv_writer.hpp"

#include <set>

#include "io/atomic_file.hpp"
#include "kestrel/error.hpp"

namespace kestrel::sim {

namespace {

const char* Header(StreamKind kind) {
  switch (kind) {
    case StreamKind::kImu: return "t,ax,ay,az,wx,wy,wz\n";
    case StreamKind::kPose: return "t,x,y,z,qx,qy,qz,qw\n";
    case StreamKind::kOdometry: return "t,x,y,z\n";
    case StreamKind::kPosition: return "t,x,y,z\n";
    case StreamKind::kRange: return "t,range\n";
    case StreamKind::kVelocity: return "t,vx,vy,vz\n";
    case StreamKind::kFlag: return "t,value\n";
    case StreamKind::kBias: return "t,bax,bay,baz,bgx,bgy,bgz\n";
  }
  return "";
}

// Appends ",v" for values[from, to), each as the shortest decimal that reads
// back as the same double: a CSV run sees exactly the values the bag holds.
void AppendValues(const Eigen::VectorXd& v, int from, int to, std::string* out) {
  for (int k = from; k < to; ++k) *out += "," + ShortestDecimal(v[k]);
}

// One row without the stamp, in the layout of csv_writer.hpp.
void AppendRow(StreamKind kind, const Eigen::VectorXd& v, std::string* out) {
  switch (kind) {
    case StreamKind::kOdometry: AppendValues(v, 0, 3, out); break;  // position columns only
    case StreamKind::kFlag: *out += v[0] != 0.0 ? ",1" : ",0"; break;
    default: AppendValues(v, 0, static_cast<int>(v.size()), out);
  }
  *out += '\n';
}

std::string StreamText(const SimStream& s) {
  std::string text = Header(s.kind);
  text.reserve(s.stamps.size() * (12 + 16 * static_cast<std::size_t>(ValueCount(s.kind))));
  for (std::size_t i = 0; i < s.stamps.size(); ++i) {
    text += FormatSeconds(s.stamps[i]);
    AppendRow(s.kind, s.values[i], &text);
  }
  return text;
}

std::string IntervalsText(const SimIntervals& a, const std::string& file) {
  std::string text = "t_start,t_end\n";
  for (std::size_t i = 0; i < a.intervals.size(); ++i) {
    const auto& [t0, t1] = a.intervals[i];
    if (t1 < t0)
      throw Error(file + ": interval " + std::to_string(i) + " ends (" + FormatSeconds(t1) +
                  " s) before it starts (" + FormatSeconds(t0) + " s)");
    text += FormatSeconds(t0) + "," + FormatSeconds(t1) + "\n";
  }
  return text;
}

}  // namespace

void WriteCsv(const SimData& data, const std::string& dir) {
  // Check everything (and name clashes) before the first file is written.
  std::set<std::string> names;
  auto file_of = [&](const std::string& name) {
    const std::string file = dir + "/" + name + ".csv";
    if (name.empty()) throw Error(file + ": a stream or annotation has an empty name");
    if (!names.insert(name).second) throw Error(file + ": two streams or annotations are both named '" + name + "'");
    return file;
  };
  std::vector<std::pair<std::string, const SimStream*>> streams;
  for (const SimStream& s : data.streams) {
    if (!s.in_csv) continue;
    streams.emplace_back(file_of(s.name), &s);
    CheckStream(s, streams.back().first);
  }
  std::vector<std::pair<std::string, std::string>> annotations;  // file, text
  for (const SimIntervals& a : data.annotations) {
    const std::string file = file_of(a.name);
    annotations.emplace_back(file, IntervalsText(a, file));
  }

  EnsureDirectory(dir);
  // Stream texts are built one at a time (the IMU file of a one-hour run is ~80 MB).
  for (const auto& [file, s] : streams) WriteFileAtomically(file, StreamText(*s));
  for (const auto& [file, text] : annotations) WriteFileAtomically(file, text);
}

}  // namespace kestrel::sim
