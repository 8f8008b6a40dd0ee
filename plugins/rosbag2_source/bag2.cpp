#include "bag2.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <unistd.h>

#include "bag_kind.hpp"
#include "decompress.hpp"
#include "kestrel/error.hpp"

namespace kestrel::rosbag2 {

namespace fs = std::filesystem;

namespace {

/// The largest message accepted from bag-level per-message compression.
constexpr std::uint64_t kMaxMessageBytes = std::uint64_t{1} << 31;

/// "file:line:column" of a YAML error, or the file when it has no position (e.g. unreadable).
std::string Where(const std::string& file, const YAML::Exception& e) {
  if (e.mark.is_null()) return file;
  return file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
}

/// Whether `folder` is a ROS 2 bag folder this writer may replace: a metadata.yaml that parses
/// as rosbag2's, and nothing but it and the storage files it lists.
bool IsReplaceableBag(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return false;
  std::set<std::string> allowed = {"metadata.yaml"};
  try {
    const YAML::Node info = YAML::LoadFile((folder / "metadata.yaml").string())["rosbag2_bagfile_information"];
    if (!info || !info.IsMap()) return false;
    for (const auto& f : info["relative_file_paths"]) allowed.insert(fs::path(f.as<std::string>()).filename().string());
  } catch (const YAML::Exception&) {
    return false;
  }
  for (const auto& e : fs::directory_iterator(folder, ec))
    if (!e.is_regular_file() || !allowed.count(e.path().filename().string())) return false;
  return !ec;
}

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
      throw DataError(Where(meta, e) + ": not a readable metadata.yaml: " + e.msg);
    }
    if (!info || !info.IsMap()) throw DataError(meta + ": not a rosbag2 metadata.yaml (no rosbag2_bagfile_information)");
    try {
      const std::string storage = info["storage_identifier"] ? info["storage_identifier"].as<std::string>() : "";
      if (storage != "mcap" && storage != "sqlite3")
        throw DataError(meta + ": storage_identifier '" + storage + "' is not one this source reads (mcap, sqlite3)");
      const std::string cformat = info["compression_format"] ? info["compression_format"].as<std::string>() : "";
      const std::string cmode = info["compression_mode"] ? info["compression_mode"].as<std::string>() : "";
      if (!cmode.empty() && cmode != "NONE") {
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
      const int version = info["version"] ? info["version"].as<int>() : 0;
      for (const auto& f : files) {
        const fs::path rel = f.as<std::string>();
        if (rel.is_absolute() || rel.lexically_normal().string().rfind("..", 0) == 0)
          throw DataError(meta + ": the storage file " + rel.string() + " it lists is outside the bag folder");
        std::string file = (fs::path(path) / rel).string();
        // Versions before 4 list the files with the bag folder's name in front.
        if (version < 4 && !fs::is_regular_file(file, ec) && fs::is_regular_file(fs::path(path).parent_path() / rel, ec))
          file = (fs::path(path).parent_path() / rel).string();
        if (!fs::is_regular_file(file, ec))
          throw DataError(meta + ": the storage file " + rel.string() + " it lists is missing (" + file + ")");
        files_.push_back(file);
      }
    } catch (const YAML::Exception& e) {
      throw DataError(Where(meta, e) + ": " + e.msg);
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
    std::vector<std::uint8_t> out;
    try {
      ZstdInflate(m.data, m.size, kMaxMessageBytes, &out);
    } catch (const std::runtime_error&) {
      return {};  // reading reports it, with its position
    }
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
    try {
      ZstdInflate(out->data, out->size, kMaxMessageBytes, &inflated_);
    } catch (const std::runtime_error& e) {
      throw DataError(Position() + ": the message does not decompress (compression_mode MESSAGE, " + e.what() + ")");
    }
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
  while (folder_.size() > 1 && folder_.back() == '/') folder_.pop_back();
  const std::string stem = fs::path(folder_).filename().string();
  if (stem.empty() || stem == "." || stem == "..")
    throw Error(folder + ": not a name for a bag folder (give a folder name, e.g. out/my_bag)");
  if (storage != "mcap" && storage != "sqlite3") throw Error("rosbag2 storage '" + storage + "' is not mcap or sqlite3");
  std::error_code ec;
  if (fs::exists(folder_, ec) && !IsReplaceableBag(folder_))
    throw Error(folder_ + ": exists and is not a ROS 2 bag folder (a metadata.yaml and the files it lists); "
                "not replacing it");
  // Unique per process, and never an existing path: nothing else is ever removed.
  tmp_ = folder_ + ".tmp." + std::to_string(::getpid());
  if (fs::exists(tmp_, ec)) throw Error(tmp_ + ": exists; remove it (a writer of this process left it?)");
  if (!fs::create_directories(tmp_, ec) || ec) throw Error(tmp_ + ": cannot create the bag folder: " + ec.message());
  file_ = stem + (storage == "mcap" ? "_0.mcap" : "_0.db3");
  try {
    writer_ = storage == "mcap" ? CreateMcap((fs::path(tmp_) / file_).string(), mcap)
                                : CreateSqlite((fs::path(tmp_) / file_).string());
  } catch (...) {
    fs::remove_all(tmp_, ec);
    throw;
  }
}

Bag2Writer::~Bag2Writer() {
  if (!closed_) {
    writer_.reset();
    std::error_code ec;
    fs::remove_all(tmp_, ec);  // this writer's own folder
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
  // Into place: an old bag of that name is moved aside first and removed only once the new
  // one is there; if the move fails, the old bag is put back and the new one stays in tmp_.
  std::error_code ec;
  const std::string old = folder_ + ".old." + std::to_string(::getpid());
  const bool had_old = fs::exists(folder_, ec);
  if (had_old) {
    if (!IsReplaceableBag(folder_))
      throw Error(folder_ + ": appeared while writing and is not a ROS 2 bag folder; the new bag is in " + tmp_);
    fs::rename(folder_, old, ec);
    if (ec) throw Error(folder_ + ": cannot move the old bag aside (" + ec.message() + "); the new bag is in " + tmp_);
  }
  fs::rename(tmp_, folder_, ec);
  if (ec) {
    std::error_code back;
    if (had_old) fs::rename(old, folder_, back);
    closed_ = true;  // keep tmp_: it holds the new bag
    throw Error(folder_ + ": cannot move the finished bag into place (" + ec.message() + "); it is in " + tmp_);
  }
  if (had_old) fs::remove_all(old, ec);
  closed_ = true;
}

}  // namespace kestrel::rosbag2
