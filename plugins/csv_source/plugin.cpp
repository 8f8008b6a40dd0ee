#include "csv_source.hpp"
#include "kestrel/plugin.hpp"

namespace {

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "csv";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kDataSource;
  d.summary = "one CSV file per topic (header row; stamp column t [s] or t_ns [ns]), merged in time order";
  d.description = R"(Each topic is one CSV file with a header row and one measurement per row.

- The stamp column is `t`, `time` or `stamp` (seconds, decimal; parsed exactly to the
  nanosecond) or `t_ns`, `time_ns`, `stamp_ns` (integer nanoseconds).
- The value columns are named after the type's fields (`imu`: ax ay az wx wy wz;
  `position`: x y z; `pose`: x y z qx qy qz qw; `velocity`: vx vy vz; `range`: range;
  `scalar`, `flag`: value; `mode`: a text column `mode`), or listed in `columns:`.
  Other columns are ignored.
- Blank lines and lines starting with `#` are skipped.
- Errors name the file and line: stamps that do not increase, NaN or Inf, short or long
  rows, rows over 1 MiB (1,048,576 bytes), text where a number belongs (shown with control
  bytes as `\xNN`), an empty file, missing columns, a file that is not a regular file (a
  directory, FIFO or device: a FIFO would block the run).

Streams are merged in time order (k-way merge, one row of look-ahead per file), so files of
any length are read in constant memory.)";
  std::vector<std::string> types;
  for (const auto& t : kestrel::MeasurementTypes()) types.push_back(t.name);
  kestrel::ParamSchema topic;
  topic.String("file", "CSV file, relative to dir");
  topic.Enum("type", types, "measurement type of the rows (docs/pipeline.md lists the fields)");
  topic.StringList("columns", "value column names in type field order (default: the type's field names)").Optional();
  d.schema.Path("dir", "folder holding the CSV files (relative to the pipeline file)").Default(".");
  d.schema.Map("topics", topic, "topic name -> {file, type, columns}");
  d.make_source = [](const kestrel::SourceSetup& s) { return std::make_unique<kestrel::csv::CsvSource>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
