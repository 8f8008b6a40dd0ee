// MCAP reading (https://mcap.dev/spec): records are an opcode byte, a uint64
// length and the content, little endian throughout. Chunks hold the messages,
// compressed with zstd or lz4 (the LZ4 frame format) or not at all; the summary
// section after the data holds the schemas, channels, statistics and one chunk
// index per chunk (its time range, offset and the channels it holds).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>
#include <memory>

#include "decompress.hpp"
#include "kestrel/error.hpp"
#include "mcap_format.hpp"
#include "storage.hpp"

namespace kestrel::rosbag2 {

namespace {

using mcap::Op;

const char* OpName(std::uint8_t op) {
  switch (op) {
    case Op::kHeader: return "Header";
    case Op::kFooter: return "Footer";
    case Op::kSchema: return "Schema";
    case Op::kChannel: return "Channel";
    case Op::kMessage: return "Message";
    case Op::kChunk: return "Chunk";
    case Op::kMessageIndex: return "MessageIndex";
    case Op::kChunkIndex: return "ChunkIndex";
    case Op::kStatistics: return "Statistics";
    case Op::kDataEnd: return "DataEnd";
    default: return "record";
  }
}

/// Bounds-checked reads from a byte range; errors name the file and the absolute offset.
class Cursor {
 public:
  Cursor(const std::string& path, const std::uint8_t* p, std::size_t n, std::uint64_t base, const char* what)
      : path_(path), p_(p), n_(n), base_(base), what_(what) {}
  template <class T>
  T Get() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, p_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  std::string String() {
    const auto len = Get<std::uint32_t>();
    Need(len);
    std::string s(reinterpret_cast<const char*>(p_ + pos_), len);
    pos_ += len;
    return s;
  }
  /// A uint32-length-prefixed byte range (maps, arrays, schema data): a sub-cursor.
  Cursor Sub() {
    const auto len = Get<std::uint32_t>();
    Need(len);
    Cursor c(path_, p_ + pos_, len, base_ + pos_, what_);
    pos_ += len;
    return c;
  }
  void Skip(std::size_t n) {
    Need(n);
    pos_ += n;
  }
  bool Done() const { return pos_ >= n_; }
  std::size_t pos() const { return pos_; }
  const std::uint8_t* here() const { return p_ + pos_; }
  std::size_t left() const { return n_ - pos_; }

 private:
  void Need(std::size_t k) const {
    if (pos_ + k > n_)
      throw DataError(path_ + ": damaged MCAP: a " + what_ + " record at byte " + std::to_string(base_) +
                      " ends inside a field (needs " + std::to_string(pos_ + k) + " bytes, has " + std::to_string(n_) + ")");
  }
  const std::string& path_;
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
  std::uint64_t base_;
  const char* what_;
};

struct ChunkIndex {
  std::uint64_t start_time = 0, offset = 0, length = 0;
  std::set<std::uint16_t> channels;  ///< from message_index_offsets (empty: unknown)
};

/// The largest decompressed chunk accepted.
constexpr std::uint64_t kMaxChunkBytes = (std::uint64_t{1} << 32) - 1;  // (zlib's crc32 takes a 32-bit length)

/// A file descriptor closed with its owner (also when a constructor throws).
struct Fd {
  int fd = -1;
  Fd() = default;
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

class McapReader final : public StorageReader {
 public:
  explicit McapReader(std::string path) : path_(std::move(path)) {
    file_.fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    if (file_.fd < 0) throw DataError(path_ + ": cannot open: " + std::strerror(errno));
    struct stat st {};
    if (fstat(file_.fd, &st) != 0) throw DataError(path_ + ": cannot stat: " + std::strerror(errno));
    size_ = static_cast<std::uint64_t>(st.st_size);
    std::uint8_t magic[mcap::kMagicSize];
    if (size_ < mcap::kMagicSize || !ReadAt(0, magic, sizeof magic) || std::memcmp(magic, mcap::kMagic, sizeof magic) != 0)
      throw DataError(path_ + ": not an MCAP file (no MCAP magic at byte 0)");
    data_start_ = mcap::kMagicSize;
    ReadSummary();
    if (!have_channels_) Scan();
    for (const auto& [id, ch] : channels_) {
      TopicMeta t;
      t.name = ch.topic;
      auto s = schemas_.find(ch.schema_id);
      if (s != schemas_.end()) {
        t.type = s->second.name;
        t.definition = s->second.definition;
      }
      t.serialization_format = ch.encoding;
      t.count = counts_[id];
      topics_.push_back(t);
    }
  }

