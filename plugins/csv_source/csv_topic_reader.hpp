// Reads one topic's CSV file: a header row, then one measurement per row.
//
// The stamp is the column named t, time or stamp (seconds, decimal; parsed
// exactly to nanoseconds) or t_ns, time_ns or stamp_ns (integer nanoseconds).
// The value columns are the measurement type's field names (or `columns:`);
// a text-valued type (mode) reads its label column (named after the type's
// label field, e.g. `mode`) as text.
// Other columns are ignored. Lines starting with '#' and blank lines are skipped.
// Errors name the file and line: non-increasing stamps, NaN/Inf, short rows,
// unparsable numbers, an empty file, missing columns.
#pragma once

#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/measurement.hpp"

namespace kestrel::csv {

class TopicReader {
 public:
  /// The longest row read (bytes, without the newline).
  static constexpr std::size_t kMaxLineBytes = 1 << 20;

  TopicReader(std::string topic, std::string type, std::string path,
              std::vector<std::string> columns);
  /// The next row as a measurement, or nullopt at the end of the file.
  std::optional<Measurement> Next();
  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void Fail(const std::string& what) const;
  bool ReadLine(std::string* line);

  std::string topic_, type_, path_;
  std::ifstream in_;
  long line_no_ = 0;
  bool stamp_in_ns_ = false;
  int stamp_col_ = -1;
  std::vector<int> value_cols_;
  int label_col_ = -1;  ///< text column (type mode), or -1
  std::vector<std::string> header_;
  std::optional<Time> last_stamp_;
  long rows_ = 0;
};

}  // namespace kestrel::csv
