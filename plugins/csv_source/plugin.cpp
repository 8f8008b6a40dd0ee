#include "csv_source.hpp"
#include "kestrel/plugin.hpp"

namespace {

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "csv";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kDataSource;
  d.summary = "one CSV file per topic (header row; stamp column t [s] or t_ns [ns]), merged in time order";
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