  const std::vector<TopicMeta>& Topics() const override { return topics_; }

  void Select(const std::set<std::string>& topics) override {
    selected_.clear();
    for (const auto& [id, ch] : channels_)
      if (topics.count(ch.topic)) selected_.insert(id);
    // The chunk index says which channels each chunk holds: chunks without a selected one are
    // passed over unread (not decompressed).
    skip_.clear();
    for (const ChunkIndex& c : chunks_)
      if (!c.channels.empty() &&
          std::none_of(c.channels.begin(), c.channels.end(), [&](std::uint16_t id) { return selected_.count(id) > 0; }))
        skip_.insert(c.offset);
  }

  /// Messages in file order (the order the recorder wrote them, as a linear reader sees them),
  /// chunk by chunk, with or without a summary: the summary only lets chunks be skipped.
  bool Next(StoredMessage* out) override {
    if (in_chunk_ && NextInChunk(out)) return true;
    in_chunk_ = false;
    return NextLinear(out);
  }

  std::string Position() const override { return position_; }

 private:
  struct Channel {
    std::uint16_t schema_id = 0;
    std::string topic, encoding;
  };
  struct Schema {
    std::string name;        ///< the type, "sensor_msgs/msg/Imu"
    std::string definition;  ///< ros2msg text ("" for another encoding)
  };

  bool ReadAt(std::uint64_t off, void* dst, std::size_t n) const {
    if (off > size_ || n > size_ - off) return false;  // (offsets come from the file: no overflow)
    auto* p = static_cast<std::uint8_t*>(dst);
    while (n > 0) {
      const ssize_t r = ::pread(file_.fd, p, n, static_cast<off_t>(off));
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      p += r;
      off += static_cast<std::uint64_t>(r);
      n -= static_cast<std::size_t>(r);
    }
    return true;
  }

  /// The opcode and length of the record at `off`; false when its header does not fit.
  bool RecordAt(std::uint64_t off, std::uint8_t* op, std::uint64_t* len) const {
    std::uint8_t h[9];
    if (!ReadAt(off, h, 9)) return false;
    *op = h[0];
    std::memcpy(len, h + 1, 8);
    return true;
  }

  /// The content of the record at `off` (of length `len`) into `buf`; a record that runs past
  /// the end of the file is an error naming its kind and offset.
  void Content(std::uint64_t off, std::uint8_t op, std::uint64_t len, std::vector<std::uint8_t>* buf) const {
    if (off > size_ || len > size_ || 9 + len > size_ - off)
      throw DataError(path_ + ": truncated or damaged MCAP: the " + OpName(op) + " record at byte " + std::to_string(off) +
                      " claims " + std::to_string(len) + " bytes, past the end of the file (" + std::to_string(size_) +
                      " bytes)");
    buf->resize(len);
    if (!ReadAt(off + 9, buf->data(), len))
      throw DataError(path_ + ": cannot read the " + std::string(OpName(op)) + " record at byte " + std::to_string(off));
  }

  void ParseSchema(Cursor c) {
    const auto id = c.Get<std::uint16_t>();
    Schema sc;
    sc.name = c.String();
    const std::string encoding = c.String();
    Cursor data = c.Sub();
    if (encoding == "ros2msg") sc.definition.assign(reinterpret_cast<const char*>(data.here()), data.left());
    schemas_[id] = std::move(sc);
  }
  void ParseChannel(Cursor c) {
    Channel ch;
    const auto id = c.Get<std::uint16_t>();
    ch.schema_id = c.Get<std::uint16_t>();
    ch.topic = c.String();
    ch.encoding = c.String();
    channels_.emplace(id, std::move(ch));
  }

