// Plugin "jsonl": a line-per-measurement log, one JSON object per line:
//   {"t": 100.005, "topic": "/uav/imu", "type": "imu", "values": [ax, ay, az, wx, wy, wz]}
// "t" is seconds (a JSON number, or a string for full nanosecond precision) or
// "t_ns" integer nanoseconds; "type" is a Kestrel measurement type; "label"
// carries the text of type "mode". Lines must be in time order; blank lines
// and lines starting with '#' are skipped. Topics are discovered by a first
// pass over the file, so they are known before the first measurement.
#include <nlohmann/json.hpp>

#include <fstream>
#include <map>

#include "kestrel/plugin.hpp"

namespace {

using nlohmann::json;

class JsonlSource final : public kestrel::DataSource {
 public:
  explicit JsonlSource(const kestrel::SourceSetup& s) : path_(s.params.String("file")) {
    std::ifstream probe(path_);
    if (!probe) s.params.Fail("file", "cannot open " + path_);
    std::map<std::string, std::string> types;
    while (auto m = Read(probe)) {
      auto it = types.find(m->topic);
      if (it == types.end()) types[m->topic] = m->type;
      else if (it->second != m->type)
        throw kestrel::DataError(m->origin + ": topic '" + m->topic + "' changes type from " + it->second + " to " + m->type);
    }
    if (types.empty()) throw kestrel::DataError(path_ + ": the log has no measurements");
    for (const auto& [topic, type] : types) topics_.push_back({topic, type, path_});
    in_.open(path_);
    line_ = 0;
    last_.reset();
  }

  std::vector<kestrel::TopicInfo> Topics() const override { return topics_; }
  std::optional<kestrel::Measurement> Next() override { return Read(in_); }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw kestrel::DataError(path_ + ":" + std::to_string(line_) + ": " + what);
  }

  std::optional<kestrel::Measurement> Read(std::ifstream& in) {
    std::string text;
    while (std::getline(in, text)) {
      ++line_;
      auto first = text.find_first_not_of(" \t\r");
      if (first == std::string::npos || text[first] == '#') continue;
      json j;
      try {
        j = json::parse(text);
      } catch (const json::parse_error& e) {
        Fail(std::string("not JSON: ") + e.what());
      }
      if (!j.is_object()) Fail("expected a JSON object per line");
      kestrel::Measurement m;
      m.origin = path_ + ":" + std::to_string(line_);
      std::optional<kestrel::Time> stamp;
      if (j.contains("t_ns") && j["t_ns"].is_number_integer()) stamp = j["t_ns"].get<std::int64_t>();
      else if (j.contains("t") && j["t"].is_string()) stamp = kestrel::ParseSeconds(j["t"].get<std::string>());
      else if (j.contains("t") && j["t"].is_number()) stamp = kestrel::ParseSeconds(j["t"].dump());
      if (!stamp) Fail("expected a stamp: \"t\" (seconds) or \"t_ns\" (integer nanoseconds)");
      if (last_ && *stamp < *last_) Fail("stamp goes back in time: lines must be in time order");
      last_ = stamp;
      m.stamp = *stamp;
      if (!j.contains("topic") || !j["topic"].is_string()) Fail("expected \"topic\": a string");
      if (!j.contains("type") || !j["type"].is_string()) Fail("expected \"type\": a measurement type");
      m.topic = j["topic"];
      m.type = j["type"];
      const kestrel::MeasurementType* mt = kestrel::FindMeasurementType(m.type);
      if (!mt) Fail("unknown measurement type '" + m.type + "'");
      const json values = j.contains("values") ? j["values"] : json::array();
      if (!values.is_array() || values.size() != mt->fields.size())
        Fail("type " + m.type + " needs \"values\" with " + std::to_string(mt->fields.size()) + " numbers");
      m.values.resize(static_cast<Eigen::Index>(values.size()));
      for (std::size_t k = 0; k < values.size(); ++k) {
        if (!values[k].is_number()) Fail("values[" + std::to_string(k) + "] is not a number");
        m.values[static_cast<Eigen::Index>(k)] = values[k].get<double>();
      }
      if (!mt->label_field.empty()) {
        if (!j.contains("label") || !j["label"].is_string()) Fail("type " + m.type + " needs \"label\": a string");
        m.label = j["label"];
      }
      return m;
    }
    return std::nullopt;
  }

  std::string path_;
  std::ifstream in_;
  long line_ = 0;
  std::optional<kestrel::Time> last_;
  std::vector<kestrel::TopicInfo> topics_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "jsonl";
  d.version = "0.1.0";
  d.role = kestrel::PluginRole::kDataSource;
  d.summary = "example out-of-tree data source: one JSON object per line {t, topic, type, values}";
  d.schema.Path("file", "the log file (relative to the pipeline file)");
  d.make_source = [](const kestrel::SourceSetup& s) { return std::make_unique<JsonlSource>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
