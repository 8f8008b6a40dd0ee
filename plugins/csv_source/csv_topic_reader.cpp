#include "csv_topic_reader.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "kestrel/error.hpp"

namespace kestrel::csv {

namespace {
std::string Trim(const std::string& s) {
  std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  std::size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}
std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    std::size_t comma = line.find(',', start);
    out.push_back(Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}
std::string JoinPrintable(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + Printable(s);
  return out;
}
}  // namespace

TopicReader::TopicReader(std::string topic, std::string type, std::string path, Options options)
    : topic_(std::move(topic)), type_(std::move(type)), path_(std::move(path)), options_(std::move(options)), in_(path_) {
  if (!in_) throw DataError(path_ + ": cannot open the CSV file of topic '" + topic_ + "'");
  std::string line;
  if (!ReadLine(&line)) Fail("the file is empty (expected a header row)");
  header_ = Split(line);
  auto have = [&] { return JoinPrintable(header_); };
  if (!options_.stamp_column.empty()) {
    for (std::size_t i = 0; i < header_.size(); ++i)
      if (header_[i] == options_.stamp_column) stamp_col_ = static_cast<int>(i);
    if (stamp_col_ < 0)
      Fail("no stamp column " + Printable(options_.stamp_column) + " (stamp.column); the header has: " + have());
    stamp_digits_ = options_.stamp_digits;
  } else {
    for (std::size_t i = 0; i < header_.size(); ++i) {
      const std::string& h = header_[i];
      const bool seconds = h == "t" || h == "time" || h == "stamp";
      const bool nanos = h == "t_ns" || h == "time_ns" || h == "stamp_ns";
      if (!seconds && !nanos) continue;
      if (stamp_col_ >= 0)
        Fail("two stamp columns (" + Printable(header_[stamp_col_]) + " and " + Printable(h) +
             "); keep one, or name it in stamp.column");
      stamp_col_ = static_cast<int>(i);
      stamp_digits_ = nanos ? 0 : 9;
    }
    if (stamp_col_ < 0)
      Fail("no stamp column in the header (expected t, time or stamp in seconds, or t_ns, time_ns or stamp_ns in "
           "nanoseconds, or name it with stamp: {column: ..., unit: s|ms|us|ns}); the header has: " + have());
  }
  const std::vector<std::string>& columns = options_.columns;
  std::string missing;
  for (const auto& c : columns) {
    int found = -1;
    for (std::size_t i = 0; i < header_.size(); ++i)
      if (header_[i] == c) found = static_cast<int>(i);
    if (found < 0) missing += (missing.empty() ? "" : ", ") + c;
    value_cols_.push_back(found);
  }
  if (const MeasurementType* mt = FindMeasurementType(type_); mt && !mt->label_field.empty()) {
    for (std::size_t i = 0; i < header_.size(); ++i)
      if (header_[i] == mt->label_field) label_col_ = static_cast<int>(i);
    if (label_col_ < 0) missing += (missing.empty() ? "" : ", ") + mt->label_field;
  }
  if (!options_.id_column.empty()) {
    for (std::size_t i = 0; i < header_.size(); ++i)
      if (header_[i] == options_.id_column) id_col_ = static_cast<int>(i);
    if (id_col_ < 0) missing += (missing.empty() ? "" : ", ") + options_.id_column + " (id_column)";
  }
  if (!missing.empty()) Fail("missing column(s) " + missing + " for type " + type_ + "; the header has: " + have());
}

void TopicReader::FailAt(long line, const std::string& what) const {
  throw DataError(path_ + ":" + std::to_string(line) + ": topic '" + topic_ + "': " + what);
}

bool TopicReader::ReadLine(std::string* line) {
  // Bounded: a row longer than kMaxLineBytes is an error naming its line, not
  // a string as long as the file (a 1 GB row of commas ended in bad_alloc).
  std::streambuf* sb = in_.rdbuf();
  while (true) {
    line->clear();
    int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) return false;
    ++line_no_;
    while (c != std::char_traits<char>::eof() && c != '\n') {
      if (line->size() >= kMaxLineBytes)
        Fail("line longer than " + std::to_string(kMaxLineBytes) + " bytes: not a CSV row");
      line->push_back(static_cast<char>(c));
      c = sb->sbumpc();
    }
    std::string t = Trim(*line);
    if (t.empty() || t[0] == '#') continue;
    return true;
  }
}

