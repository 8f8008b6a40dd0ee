#include "rosbag2_source.hpp"

#include <filesystem>

#include "bag2.hpp"
#include "kestrel/error.hpp"
#include "ros2_definition.hpp"
#include "ros2_messages.hpp"
#include "ros_streams.hpp"

namespace kestrel::rosbag2 {

struct Rosbag2Source::Impl {
  std::string path;
  std::unique_ptr<Bag2Reader> bag;
  std::unique_ptr<ros_common::StreamMerger> merger;
  std::map<std::string, std::string> formats;  ///< topic -> serialization format
  std::map<std::string, std::pair<std::string, std::string>> definitions;  ///< topic -> (type, stored definition)

  bool ReadOne() {
    StoredMessage m;
    if (!bag->Next(&m)) return false;
    std::vector<ros_common::Stream>* streams = merger->StreamsOf(*m.topic);
    if (!streams) return true;
    const CdrBytes bytes{m.data, m.size};
    for (ros_common::Stream& s : *streams)
      merger->Take(s, m.log_time, [&] {
        try {
          return static_cast<const Conversion*>(s.conv)->decode(bytes);
        } catch (const std::exception& e) {
          merger->Fail(s, "cannot decode the " + s.ros_type + " message at " + bag->Position() + ": " + e.what());
        }
      });
    return true;
  }
};

Rosbag2Source::Rosbag2Source(const SourceSetup& setup) : impl_(std::make_unique<Impl>()) {
  const Params& p = setup.params;
  Impl& I = *impl_;
  I.path = std::filesystem::path(p.String("file")).lexically_normal().string();
  if (!I.path.empty() && I.path.size() > 1 && I.path.back() == '/') I.path.pop_back();
  I.merger = std::make_unique<ros_common::StreamMerger>(I.path, ros_common::ReorderWindow(p));
  if (p.Map("topics").empty()) p.Fail("topics", "expected at least one topic: {<topic>: {type: <kestrel type>}}");
  std::error_code ec;
  if (!std::filesystem::exists(I.path, ec)) p.Fail("file", "not found: " + I.path);
  I.bag = std::make_unique<Bag2Reader>(I.path);

  std::map<std::string, ros_common::BagTopic> in_bag;
  for (const auto& t : I.bag->Topics()) {
    in_bag[t.name].types.insert({t.type, ""});
    in_bag[t.name].count += t.count;
    I.formats[t.name] = t.serialization_format;
    if (!t.definition.empty()) I.definitions[t.name] = {t.type, t.definition};
  }
  ros_common::StreamSetup how;
  how.ros2 = true;
  how.first_frame_id = [&I](const std::string& topic, const ros_common::ConversionInfo& conv) -> std::string {
    try {
      const std::vector<std::uint8_t> first = I.bag->FirstMessageOf(topic);
      if (first.empty()) return "";
      return static_cast<const Conversion&>(conv).decode(CdrBytes{first.data(), first.size()}).frame_id;
    } catch (const std::exception&) {
      return "";  // the run names the message
    }
  };
  const auto& table = Conversions();
  topics_ = I.merger->ConfigureStreams(p, in_bag, ros_common::Infos(table), how);
  DiagnosticSink sink;
  for (const auto& [stream, tp] : p.Map("topics")) {
    const std::string name = tp->Has("ros_topic") ? tp->String("ros_topic") : stream;
    if (I.formats.count(name) && I.formats[name] != "cdr")
      sink.Add(tp->where(), tp->key_path(),
               "topic '" + name + "' in " + I.path + " is serialised as '" + I.formats[name] +
                   "'; this source decodes cdr (the ROS 2 default)");
    auto def = I.definitions.find(name);
    if (def != I.definitions.end())
      if (const std::string why = CompareDefinitions(def->second.second, def->second.first); !why.empty())
        sink.Add(tp->where(), tp->key_path(), "topic '" + name + "' in " + I.path + " is " + def->second.first + ", but " + why);
  }
  sink.ThrowIfAny();
  std::set<std::string> selected;
  for (const auto& t : I.merger->BagTopics()) selected.insert(t);
  I.bag->Select(selected);
}

Rosbag2Source::~Rosbag2Source() = default;

std::map<std::string, std::map<std::string, long>> Rosbag2Source::Dropped() const { return impl_->merger->Dropped(); }

std::optional<Measurement> Rosbag2Source::Next() {
  Impl& I = *impl_;
  return I.merger->Next([&I] { return I.ReadOne(); });
}

}  // namespace kestrel::rosbag2
