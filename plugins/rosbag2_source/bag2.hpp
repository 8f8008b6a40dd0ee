// A ROS 2 bag as a user hands it over: a bag folder (metadata.yaml naming its
// storage files, read one after the other) or a single .mcap or .db3 file; and
// the writer of such folders, for the simulator and the tests.
#pragma once

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "storage.hpp"

namespace kestrel::rosbag2 {

class Bag2Reader {
 public:
  /// Opens `path`. Errors (kestrel::DataError) name the path: not a ROS 2 bag (a ROS1 bag names
  /// the rosbag source), a metadata.yaml that does not parse or names a storage other than mcap
  /// and sqlite3, a storage file it lists that is missing, bag-level file compression.
  explicit Bag2Reader(const std::string& path);
  ~Bag2Reader();
  /// Every topic of every file (counts summed).
  const std::vector<TopicMeta>& Topics() const { return topics_; }
  void Select(const std::set<std::string>& topics);
  /// The next message, file after file; bag-level per-message zstd compression is undone here.
  bool Next(StoredMessage* out);
  /// "<file>, byte N" of the last message, for errors.
  std::string Position() const;
  /// The bytes of the first message of `topic` (empty when it has none), read apart from Next().
  std::vector<std::uint8_t> FirstMessageOf(const std::string& topic) const;
  /// The storage files, in reading order.
  const std::vector<std::string>& Files() const { return files_; }

 private:
  std::unique_ptr<StorageReader> Open(const std::string& file) const;
  std::vector<std::string> files_;
  std::vector<TopicMeta> topics_;
  std::set<std::string> selected_;
  std::size_t current_ = 0;
  std::unique_ptr<StorageReader> reader_;
  bool message_zstd_ = false;
  std::vector<std::uint8_t> inflated_;
};

/// Writes a bag folder: `<folder>.tmp.<pid>/` while writing, renamed to `folder` on Close().
/// An existing `folder` is replaced only if it is a ROS 2 bag folder (a metadata.yaml that
/// parses, and only the files it lists): moved aside, removed once the new bag is in place, put
/// back if that fails. A writer destroyed without Close() removes its temporary folder.
class Bag2Writer {
 public:
  /// storage: "mcap" or "sqlite3".
  Bag2Writer(const std::string& folder, const std::string& storage, const McapWriteOptions& mcap = {});
  ~Bag2Writer();
  void AddTopic(const std::string& name, const std::string& type, const std::string& definition);
  void Write(const std::string& topic, std::int64_t log_time, const std::vector<std::uint8_t>& cdr);
  void Close();

 private:
  std::string folder_, tmp_, storage_, file_;
  std::unique_ptr<StorageWriter> writer_;
  std::vector<TopicMeta> topics_;
  std::int64_t start_ = 0, end_ = 0;
  std::uint64_t count_ = 0;
  bool closed_ = false;
};

}  // namespace kestrel::rosbag2