std::optional<Measurement> TopicReader::Next() {
  if (next_ready_ == ready_.size()) ReadGroup();
  if (next_ready_ == ready_.size()) return std::nullopt;
  return std::move(ready_[next_ready_++]);
}

std::string TopicReader::OrderError(const Row& row, Time previous, bool same, bool exact) const {
  const bool converted = options_.offset != 0 || stamp_digits_ != 9;  // say it in the same unit as the previous
  return "stamp " + Printable(row.stamp_text) + (converted ? " (" + FormatSeconds(row.m.stamp) + " s)" : std::string()) +
         (id_col_ >= 0 ? " of id " + Printable(row.m.id) : std::string()) + " is not after the previous row's (" +
         FormatSeconds(previous) + " s)" + (id_col_ >= 0 && same ? " of that id" : "") + ": stamps must increase" +
         (!same ? std::string()
                : exact ? " (an exact duplicate row: duplicates: drop_exact drops such rows, keep_last keeps the last)"
                        : " (the same stamp with other values: duplicates: keep_last keeps the last row)");
}

void TopicReader::ReadGroup() {
  ready_.clear();
  next_ready_ = 0;
  if (!started_) {
    started_ = true;
    ahead_ = ParseRow();
  }
  if (!ahead_) return;
  // All rows of one stamp; the next stamp must be later.
  std::vector<Row> group;
  group.push_back(std::move(*ahead_));
  const Time stamp = group.front().m.stamp;
  while ((ahead_ = ParseRow()) && ahead_->m.stamp == stamp) {
    if (group.size() == kMaxRowsPerStamp)
      Fail("more than " + std::to_string(kMaxRowsPerStamp) + " rows with the stamp " + Printable(ahead_->stamp_text));
    group.push_back(std::move(*ahead_));
  }
  if (ahead_ && ahead_->m.stamp < stamp) FailAt(ahead_->line, OrderError(*ahead_, stamp, false, false));
  // The duplicate policy, per id: the first row of an id keeps its place in the
  // delivery order; keep_last gives that place the id's last row.
  std::vector<std::size_t> kept;         // indices into group, in delivery order
  std::map<std::string, std::size_t> slot;  // id -> index into kept
  for (std::size_t i = 0; i < group.size(); ++i) {
    const Row& row = group[i];
    const auto [it, is_new] = slot.emplace(row.m.id, kept.size());
    if (is_new) {
      kept.push_back(i);
      continue;
    }
    const std::size_t k = it->second;
    const Row& first = group[kept[k]];
    const bool exact = row.m.values == first.m.values && row.m.label == first.m.label;
    if (options_.duplicates == "drop_exact" && exact) {
      ++dropped_["exact duplicate row (duplicates: drop_exact)"];
    } else if (options_.duplicates == "keep_last") {
      ++dropped_["duplicated stamp, an earlier row replaced (duplicates: keep_last)"];
      kept[k] = i;
    } else {
      FailAt(row.line, OrderError(row, stamp, true, exact));
    }
  }
  for (std::size_t i : kept) ready_.push_back(std::move(group[i].m));
}

