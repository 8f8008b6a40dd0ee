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
- `stamp: {column: <name>, unit: s|ms|us|ns}` names another stamp column and its unit
  (decimal numbers, parsed exactly); `time_offset_s` is added to every stamp of the topic.
- The value columns are named after the type's fields (`imu`: ax ay az wx wy wz;
  `position`: x y z; `pose`: x y z qx qy qz qw; `velocity`: vx vy vz; `range`: range;
  `scalar`, `flag`: value; `mode`: a text column `mode`), or listed in `columns:`.
  Other columns are ignored. `units:` (one per column, or one for all) converts them
  to the type's SI units: `[g, g, g, deg/s, deg/s, deg/s]` for an IMU logging in g and
  deg/s; a unit the field cannot take (deg/s for an accelerometer column) is an error.
- `orientation` from Euler angles: `type: orientation, euler: zyx, columns: [Euler_X, Euler_Y,
  Euler_Z], units: deg` reads the angles about x, y and z and delivers the quaternion of
  `R = Rz(z) Ry(y) Rx(x)` (`zyx`: roll, pitch, yaw, the aerospace and Xsens convention) or
  `R = Rx Ry Rz` (`xyz`). Quaternion columns need no `euler` (`columns: [qx, qy, qz, qw]`).
- Duplicates: a row with the stamp of the row before is an error, unless the topic says
  `duplicates: drop_exact` (an exact copy is dropped; the same stamp with other values is
  still an error) or `duplicates: keep_last` (the later row replaces the earlier). What is
  dropped is counted per topic under `data_dropped` in summary.json.
- One file, several sensors: `id_column: anchor` reads that column as text into each
  measurement's id (e.g. the UWB anchor of a range; uwb_range's `anchors:` table is keyed
  by it), and `ids: [A1, A2]` keeps only those ids' rows, so one file can feed several
  topics (one per id or group of ids; each reads the file on its own). Rows of one stamp
  with different ids are not duplicates: stamps must increase per id and may not go back
  in the file, and the duplicate policy applies per id. A topic whose ids never occur is
  an error naming the ids found.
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
  topic.StringList("units", "units of the value columns in field order, or one for all: values are converted to the "
                   "type's SI units (imu: m/s^2, g, mg and rad/s, deg/s; position, range: m, cm, mm, km, ft; "
                   "velocity: m/s, cm/s, mm/s, km/h; pose quaternions: 1; scalar: any of these, to its SI unit)")
      .Optional();
  topic.Enum("euler", {"zyx", "xyz"}, "type orientation from three angle columns (columns: [about x, about y, about z], "
             "units: deg or rad): zyx R = Rz(z) Ry(y) Rx(x) (roll, pitch, yaw: aerospace, Xsens), xyz R = Rx Ry Rz")
      .Optional();
  topic.Enum("duplicates", {"error", "drop_exact", "keep_last"},
             "a row with the previous row's stamp: an error; dropped if it is an exact copy (other values stay an "
             "error); or it replaces the earlier row. Dropped rows are counted in summary.json (data_dropped)")
      .Default("error");
  topic.String("id_column", "text column whose value is each measurement's id (the anchor, sensor or link it "
               "comes from), e.g. for uwb_range's anchors table").Optional();
  topic.StringList("ids", "with id_column: keep only the rows of these ids (one file, several topics)").Optional();
  kestrel::ParamSchema stamp;
  stamp.String("column", "header name of the stamp column");
  stamp.Enum("unit", {"s", "ms", "us", "ns"}, "unit of the stamps (decimal numbers, parsed exactly)").Default("s");
  topic.Struct("stamp", stamp, "the stamp column and its unit (default: t, time or stamp in s; t_ns, time_ns or "
               "stamp_ns in ns)").Optional();
  topic.Double("time_offset_s", "s", "added to every stamp of the topic: a sensor clock 0.3 s behind the IMU's "
               "needs 0.3").Default(0.0).Min(-1e6).Max(1e6);
  d.schema.Path("dir", "folder holding the CSV files (relative to the pipeline file)").Default(".");
  d.schema.Map("topics", topic, "topic name -> {file, type, columns, units, euler, duplicates, id_column, ids, stamp, time_offset_s}");
  d.make_source = [](const kestrel::SourceSetup& s) { return std::make_unique<kestrel::csv::CsvSource>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
