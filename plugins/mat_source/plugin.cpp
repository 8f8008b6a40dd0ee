#include "kestrel/plugin.hpp"
#include "reader_loader.hpp"

namespace {

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "mat";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kDataSource;
  d.summary = "named variables of a MATLAB .mat file (v5, v7.3; libmatio) as topics, stamped by a time variable";
  d.description = R"(Reads numeric variables of a MATLAB `.mat` file (libmatio: v4, v5 and the HDF5-based
v7.3) and delivers them as topics, merged in stamp order (equal stamps in topic name order).

```yaml
data:
  source: mat
  file: trial.mat            # relative to the pipeline file
  time: ts                   # the stamps (s): one row or one column, N values
  topics:
    /imu:   {variable: imu, type: imu}                 # N x 6 (or 6 x N)
    /vicon: {variable: gt, type: position}
    /zv:    {variable: zv_vicon_opt, type: flag}        # 1 x N, integers are fine
    /acc_z: {variable: imu, type: scalar, columns: [2]} # pick columns (0-based)
```

Sample `i` of a topic is row `i` (or column `i`) of its variable, stamped `time[i] +
time_offset_s`. A variable must be a real 2-D numeric array (any numeric class; logical and
integer arrays are converted to double) with one dimension equal to the number of stamps;
`columns` selects the type's fields from a wider one. The whole variables are read at
start-up (the .mat format has no streaming reads), so memory is the file's numeric data.

Errors name the file and the variable: a missing variable (the file's variables and shapes
are listed), a variable that is not a 2-D numeric array (a struct, cell or char array), a
shape that does not fit the stamps or the type, a column out of range, NaN or Inf, stamps
that do not increase.)";
  std::vector<std::string> types;
  for (const auto& t : kestrel::MeasurementTypes())
    if (t.label_field.empty()) types.push_back(t.name);
  kestrel::ParamSchema topic;
  topic.String("variable", "the variable holding the samples");
  topic.Enum("type", types, "Kestrel measurement type");
  topic.String("time", "this topic's time variable (default: the source's `time`)").Optional();
  topic.Vector("columns", 0, "", "0-based columns (or rows) of the variable to read, in field order").Optional();
  topic.Double("time_offset_s", "s", "added to every stamp of this topic").Default(0.0).Min(-1e6).Max(1e6);
  d.schema.Path("file", "the .mat file (relative to the pipeline file)");
  d.schema.String("time", "the variable holding the stamps in seconds (one row or column)").Optional();
  d.schema.Map("topics", topic, "topic name -> {variable, type, time, columns, time_offset_s}");
  d.make_source = [](const kestrel::SourceSetup& s) { return std::make_unique<kestrel::mat_source::DeferredMatSource>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
