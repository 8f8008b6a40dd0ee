#include "csv_source.hpp"

#include <filesystem>

namespace kestrel::csv {

CsvSource::CsvSource(const SourceSetup& setup) {
  const Params& p = setup.params;
  const std::filesystem::path dir = p.String("dir");
  const auto& topics = p.Map("topics");
  if (topics.empty()) p.Fail("topics", "expected at least one topic: {<topic>: {file: <csv>, type: <type>}}");
  for (const auto& [name, tp] : topics) {
    const std::string& type = tp->String("type");
    const MeasurementType* mt = FindMeasurementType(type);
    std::vector<std::string> columns = tp->Has("columns") ? tp->StringList("columns") : mt->fields;
    if (columns.size() != mt->fields.size())
      tp->Fail("columns", "type " + type + " has " + std::to_string(mt->fields.size()) +
                              " fields, found " + std::to_string(columns.size()) + " column names");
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
    readers_.push_back(std::make_unique<TopicReader>(name, type, file.lexically_normal().string(), columns));
  }
  for (auto& r : readers_) heads_.push_back(r->Next());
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
