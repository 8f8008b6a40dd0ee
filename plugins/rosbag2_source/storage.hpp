// The storage layer of a ROS 2 bag: one file of serialised messages, MCAP
// (.mcap) or SQLite (.db3), read in the order it holds them (receive time) and
// written by the simulator. Nothing here knows message types: messages are
// bytes, topics have a type name and a serialisation format ("cdr").
#pragma once

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace kestrel::rosbag2 {

struct TopicMeta {
  std::string name;
  std::string type;                  ///< "sensor_msgs/msg/Imu"
  std::string serialization_format;  ///< "cdr"
  std::uint64_t count = 0;           ///< messages
  std::string definition;            ///< the stored message definition (MCAP ros2msg schema), "" when none
};

/// One stored message; the pointers stay valid until the next call of Next().
struct StoredMessage {
  const std::string* topic = nullptr;
  std::int64_t log_time = 0;  ///< receive time, ns since the epoch
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

class StorageReader {
 public:
  virtual ~StorageReader() = default;
  /// Every topic of the file (a topic may appear more than once with different types).
  virtual const std::vector<TopicMeta>& Topics() const = 0;
  /// Restricts Next() to these topics (call before the first Next()).
  virtual void Select(const std::set<std::string>& topics) = 0;
  /// The next message in storage order; false at the end. Throws kestrel::DataError naming the
  /// file and the byte offset (MCAP) or row (SQLite) of a damaged record.
  virtual bool Next(StoredMessage* out) = 0;
  /// Where the last message came from, for error messages ("byte 4117", "row 12").
  virtual std::string Position() const = 0;
};

/// Opens an MCAP file: its summary (channels, statistics, chunk index) where present, for
/// counting and for reading only the chunks that hold the selected topics; a linear scan where not.
std::unique_ptr<StorageReader> OpenMcap(const std::string& path);
/// Opens a rosbag2 SQLite database (.db3), read-only.
std::unique_ptr<StorageReader> OpenSqlite(const std::string& path);

enum class McapCompression { kNone, kZstd, kLz4 };

/// "zstd", "lz4" or "none" (what the simulator's and the converter's options take); throws
/// kestrel::Error for anything else.
McapCompression ParseMcapCompression(const std::string& name);

struct McapWriteOptions {
  McapCompression compression = McapCompression::kZstd;
  std::size_t chunk_size = 1 << 20;  ///< uncompressed bytes per chunk (0: no chunks)
  bool summary = true;               ///< schemas, channels, statistics, chunk and message indexes
};

class StorageWriter {
 public:
  virtual ~StorageWriter() = default;
  /// Declares a topic; `definition` is the ros2msg text stored in an MCAP schema.
  virtual void AddTopic(const std::string& name, const std::string& type, const std::string& definition) = 0;
  /// Appends one message (CDR bytes with their header) of a declared topic.
  virtual void Write(const std::string& topic, std::int64_t log_time, const std::vector<std::uint8_t>& data) = 0;
  /// Finishes the file (summary, footer; commits SQLite). Throws kestrel::Error on failure.
  virtual void Close() = 0;
};

std::unique_ptr<StorageWriter> CreateMcap(const std::string& path, const McapWriteOptions& options = {});
std::unique_ptr<StorageWriter> CreateSqlite(const std::string& path);

}  // namespace kestrel::rosbag2