  void ReadSummary() {
    constexpr std::uint64_t kFooter = 9 + 20;
    if (size_ < 2 * mcap::kMagicSize + kFooter) return;
    std::uint8_t magic[mcap::kMagicSize];
    if (!ReadAt(size_ - mcap::kMagicSize, magic, sizeof magic) || std::memcmp(magic, mcap::kMagic, sizeof magic) != 0)
      return;  // no trailing magic: a file still being written, or truncated; scanned linearly
    const std::uint64_t footer = size_ - mcap::kMagicSize - kFooter;
    std::uint8_t op = 0;
    std::uint64_t len = 0;
    if (!RecordAt(footer, &op, &len) || op != Op::kFooter || len != 20) return;
    std::vector<std::uint8_t> buf;
    Content(footer, op, len, &buf);
    std::uint64_t summary_start = 0;
    std::memcpy(&summary_start, buf.data(), 8);
    data_end_ = footer;
    if (summary_start == 0) return;
    if (summary_start < data_start_ || summary_start > footer)
      throw DataError(path_ + ": damaged MCAP: the footer's summary start " + std::to_string(summary_start) +
                      " is outside the file");
    data_end_ = summary_start;
    for (std::uint64_t off = summary_start; off < footer;) {
      if (!RecordAt(off, &op, &len))
        throw DataError(path_ + ": damaged MCAP: a summary record header at byte " + std::to_string(off) + " is cut off");
      if (len > footer || 9 + len > footer - off)
        throw DataError(path_ + ": damaged MCAP: the " + std::string(OpName(op)) + " summary record at byte " +
                        std::to_string(off) + " claims " + std::to_string(len) + " bytes, past the footer");
      if (op == Op::kSchema || op == Op::kChannel || op == Op::kChunkIndex || op == Op::kStatistics) {
        Content(off, op, len, &buf);
        Cursor c(path_, buf.data(), buf.size(), off, OpName(op));
        if (op == Op::kSchema) ParseSchema(c);
        if (op == Op::kChannel) ParseChannel(c);
        if (op == Op::kChunkIndex) {
          ChunkIndex ci;
          ci.start_time = c.Get<std::uint64_t>();
          c.Get<std::uint64_t>();  // end time
          ci.offset = c.Get<std::uint64_t>();
          ci.length = c.Get<std::uint64_t>();
          Cursor m = c.Sub();
          while (!m.Done()) {
            ci.channels.insert(m.Get<std::uint16_t>());
            m.Get<std::uint64_t>();
          }
          chunks_.push_back(ci);
        }
        if (op == Op::kStatistics) {
          c.Skip(8 + 2 + 4 + 4 + 4 + 4 + 8 + 8);
          Cursor m = c.Sub();
          while (!m.Done()) {
            const auto id = m.Get<std::uint16_t>();
            counts_[id] = m.Get<std::uint64_t>();
          }
          have_counts_ = true;
        }
      }
      off += 9 + len;
    }
    have_channels_ = !channels_.empty() && have_counts_;
    if (!have_channels_) {  // a summary without channels or counts: they come from a scan
      channels_.clear();
      schemas_.clear();
      counts_.clear();
    }
  }

  /// A first pass over the whole data section (a file without a usable summary): schemas,
  /// channels and message counts. Decompresses every chunk once. (While collecting, Message()
  /// counts and returns no message, so one call of NextLinear walks the whole section.)
  void Scan() {
    collecting_ = true;
    StoredMessage m;
    NextLinear(&m);
    collecting_ = false;
    scan_pos_ = 0;
    in_chunk_ = false;
  }

