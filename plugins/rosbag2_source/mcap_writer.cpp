// MCAP writing, as rosbag2 does it for ROS 2 (profile "ros2", schemas in
// ros2msg, messages in cdr): schemas and channels in the data section before
// their first message, messages in chunks (zstd, lz4 or none) each followed by
// its message indexes, then the summary (schemas, channels, statistics, chunk
// indexes) with summary offsets, and the footer.
#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <cstring>
#include <fstream>
#include <map>

#include "kestrel/error.hpp"
#include "mcap_format.hpp"
#include "storage.hpp"

namespace kestrel::rosbag2 {

namespace {

using mcap::Op;

/// Little-endian record content.
class Bytes {
 public:
  template <class T>
  Bytes& Put(T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    b_.insert(b_.end(), p, p + sizeof(T));
    return *this;
  }
  Bytes& Str(const std::string& s) {
    Put(static_cast<std::uint32_t>(s.size()));
    b_.insert(b_.end(), s.begin(), s.end());
    return *this;
  }
  Bytes& Raw(const std::uint8_t* p, std::size_t n) {
    b_.insert(b_.end(), p, p + n);
    return *this;
  }
  /// A uint32-length-prefixed group (maps, arrays).
  Bytes& Group(const Bytes& g) {
    Put(static_cast<std::uint32_t>(g.size()));
    return Raw(g.data(), g.size());
  }
  const std::uint8_t* data() const { return b_.data(); }
  std::size_t size() const { return b_.size(); }
  void clear() { b_.clear(); }
  std::vector<std::uint8_t>& vec() { return b_; }

 private:
  std::vector<std::uint8_t> b_;
};

struct ChunkIndexEntry {
  std::uint64_t start = 0, end = 0, offset = 0, length = 0, index_length = 0, compressed = 0, uncompressed = 0;
  std::map<std::uint16_t, std::uint64_t> index_offsets;
};

class McapWriter final : public StorageWriter {
 public:
  McapWriter(std::string path, McapWriteOptions o) : path_(std::move(path)), o_(o) {
    out_.open(path_, std::ios::binary | std::ios::trunc);
    if (!out_) throw Error(path_ + ": cannot create the MCAP file");
    out_.write(reinterpret_cast<const char*>(mcap::kMagic), mcap::kMagicSize);
    pos_ = mcap::kMagicSize;
    Bytes h;
    h.Str("ros2").Str("kestrel");
    Record(Op::kHeader, h);
  }

  void AddTopic(const std::string& name, const std::string& type, const std::string& definition) override {
    if (topics_.count(name)) throw Error(path_ + ": topic " + name + " declared twice");
    const std::uint16_t schema_id = static_cast<std::uint16_t>(schemas_.size() + 1);
    const std::uint16_t channel_id = static_cast<std::uint16_t>(channels_.size());
    Bytes s;
    s.Put(schema_id).Str(type).Str("ros2msg").Str(definition);
    Bytes c;
    Bytes meta;
    meta.Str("offered_qos_profiles").Str("");
    c.Put(channel_id).Put(schema_id).Str(name).Str("cdr").Group(meta);
    Record(Op::kSchema, s);
    Record(Op::kChannel, c);
    schemas_.push_back(s);
    channels_.push_back(c);
    topics_[name] = channel_id;
  }

  void Write(const std::string& topic, std::int64_t log_time, const std::vector<std::uint8_t>& data) override {
    auto it = topics_.find(topic);
    if (it == topics_.end()) throw Error(path_ + ": message on undeclared topic " + topic);
    const std::uint16_t ch = it->second;
    const auto t = static_cast<std::uint64_t>(log_time);
    Bytes m;
    m.Put(ch).Put(sequence_[ch]++).Put(t).Put(t).Raw(data.data(), data.size());
    ++counts_[ch];
    ++message_count_;
    if (message_count_ == 1 || t < start_) start_ = t;
    if (t > end_) end_ = t;
    if (o_.chunk_size == 0) {
      Record(Op::kMessage, m);
      return;
    }
    if (chunk_.size() == 0 || t < chunk_start_) chunk_start_ = t;
    if (chunk_.size() == 0 || t > chunk_end_) chunk_end_ = t;
    index_[ch].emplace_back(t, chunk_.size());
    chunk_.Put(Op::kMessage).Put(static_cast<std::uint64_t>(m.size())).Raw(m.data(), m.size());
    if (chunk_.size() >= o_.chunk_size) FlushChunk();
  }

