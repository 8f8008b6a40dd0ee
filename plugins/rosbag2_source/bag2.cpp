#include "bag2.hpp"

#include <yaml-cpp/yaml.h>
#include <zstd.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "bag_kind.hpp"
#include "kestrel/error.hpp"

namespace kestrel::rosbag2 {

namespace fs = std::filesystem;

namespace {
/// The largest message accepted from bag-level per-message compression.
constexpr unsigned long long kMaxMessageBytes = 1ull << 31;
}  // namespace

Bag2Reader::Bag2Reader(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw DataError(path + ": not found");
  const ros_common::BagKind kind = ros_common::DetectBagKind(path);
  if (kind == ros_common::BagKind::kRos1)
    throw DataError(path + " is a ROS1 bag: the `rosbag2` source reads ROS 2 bags; use `source: rosbag` for it");
  if (kind == ros_common::BagKind::kMcap || kind == ros_common::BagKind::kSqlite) {
    files_.push_back(path);
  } else if (kind == ros_common::BagKind::kRos2Folder) {
    const std::string meta = (fs::path(path) / "metadata.yaml").string();
    YAML::Node info;
    try {
      info = YAML::LoadFile(meta)["rosbag2_bagfile_information"];
    } catch (const YAML::Exception& e) {
      throw DataError(meta + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": not a readable metadata.yaml: " + e.msg);
    }
    if (!info || !info.IsMap()) throw DataError(meta + ": not a rosbag2 metadata.yaml (no rosbag2_bagfile_information)");
    try {
      const std::string storage = info["storage_identifier"] ? info["storage_identifier"].as<std::string>() : "";
      if (storage != "mcap" && storage != "sqlite3")
        throw DataError(meta + ": storage_identifier '" + storage + "' is not one this source reads (mcap, sqlite3)");
      const std::string cformat = info["compression_format"] ? info["compression_format"].as<std::string>() : "";
      const std::string cmode = info["compression_mode"] ? info["compression_mode"].as<std::string>() : "";
      if (!cformat.empty() || (!cmode.empty() && cmode != "NONE")) {
        if (cformat != "zstd")
          throw DataError(meta + ": compression_format '" + cformat + "' is not one this source reads (zstd)");
        if (cmode == "FILE")
          throw DataError(meta + ": the bag's files are compressed as whole files (compression_mode FILE); "
                          "decompress them first (`ros2 bag decompress`), or record with MESSAGE or storage compression");
        if (cmode != "MESSAGE") throw DataError(meta + ": compression_mode '" + cmode + "' is not FILE or MESSAGE");
        message_zstd_ = true;
      }
      const YAML::Node files = info["relative_file_paths"];
      if (!files || !files.IsSequence() || files.size() == 0)
        throw DataError(meta + ": relative_file_paths lists no storage file");
      for (const auto& f : files) {
        const std::string file = (fs::path(path) / f.as<std::string>()).string();
        if (!fs::is_regular_file(file, ec))
          throw DataError(meta + ": the storage file " + f.as<std::string>() + " it lists is missing (" + file + ")");
        files_.push_back(file);
      }
    } catch (const YAML::Exception& e) {
      throw DataError(meta + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) + ": " + e.msg);
    }
  } else if (fs::is_directory(path, ec)) {
    throw DataError(path + ": a folder without a metadata.yaml: not a ROS 2 bag folder (give the .mcap or .db3 file itself)");
  } else {
    throw DataError(path + ": not a ROS 2 bag (neither an MCAP nor an SQLite file, nor a folder with a metadata.yaml)");
  }
  // Topics over all files: the first file's order, counts summed.
  std::map<std::pair<std::string, std::string>, std::size_t> at;
  for (const auto& file : files_) {
    auto r = Open(file);
    for (const auto& t : r->Topics()) {
      auto key = std::make_pair(t.name, t.type);
      auto it = at.find(key);
      if (it == at.end()) {
        at[key] = topics_.size();
        topics_.push_back(t);
      } else {
        topics_[it->second].count += t.count;
      }
    }
  }
}

Bag2Reader::~Bag2Reader() = default;

std::unique_ptr<StorageReader> Bag2Reader::Open(const std::string& file) const {
  const auto kind = ros_common::DetectBagKind(file);
  if (kind == ros_common::BagKind::kMcap) return OpenMcap(file);
  if (kind == ros_common::BagKind::kSqlite) return OpenSqlite(file);
  throw DataError(file + ": neither an MCAP nor an SQLite file (" + ros_common::Describe(kind) + ")");
}

std::vector<std::uint8_t> Bag2Reader::FirstMessageOf(const std::string& topic) const {
  for (const auto& file : files_) {
    auto r = Open(file);
    r->Select({topic});
    StoredMessage m;
    if (!r->Next(&m)) continue;
    if (!message_zstd_) return {m.data, m.data + m.size};
    const unsigned long long n = ZSTD_getFrameContentSize(m.data, m.size);
    if (n == ZSTD_CONTENTSIZE_ERROR || n == ZSTD_CONTENTSIZE_UNKNOWN || n > kMaxMessageBytes) return {};
    std::vector<std::uint8_t> out(n);
    const std::size_t k = ZSTD_decompress(out.data(), n, m.data, m.size);
    if (ZSTD_isError(k) || k != n) return {};
    return out;
  }
  return {};
}

void Bag2Reader::Select(const std::set<std::string>& topics) {
  selected_ = topics;
  current_ = 0;
  reader_.reset();
}

