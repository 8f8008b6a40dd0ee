#include "csv_source.hpp"

#include <filesystem>

#include "csv_units.hpp"

namespace kestrel::csv {

CsvSource::CsvSource(const SourceSetup& setup) {
  const Params& p = setup.params;
  const std::filesystem::path dir = p.String("dir");
  const auto& topics = p.Map("topics");
  if (topics.empty()) p.Fail("topics", "expected at least one topic: {<topic>: {file: <csv>, type: <type>}}");
  for (const auto& [name, tp] : topics) {
    const std::string& type = tp->String("type");
    const MeasurementType* mt = FindMeasurementType(type);
    const std::string euler = tp->Has("euler") ? tp->String("euler") : "";
    if (!euler.empty() && type != "orientation")
      tp->Fail("euler", "Euler angle columns give an orientation: type must be orientation, found " + type);
    if (!euler.empty() && !tp->Has("columns"))
      tp->Fail("euler", "name the three angle columns (x, y, z angles: roll, pitch, yaw) with columns: [...]");
    const std::size_t n_fields = euler.empty() ? mt->fields.size() : 3;
    std::vector<std::string> columns = tp->Has("columns") ? tp->StringList("columns") : mt->fields;
    if (columns.size() != n_fields)
      tp->Fail("columns", euler.empty() ? "type " + type + " has " + std::to_string(mt->fields.size()) +
                                              " fields, found " + std::to_string(columns.size()) + " column names"
                                        : "euler takes three angle columns (about x, y, z), found " +
                                              std::to_string(columns.size()));
    TopicReader::Options opt;
    opt.columns = columns;
    if (tp->Has("units")) {
      const std::vector<std::string> units = tp->StringList("units");
      if (units.size() != 1 && units.size() != columns.size())
        tp->Fail("units", "give one unit for every value column (" + std::to_string(columns.size()) +
                              ", in field order) or one for all; found " + std::to_string(units.size()));
      for (std::size_t k = 0; k < columns.size(); ++k) {
        const std::string& u = units.size() == 1 ? units[0] : units[k];
        std::string allowed;
        const auto factor = UnitFactor(euler.empty() ? type : "orientation_euler", k, u, &allowed);
        if (!factor)
          tp->Fail("units", "unknown unit '" + u + "' for column " + columns[k] + " of type " + type +
                                (allowed.empty() ? " (it takes no unit)" : "; it takes: " + allowed));
        opt.scale.push_back(*factor);
      }
    }
    if (tp->Has("stamp")) {
      const Params& st = tp->Struct("stamp");
      opt.stamp_column = st.String("column");
      opt.stamp_digits = StampUnitDigits(st.String("unit"));
    }
    opt.offset = FromSeconds(tp->Double("time_offset_s"));
    opt.euler = euler;
    opt.duplicates = tp->String("duplicates");
    if (tp->Has("id_column")) opt.id_column = tp->String("id_column");
    if (tp->Has("ids")) {
      if (opt.id_column.empty()) tp->Fail("ids", "ids select rows by their id: name the id column with id_column: <column>");
      opt.ids = tp->StringList("ids");
      if (opt.ids.empty()) tp->Fail("ids", "list at least one id, or leave ids out to keep every row");
    }
    if (!euler.empty() && opt.scale.empty())
      tp->Fail("units", "give the angles' unit (units: deg or rad): Euler columns have no default");
    std::filesystem::path file = tp->String("file");
    if (file.is_relative()) file = dir / file;
    std::error_code ec;
    const auto status = std::filesystem::status(file, ec);
    if (!std::filesystem::exists(status))
      tp->Fail("file", "file not found: " + file.lexically_normal().string());
    // Not a FIFO or device: opening one blocks until a writer comes, or reads forever.
    if (!std::filesystem::is_regular_file(status))
      tp->Fail("file", "not a regular file (a directory, FIFO or device): " + file.lexically_normal().string());
    topics_.push_back({name, type, file.lexically_normal().string()});
    readers_.push_back(std::make_unique<TopicReader>(name, type, file.lexically_normal().string(), std::move(opt)));
  }
  for (auto& r : readers_) heads_.push_back(r->Next());
}

std::map<std::string, std::map<std::string, long>> CsvSource::Dropped() const {
  std::map<std::string, std::map<std::string, long>> out;
  for (std::size_t i = 0; i < readers_.size(); ++i)
    if (!readers_[i]->dropped().empty()) out[topics_[i].name] = readers_[i]->dropped();
  return out;
}

std::optional<Measurement> CsvSource::Next() {
  int best = -1;
  for (std::size_t i = 0; i < heads_.size(); ++i)
    if (heads_[i] && (best < 0 || heads_[i]->stamp < heads_[best]->stamp)) best = static_cast<int>(i);
  if (best < 0) return std::nullopt;
  std::optional<Measurement> out = std::move(heads_[best]);
  heads_[best] = readers_[best]->Next();
  return out;
}

}  // namespace kestrel::csv