  void Close() override {
    FlushChunk();
    Bytes de;
    de.Put(std::uint32_t{0});
    Record(Op::kDataEnd, de);
    std::uint64_t summary_start = 0, offsets_start = 0;
    if (o_.summary) {
      summary_start = pos_;
      std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
      auto group = [&](std::uint8_t op, const std::vector<Bytes>& records) {
        if (records.empty()) return;
        const std::uint64_t start = pos_;
        for (const auto& r : records) Record(op, r);
        groups.emplace_back(op, start, pos_ - start);
      };
      group(Op::kSchema, schemas_);
      group(Op::kChannel, channels_);
      Bytes st;
      Bytes per_channel;
      for (const auto& [ch, n] : counts_) per_channel.Put(ch).Put(n);
      st.Put(message_count_).Put(static_cast<std::uint16_t>(schemas_.size()))
          .Put(static_cast<std::uint32_t>(channels_.size())).Put(std::uint32_t{0}).Put(std::uint32_t{0})
          .Put(static_cast<std::uint32_t>(chunk_indexes_.size())).Put(message_count_ ? start_ : 0).Put(end_)
          .Group(per_channel);
      group(Op::kStatistics, {st});
      std::vector<Bytes> cis;
      for (const auto& c : chunk_indexes_) {
        Bytes b, offs;
        for (const auto& [ch, off] : c.index_offsets) offs.Put(ch).Put(off);
        b.Put(c.start).Put(c.end).Put(c.offset).Put(c.length).Group(offs).Put(c.index_length)
            .Str(CompressionName()).Put(c.compressed).Put(c.uncompressed);
        cis.push_back(b);
      }
      group(Op::kChunkIndex, cis);
      offsets_start = pos_;
      for (const auto& [op, start, length] : groups) {
        Bytes so;
        so.Put(op).Put(start).Put(length);
        Record(Op::kSummaryOffset, so);
      }
    }
    Bytes f;
    f.Put(summary_start).Put(offsets_start).Put(std::uint32_t{0});
    Record(Op::kFooter, f);
    out_.write(reinterpret_cast<const char*>(mcap::kMagic), mcap::kMagicSize);
    out_.close();
    if (!out_) throw Error(path_ + ": cannot write the MCAP file (disk full?)");
  }

 private:
  std::string CompressionName() const {
    return o_.compression == McapCompression::kZstd ? "zstd" : o_.compression == McapCompression::kLz4 ? "lz4" : "";
  }

  void Record(std::uint8_t op, const Bytes& content) {
    const auto len = static_cast<std::uint64_t>(content.size());
    out_.put(static_cast<char>(op));
    out_.write(reinterpret_cast<const char*>(&len), 8);
    out_.write(reinterpret_cast<const char*>(content.data()), static_cast<std::streamsize>(content.size()));
    if (!out_) throw Error(path_ + ": cannot write the MCAP file (disk full?)");
    pos_ += 9 + len;
  }

  void FlushChunk() {
    if (chunk_.size() == 0) return;
    std::vector<std::uint8_t> packed;
    const std::uint8_t* records = chunk_.data();
    std::size_t n = chunk_.size();
    if (o_.compression == McapCompression::kZstd) {
      packed.resize(ZSTD_compressBound(n));
      const std::size_t r = ZSTD_compress(packed.data(), packed.size(), records, n, 3);
      if (ZSTD_isError(r)) throw Error(path_ + ": zstd: " + ZSTD_getErrorName(r));
      packed.resize(r);
    } else if (o_.compression == McapCompression::kLz4) {
      packed.resize(LZ4F_compressFrameBound(n, nullptr));
      const std::size_t r = LZ4F_compressFrame(packed.data(), packed.size(), records, n, nullptr);
      if (LZ4F_isError(r)) throw Error(path_ + ": lz4: " + LZ4F_getErrorName(r));
      packed.resize(r);
    } else {
      packed.assign(records, records + n);
    }
    ChunkIndexEntry ci;
    ci.start = chunk_start_;
    ci.end = chunk_end_;
    ci.offset = pos_;
    ci.compressed = packed.size();
    ci.uncompressed = n;
    Bytes c;
    c.Put(chunk_start_).Put(chunk_end_).Put(static_cast<std::uint64_t>(n))
        .Put(static_cast<std::uint32_t>(crc32(0L, records, static_cast<uInt>(n)))).Str(CompressionName())
        .Put(static_cast<std::uint64_t>(packed.size())).Raw(packed.data(), packed.size());
    Record(Op::kChunk, c);
    ci.length = pos_ - ci.offset;
    const std::uint64_t index_start = pos_;
    for (const auto& [ch, entries] : index_) {
      Bytes mi, list;
      for (const auto& [t, off] : entries) list.Put(t).Put(static_cast<std::uint64_t>(off));
      mi.Put(ch).Group(list);
      ci.index_offsets[ch] = pos_;
      Record(Op::kMessageIndex, mi);
    }
    ci.index_length = pos_ - index_start;
    chunk_indexes_.push_back(ci);
    chunk_.clear();
    index_.clear();
  }

  std::string path_;
  McapWriteOptions o_;
  std::ofstream out_;
  std::uint64_t pos_ = 0;
  std::vector<Bytes> schemas_, channels_;
  std::map<std::string, std::uint16_t> topics_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::uint64_t message_count_ = 0, start_ = 0, end_ = 0;
  Bytes chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::size_t>>> index_;
  std::vector<ChunkIndexEntry> chunk_indexes_;
};

}  // namespace

McapCompression ParseMcapCompression(const std::string& name) {
  if (name == "zstd") return McapCompression::kZstd;
  if (name == "lz4") return McapCompression::kLz4;
  if (name == "none") return McapCompression::kNone;
  throw Error("MCAP compression '" + name + "' is not zstd, lz4 or none");
}

std::unique_ptr<StorageWriter> CreateMcap(const std::string& path, const McapWriteOptions& options) {
  return std::make_unique<McapWriter>(path, options);
}

}  // namespace kestrel::rosbag2