  /// The next selected message of the data section in file order, entering chunks (the rest
  /// of a chunk is read by NextInChunk); false at the end of the data section.
  bool NextLinear(StoredMessage* out) {
    if (scan_pos_ == 0) {
      std::uint8_t op = 0;
      std::uint64_t len = 0;
      if (!RecordAt(data_start_, &op, &len) || op != Op::kHeader)
        throw DataError(path_ + ": damaged MCAP: no Header record after the magic");
      scan_pos_ = data_start_ + 9 + len;
    }
    const std::uint64_t end = data_end_ ? data_end_ : size_;
    while (scan_pos_ < end) {
      std::uint8_t op = 0;
      std::uint64_t len = 0;
      const std::uint64_t off = scan_pos_;
      if (!RecordAt(off, &op, &len))
        throw DataError(path_ + ": truncated MCAP: a record header at byte " + std::to_string(off) +
                        " is cut off by the end of the file (" + std::to_string(size_) + " bytes)");
      if (op == Op::kDataEnd || op == Op::kFooter) {
        scan_pos_ = end;
        return false;
      }
      if (len > size_ || 9 + len > size_ - off)
        throw DataError(path_ + ": truncated or damaged MCAP: the " + OpName(op) + " record at byte " +
                        std::to_string(off) + " claims " + std::to_string(len) + " bytes, past the end of the file (" +
                        std::to_string(size_) + " bytes)");
      scan_pos_ = off + 9 + len;
      if (op == Op::kChunk) {
        if (!collecting_ && skip_.count(off)) continue;
        LoadChunk(off, len);
        if (in_chunk_ && NextInChunk(out)) return true;
        in_chunk_ = false;
        continue;
      }
      if (op == Op::kSchema || op == Op::kChannel) {
        if (collecting_) {
          Content(off, op, len, &record_);
          Cursor c(path_, record_.data(), record_.size(), off, OpName(op));
          if (op == Op::kSchema) ParseSchema(c);
          else ParseChannel(c);
        }
        continue;
      }
      if (op == Op::kMessage) {
        Content(off, op, len, &record_);
        if (Message(record_.data(), record_.size(), off, out)) return true;
      }
    }
    return false;
  }

  /// Decodes a Message record's content; false when its channel is not selected.
  bool Message(const std::uint8_t* p, std::size_t n, std::uint64_t off, StoredMessage* out) {
    Cursor c(path_, p, n, off, "Message");
    const auto channel = c.Get<std::uint16_t>();
    c.Get<std::uint32_t>();  // sequence
    const auto log_time = c.Get<std::uint64_t>();
    c.Get<std::uint64_t>();  // publish time
    if (collecting_) {
      if (!channels_.count(channel))
        throw DataError(path_ + ": damaged MCAP: the message at byte " + std::to_string(off) + " is on channel " +
                        std::to_string(channel) + ", which no Channel record declares before it");
      ++counts_[channel];
      return false;
    }
    if (!selected_.count(channel)) return false;
    auto ch = channels_.find(channel);
    if (ch == channels_.end())
      throw DataError(path_ + ": damaged MCAP: the message at byte " + std::to_string(off) + " is on channel " +
                      std::to_string(channel) + ", which no Channel record declares");
    if (log_time > static_cast<std::uint64_t>(INT64_MAX))
      throw DataError(path_ + ": damaged MCAP: the message at byte " + std::to_string(off) + " has log time " +
                      std::to_string(log_time) + " ns, past int64");
    out->topic = &ch->second.topic;
    out->log_time = static_cast<std::int64_t>(log_time);
    out->data = c.here();
    out->size = c.left();
    position_ = in_chunk_ ? "byte " + std::to_string(chunk_offset_) + " (a chunk), message at byte " +
                                std::to_string(off) + " of the chunk's records"
                          : "byte " + std::to_string(off);
    return true;
  }