bool Bag2Reader::Next(StoredMessage* out) {
  while (true) {
    if (!reader_) {
      if (current_ >= files_.size()) return false;
      reader_ = Open(files_[current_]);
      reader_->Select(selected_);
    }
    if (reader_->Next(out)) break;
    reader_.reset();
    ++current_;
  }
  if (message_zstd_) {
    const unsigned long long n = ZSTD_getFrameContentSize(out->data, out->size);
    if (n == ZSTD_CONTENTSIZE_ERROR || n == ZSTD_CONTENTSIZE_UNKNOWN || n > kMaxMessageBytes)
      throw DataError(Position() + ": the message is not a zstd frame with a known size (compression_mode MESSAGE)");
    inflated_.resize(n);
    const std::size_t r = ZSTD_decompress(inflated_.data(), n, out->data, out->size);
    if (ZSTD_isError(r) || r != n) throw DataError(Position() + ": the message does not decompress (zstd)");
    out->data = inflated_.data();
    out->size = inflated_.size();
  }
  return true;
}

std::string Bag2Reader::Position() const {
  if (!reader_) return files_.empty() ? "" : files_.back();
  return files_[current_] + ", " + reader_->Position();
}

Bag2Writer::Bag2Writer(const std::string& folder, const std::string& storage, const McapWriteOptions& mcap)
    : folder_(fs::path(folder).lexically_normal().string()), storage_(storage) {
  if (!folder_.empty() && folder_.back() == '/') folder_.pop_back();
  tmp_ = folder_ + ".tmp";
  std::error_code ec;
  if (fs::exists(folder_, ec) && !fs::exists(fs::path(folder_) / "metadata.yaml", ec) && !fs::is_empty(folder_, ec))
    throw Error(folder_ + ": exists and is not a ROS 2 bag folder (no metadata.yaml); not replacing it");
  fs::remove_all(tmp_, ec);
  fs::create_directories(tmp_, ec);
  if (ec) throw Error(tmp_ + ": cannot create the bag folder: " + ec.message());
  const std::string stem = fs::path(folder_).filename().string();
  if (storage == "mcap") {
    file_ = stem + "_0.mcap";
    writer_ = CreateMcap((fs::path(tmp_) / file_).string(), mcap);
  } else if (storage == "sqlite3") {
    file_ = stem + "_0.db3";
    writer_ = CreateSqlite((fs::path(tmp_) / file_).string());
  } else {
    throw Error("rosbag2 storage '" + storage + "' is not mcap or sqlite3");
  }
}

Bag2Writer::~Bag2Writer() {
  if (!closed_) {
    writer_.reset();
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
}

void Bag2Writer::AddTopic(const std::string& name, const std::string& type, const std::string& definition) {
  writer_->AddTopic(name, type, definition);
  topics_.push_back({name, type, "cdr", 0});
}

void Bag2Writer::Write(const std::string& topic, std::int64_t log_time, const std::vector<std::uint8_t>& cdr) {
  writer_->Write(topic, log_time, cdr);
  for (auto& t : topics_)
    if (t.name == topic) ++t.count;
  if (count_ == 0 || log_time < start_) start_ = log_time;
  if (count_ == 0 || log_time > end_) end_ = log_time;
  ++count_;
}

void Bag2Writer::Close() {
  writer_->Close();
  writer_.reset();
  YAML::Emitter y;
  y << YAML::BeginMap << YAML::Key << "rosbag2_bagfile_information" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "version" << YAML::Value << 5;
  y << YAML::Key << "storage_identifier" << YAML::Value << storage_;
  y << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds" << YAML::Value
    << (end_ - start_) << YAML::EndMap;
  y << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds_since_epoch"
    << YAML::Value << start_ << YAML::EndMap;
  y << YAML::Key << "message_count" << YAML::Value << count_;
  y << YAML::Key << "topics_with_message_count" << YAML::Value << YAML::BeginSeq;
  for (const auto& t : topics_) {
    y << YAML::BeginMap << YAML::Key << "topic_metadata" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "name" << YAML::Value << t.name << YAML::Key << "type" << YAML::Value << t.type;
    y << YAML::Key << "serialization_format" << YAML::Value << "cdr";
    y << YAML::Key << "offered_qos_profiles" << YAML::Value << YAML::DoubleQuoted << "" << YAML::EndMap;
    y << YAML::Key << "message_count" << YAML::Value << t.count << YAML::EndMap;
  }
  y << YAML::EndSeq;
  y << YAML::Key << "compression_format" << YAML::Value << YAML::DoubleQuoted << "";
  y << YAML::Key << "compression_mode" << YAML::Value << YAML::DoubleQuoted << "";
  y << YAML::Key << "relative_file_paths" << YAML::Value << YAML::BeginSeq << file_ << YAML::EndSeq;
  y << YAML::Key << "files" << YAML::Value << YAML::BeginSeq << YAML::BeginMap;
  y << YAML::Key << "path" << YAML::Value << file_;
  y << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds_since_epoch"
    << YAML::Value << start_ << YAML::EndMap;
  y << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds" << YAML::Value
    << (end_ - start_) << YAML::EndMap;
  y << YAML::Key << "message_count" << YAML::Value << count_ << YAML::EndMap << YAML::EndSeq;
  y << YAML::EndMap << YAML::EndMap;
  {
    std::ofstream m(fs::path(tmp_) / "metadata.yaml");
    m << y.c_str() << "\n";
    if (!m) throw Error(tmp_ + "/metadata.yaml: cannot write");
  }
  std::error_code ec;
  fs::remove_all(folder_, ec);
  fs::rename(tmp_, folder_, ec);
  if (ec) throw Error(folder_ + ": cannot move the finished bag into place: " + ec.message());
  closed_ = true;
}

}  // namespace kestrel::rosbag2
