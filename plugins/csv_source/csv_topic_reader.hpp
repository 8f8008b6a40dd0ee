// Reads one topic's CSV file: a header row, then one measurement per row.
//
// The stamp is the column named t, time or stamp (seconds, decimal; parsed
// exactly to nanoseconds) or t_ns, time_ns or stamp_ns (integer nanoseconds),
// or the column and unit given in the topic's `stamp:`; `time_offset_s` is
// added to it. Values are multiplied by their column's unit factor (SI).
// The value columns are the measurement type's field names (or `columns:`);
// a text-valued type (mode) reads its label column (named after the type's
// label field, e.g. `mode`) as text.
// Other columns are ignored. Lines starting with '#' and blank lines are skipped.
// With an id column, each row's id (text) goes into Measurement::id; `ids` keeps
// only the rows of those ids (one file, several topics). Rows of one stamp form
// a group; the duplicate policy applies per id within it, so ranges to several
// anchors at one stamp are not duplicates.
// Errors name the file and line: non-increasing stamps, NaN/Inf, short rows,
// unparsable numbers, an empty file, missing columns.
#pragma once

#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/measurement.hpp"

namespace kestrel::csv {

class TopicReader {
 public:
  /// The longest row read (bytes, without the newline).
  static constexpr std::size_t kMaxLineBytes = 1 << 20;

  struct Options {
    std::vector<std::string> columns;  ///< value columns, in field order
    std::vector<double> scale;         ///< per value column: factor to SI (empty: 1)
    std::string stamp_column;          ///< empty: t/time/stamp or t_ns/time_ns/stamp_ns
    int stamp_digits = 9;              ///< with stamp_column: 9 s, 6 ms, 3 us, 0 ns
    Time offset = 0;                   ///< added to every stamp
    /// Orientation from three angle columns (about x, y, z): "zyx" R = Rz Ry Rx
    /// (roll, pitch, yaw; aerospace, Xsens), "xyz" R = Rx Ry Rz; "" none.
    std::string euler;
    /// Rows with the stamp of the row before: "error", "drop_exact" (an exact copy is
    /// dropped; other values are an error) or "keep_last" (the later row replaces it).
    std::string duplicates = "error";
    std::string id_column;       ///< text column whose value is Measurement::id ("" none)
    std::vector<std::string> ids;  ///< with id_column: keep only these ids (empty: all)
  };
  /// The most rows one stamp may have (a bound on the group held in memory).
  static constexpr std::size_t kMaxRowsPerStamp = 100000;
  TopicReader(std::string topic, std::string type, std::string path, Options options);
  /// The next row as a measurement, or nullopt at the end of the file.
  std::optional<Measurement> Next();
  /// Rows left out by the duplicate policy, by reason.
  const std::map<std::string, long>& dropped() const { return dropped_; }
  const std::string& path() const { return path_; }

 private:
  struct Row {
    Measurement m;
    long line = 0;
    std::string stamp_text;  ///< the stamp as written
  };
  [[noreturn]] void Fail(const std::string& what) const { FailAt(line_no_, what); }
  [[noreturn]] void FailAt(long line, const std::string& what) const;
  std::optional<Row> ParseRow();  ///< the next kept row, without the order check
  bool ReadLine(std::string* line);
  /// Reads the rows of the next stamp into ready_, applying the duplicate policy.
  void ReadGroup();
  std::string OrderError(const Row& row, Time previous, bool same, bool exact) const;

  std::string topic_, type_, path_;
  std::ifstream in_;
  long line_no_ = 0;
  Options options_;
  int stamp_digits_ = 9;  ///< of the stamp column: 9 seconds ... 0 nanoseconds
  int stamp_col_ = -1;
  std::vector<int> value_cols_;
  int label_col_ = -1;  ///< text column (type mode), or -1
  int id_col_ = -1;     ///< Options::id_column, or -1
  std::vector<std::string> ids_seen_;  ///< the first ids met (for an error naming them)
  std::vector<std::string> header_;
  bool started_ = false;
  std::optional<Row> ahead_;          ///< the first row of the next stamp
  std::vector<Measurement> ready_;    ///< the current stamp's rows, delivered from next_ready_
  std::size_t next_ready_ = 0;
  std::map<std::string, long> dropped_;
  long rows_ = 0;
};

}  // namespace kestrel::csv