std::optional<TopicReader::Row> TopicReader::ParseRow() {
  std::string line;
  std::vector<std::string> f;
  while (true) {
    if (!ReadLine(&line)) {
      if (rows_ == 0 && !options_.ids.empty()) {
        Fail("no rows of the id(s) this topic keeps (ids: [" + JoinPrintable(options_.ids) + "]) in column " +
             Printable(options_.id_column) +
             (ids_seen_.empty() ? std::string("; the file has no data rows")
                                : "; the ids in the file: " + JoinPrintable(ids_seen_)));
      }
      if (rows_ == 0) Fail("the file has a header but no data rows");
      return std::nullopt;
    }
    f = Split(line);
    if (id_col_ < 0 || options_.ids.empty() || f.size() <= static_cast<std::size_t>(id_col_)) break;
    const std::string& id = f[id_col_];
    if (ids_seen_.size() < 32 && std::find(ids_seen_.begin(), ids_seen_.end(), id) == ids_seen_.end())
      ids_seen_.push_back(id);
    if (std::find(options_.ids.begin(), options_.ids.end(), id) != options_.ids.end()) break;
  }
  if (f.size() < header_.size())
    Fail("short row: " + std::to_string(f.size()) + " fields, the header has " + std::to_string(header_.size()));
  if (f.size() > header_.size())
    Fail("long row: " + std::to_string(f.size()) + " fields, the header has " + std::to_string(header_.size()));
  Measurement m;
  m.topic = topic_;
  m.type = type_;
  m.origin = path_ + ":" + std::to_string(line_no_);
  const bool integer_ns = stamp_digits_ == 0 && options_.stamp_column.empty();
  std::optional<Time> stamp =
      integer_ns ? ParseNanoseconds(f[stamp_col_]) : ParseDecimalTime(f[stamp_col_], stamp_digits_);
  static const char* const kUnitNames[] = {"nanoseconds", "", "", "microseconds", "", "", "milliseconds", "", "", "seconds"};
  if (!stamp)
    Fail("column " + Printable(header_[stamp_col_]) + ": '" + Printable(f[stamp_col_]) + "' is not a valid stamp (expected " +
         (integer_ns ? std::string("an integer number of nanoseconds") : std::string("a number of ") + kUnitNames[stamp_digits_]) +
         " within int64 nanoseconds, |t| <= 9223372036.854775807 s)");
  if (options_.offset != 0) {
    Time shifted = 0;
    if (__builtin_add_overflow(*stamp, options_.offset, &shifted))
      Fail("stamp " + Printable(f[stamp_col_]) + " plus time_offset_s is past int64 nanoseconds");
    stamp = shifted;
  }
  Row row;
  row.line = line_no_;
  row.stamp_text = f[stamp_col_];
  m.stamp = *stamp;
  m.values.resize(static_cast<Eigen::Index>(value_cols_.size()));
  for (std::size_t k = 0; k < value_cols_.size(); ++k) {
    const std::string& s = f[value_cols_[k]];
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size())
      Fail("column " + Printable(header_[value_cols_[k]]) + ": '" + Printable(s) + "' is not a number");
    if (!std::isfinite(v))
      Fail("column " + Printable(header_[value_cols_[k]]) + ": value is " + Printable(s) + " (NaN/Inf not allowed)");
    m.values[static_cast<Eigen::Index>(k)] = options_.scale.empty() ? v : v * options_.scale[k];
  }
  if (!options_.euler.empty()) {
    const Eigen::AngleAxisd x(m.values[0], Eigen::Vector3d::UnitX()), y(m.values[1], Eigen::Vector3d::UnitY()),
        z(m.values[2], Eigen::Vector3d::UnitZ());
    const Eigen::Quaterniond q = options_.euler == "zyx" ? Eigen::Quaterniond(z * y * x) : Eigen::Quaterniond(x * y * z);
    m.values.resize(4);
    m.values << q.x(), q.y(), q.z(), q.w();
  }
  if (label_col_ >= 0) m.label = f[label_col_];
  if (id_col_ >= 0) {
    m.id = f[id_col_];
    if (m.id.empty()) Fail("column " + Printable(options_.id_column) + " (id_column): the id is empty");
  }
  ++rows_;
  row.m = std::move(m);
  return row;
}

}  // namespace kestrel::csv