  /// Reads and decompresses the Chunk record at `off`.
  void LoadChunk(std::uint64_t off, std::uint64_t len) {
    Content(off, Op::kChunk, len, &record_);
    Cursor c(path_, record_.data(), record_.size(), off, "Chunk");
    c.Get<std::uint64_t>();  // start time
    c.Get<std::uint64_t>();  // end time
    const auto usize = c.Get<std::uint64_t>();
    const auto crc = c.Get<std::uint32_t>();
    const std::string compression = c.String();
    const auto csize = c.Get<std::uint64_t>();
    if (csize > c.left())
      throw DataError(path_ + ": truncated or damaged MCAP: the chunk at byte " + std::to_string(off) + " claims " +
                      std::to_string(csize) + " bytes of records, it has " + std::to_string(c.left()));
    if (usize > kMaxChunkBytes)
      throw DataError(path_ + ": damaged MCAP: the chunk at byte " + std::to_string(off) + " claims " +
                      std::to_string(usize) + " uncompressed bytes (more than 4 GiB)");
    const std::uint8_t* src = c.here();
    const auto where = [&] { return path_ + ": the chunk at byte " + std::to_string(off); };
    if (compression.empty()) {
      if (csize != usize)
        throw DataError(where() + " is uncompressed but its sizes differ (" + std::to_string(csize) + " and " +
                        std::to_string(usize) + " bytes): damaged");
      chunk_.assign(src, src + usize);
    } else if (compression == "zstd" || compression == "lz4") {
      try {
        (compression == "zstd" ? ZstdInflate : Lz4Inflate)(src, csize, usize, &chunk_);
      } catch (const std::runtime_error& e) {
        throw DataError(where() + " does not decompress (" + e.what() + "): truncated or damaged");
      }
    } else {
      throw DataError(where() + " is compressed with '" + compression +
                      "', which this source does not read (it reads zstd, lz4 and uncompressed chunks)");
    }
    const std::uint64_t out_pos = chunk_.size();
    if (out_pos != usize)
      throw DataError(where() + " decompresses to " + std::to_string(out_pos) + " bytes, not the " +
                      std::to_string(usize) + " it claims: truncated or damaged");
    if (crc != 0 && static_cast<std::uint32_t>(crc32(0L, chunk_.data(), static_cast<uInt>(usize))) != crc)
      throw DataError(where() + ": its records fail their CRC check (damaged)");
    chunk_pos_ = 0;
    chunk_offset_ = off;
    in_chunk_ = true;
  }

  /// The next selected message of the loaded chunk; false at its end.
  bool NextInChunk(StoredMessage* out) {
    while (chunk_pos_ < chunk_.size()) {
      const std::uint64_t at = chunk_pos_;
      if (chunk_.size() - chunk_pos_ < 9)
        throw DataError(path_ + ": damaged MCAP: the chunk at byte " + std::to_string(chunk_offset_) +
                        " ends inside a record header (at byte " + std::to_string(at) + " of its records)");
      const std::uint8_t op = chunk_[chunk_pos_];
      std::uint64_t len = 0;
      std::memcpy(&len, chunk_.data() + chunk_pos_ + 1, 8);
      if (len > chunk_.size() - chunk_pos_ - 9)
        throw DataError(path_ + ": damaged MCAP: in the chunk at byte " + std::to_string(chunk_offset_) + ", the " +
                        OpName(op) + " record at byte " + std::to_string(at) + " of its records claims " +
                        std::to_string(len) + " bytes, past the chunk's end");
      const std::uint8_t* content = chunk_.data() + chunk_pos_ + 9;
      chunk_pos_ += 9 + len;
      if (op == Op::kSchema || op == Op::kChannel) {
        if (collecting_) {
          Cursor c(path_, content, len, chunk_offset_, OpName(op));
          if (op == Op::kSchema) ParseSchema(c);
          else ParseChannel(c);
        }
        continue;
      }
      if (op == Op::kMessage && Message(content, len, at, out)) return true;
    }
    return false;
  }

  std::string path_;
  Fd file_;
  std::uint64_t size_ = 0, data_start_ = 0, data_end_ = 0;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  bool have_counts_ = false, have_channels_ = false, collecting_ = false;
  std::vector<ChunkIndex> chunks_;  ///< from the summary (empty without one)
  std::set<std::uint64_t> skip_;    ///< offsets of chunks without a selected channel
  std::vector<TopicMeta> topics_;
  std::set<std::uint16_t> selected_;
  std::uint64_t scan_pos_ = 0;
  std::vector<std::uint8_t> record_, chunk_;
  std::size_t chunk_pos_ = 0;
  std::uint64_t chunk_offset_ = 0;
  bool in_chunk_ = false;
  std::string position_;
};

}  // namespace

std::unique_ptr<StorageReader> OpenMcap(const std::string& path) { return std::make_unique<McapReader>(path); }

}  // namespace kestrel::rosbag2
