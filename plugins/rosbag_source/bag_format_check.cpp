#include "bag_format_check.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

#include "kestrel/error.hpp"

namespace kestrel::rosbag_source {
namespace {

constexpr char kMagic[] = "#ROSBAG V2.0\n";
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;
constexpr std::uint64_t kMaxChunkBytes = 1ull << 31;  ///< a chunk's uncompressed size (librosbag's buffers are uint32)

enum Op : std::uint8_t {
  kMessageData = 0x02,
  kBagHeader = 0x03,
  kIndexData = 0x04,
  kChunk = 0x05,
  kChunkInfo = 0x06,
  kConnection = 0x07,
};

class Checker {
 public:
  Checker(std::string path, std::string_view bytes) : path_(std::move(path)), b_(bytes) {}

  BagFormatSummary Run() {
    if (b_.size() < kMagicSize || b_.compare(0, kMagicSize, kMagic) != 0)
      Fail(0, "the file does not start with \"#ROSBAG V2.0\" (only format 2.0 bags are read)");
    std::size_t at = kMagicSize;
    std::optional<std::uint64_t> index_pos;
    bool first = true;
    std::vector<std::uint64_t> chunk_infos;  // chunk positions named by chunk info records
    while (at < b_.size()) {
      Record r = ReadRecord(at, b_.size(), "record");
      record_starts_.insert(at);  // top-level only: index_pos must name one of these
      ++s_.records;
      if (first && r.op != kBagHeader) Fail(at, "the first record is not the bag header (op " + Hex(r.op) + ")");
      switch (r.op) {
        case kBagHeader:
          if (!first) Fail(at, "a second bag header");
          index_pos = U64(r, "index_pos");
          U32(r, "conn_count");
          U32(r, "chunk_count");
          break;
        case kChunk: CheckChunk(r); break;
        case kIndexData: CheckIndex(r); break;
        case kConnection: CheckConnection(r); break;
        case kChunkInfo: chunk_infos.push_back(CheckChunkInfo(r)); break;
        case kMessageData: Fail(at, "a message record outside a chunk"); break;
        default: Fail(at, "unknown record op " + Hex(r.op));
      }
      first = false;
      at = r.end;
    }
    if (first) Fail(kMagicSize, "no bag header record (the file holds only the version line)");
    // librosbag seeks to index_pos and reads the connection and chunk info records there
    // (0: an unindexed bag, which it refuses itself).
    if (*index_pos != 0 && !record_starts_.count(*index_pos))
      Fail(kMagicSize, "the bag header's index_pos " + std::to_string(*index_pos) + " is not the start of a record");
    for (std::uint64_t pos : chunk_infos)
      if (!chunk_starts_.count(pos))
        Fail(kMagicSize, "a chunk info names a chunk at byte " + std::to_string(pos) + " where there is none");
    return s_;
  }

 private:
  struct Record {
    std::size_t start = 0, header = 0, header_end = 0, data = 0, end = 0;
    std::uint8_t op = 0;
    std::map<std::string, std::string_view> fields;
  };

  [[noreturn]] void Fail(std::size_t at, const std::string& what) const {
    throw DataError(path_ + ": not a valid ROS bag: " + what + " at byte " + std::to_string(at) +
                    "; its bytes are damaged or it is not a bag");
  }
  static std::string Hex(unsigned v) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "0x%02x", v);
    return buf;
  }
  std::uint32_t Le32(std::size_t at) const {
    std::uint32_t v;
    std::memcpy(&v, b_.data() + at, 4);
    return v;
  }

  /// One record (4-byte header length, header, 4-byte data length, data) in [at, limit).
  Record ReadRecord(std::size_t at, std::size_t limit, const char* what) {
    Record r;
    r.start = at;
    if (limit - at < 4) Fail(at, std::string("a ") + what + " cut short (no room for its header length)");
    const std::uint32_t hlen = Le32(at);
    r.header = at + 4;
    if (hlen > limit - r.header) Fail(at, std::string("a ") + what + " header of " + std::to_string(hlen) + " bytes runs past the end");
    r.header_end = r.header + hlen;
    if (limit - r.header_end < 4) Fail(r.header_end, std::string("a ") + what + " cut short (no room for its data length)");
    const std::uint32_t dlen = Le32(r.header_end);
    r.data = r.header_end + 4;
    if (dlen > limit - r.data) Fail(r.header_end, std::string("a ") + what + " data of " + std::to_string(dlen) + " bytes runs past the end");
    r.end = r.data + dlen;
    for (std::size_t f = r.header; f < r.header_end;) {
      if (r.header_end - f < 4) Fail(f, "a header field cut short");
      const std::uint32_t flen = Le32(f);
      if (flen > r.header_end - f - 4) Fail(f, "a header field of " + std::to_string(flen) + " bytes runs past its header");
      const std::string_view field(b_.data() + f + 4, flen);
      const std::size_t eq = field.find('=');
      if (eq == std::string_view::npos) Fail(f, "a header field without '='");
      r.fields[std::string(field.substr(0, eq))] = field.substr(eq + 1);
      f += 4 + flen;
    }
    const auto op = r.fields.find("op");
    if (op == r.fields.end() || op->second.size() != 1) Fail(at, std::string("a ") + what + " without a one-byte op field");
    r.op = static_cast<std::uint8_t>(op->second[0]);
    return r;
  }

  std::string_view Field(const Record& r, const char* name, std::size_t size) const {
    const auto it = r.fields.find(name);
    if (it == r.fields.end()) Fail(r.start, std::string("a record of op ") + Hex(r.op) + " without its field " + name);
    if (size && it->second.size() != size)
      Fail(r.start, std::string("field ") + name + " of " + std::to_string(it->second.size()) + " bytes (expected " +
                        std::to_string(size) + ")");
    return it->second;
  }
  std::uint64_t U64(const Record& r, const char* name) const {
    std::uint64_t v;
    std::memcpy(&v, Field(r, name, 8).data(), 8);
    return v;
  }
  std::uint32_t U32(const Record& r, const char* name) const {
    std::uint32_t v;
    std::memcpy(&v, Field(r, name, 4).data(), 4);
    return v;
  }

  void CheckChunk(const Record& r) {
    ++s_.chunks;
    const std::string_view compression = Field(r, "compression", 0);
    const std::uint32_t size = U32(r, "size");
    chunk_starts_.insert(r.start);
    last_chunk_size_ = size;
    last_chunk_plain_ = compression == "none";
    last_chunk_messages_.clear();
    if (compression == "bz2" || compression == "lz4") {
      ++s_.compressed_chunks;
      if (size > kMaxChunkBytes) Fail(r.start, "a chunk that claims " + std::to_string(size) + " bytes uncompressed");
      return;
    }
    if (compression != "none") Fail(r.start, "unknown chunk compression '" + std::string(compression) + "'");
    if (size != r.end - r.data)
      Fail(r.start, "an uncompressed chunk whose size field (" + std::to_string(size) + ") is not its data length (" +
                        std::to_string(r.end - r.data) + ")");
    for (std::size_t at = r.data; at < r.end;) {
      Record in = ReadRecord(at, r.end, "chunk record");
      if (in.op == kMessageData) {
        U32(in, "conn");
        U64(in, "time");
        ++s_.messages_in_plain_chunks;
        last_chunk_messages_.insert(at - r.data);
      } else if (in.op == kConnection) {
        CheckConnection(in);
      } else {
        Fail(at, "a record of op " + Hex(in.op) + " inside a chunk");
      }
      at = in.end;
    }
  }

  void CheckIndex(const Record& r) {
    const std::uint32_t ver = U32(r, "ver"), count = U32(r, "count");
    U32(r, "conn");
    if (ver != 1) Fail(r.start, "index data of version " + std::to_string(ver) + " (expected 1)");
    if (static_cast<std::uint64_t>(count) * 12 != r.end - r.data)
      Fail(r.start, "index data of " + std::to_string(count) + " entries in " + std::to_string(r.end - r.data) + " bytes");
    if (chunk_starts_.empty()) Fail(r.start, "index data before any chunk");
    for (std::uint32_t k = 0; k < count; ++k) {
      const std::uint32_t offset = Le32(r.data + 12 * k + 8);
      if (offset >= last_chunk_size_ || (last_chunk_plain_ && !last_chunk_messages_.count(offset)))
        Fail(r.data + 12 * k, "an index entry points at byte " + std::to_string(offset) +
                                  " of its chunk, where no message record starts");
    }
  }

  void CheckConnection(const Record& r) {
    ++s_.connections;
    U32(r, "conn");
    Field(r, "topic", 0);
    // Its data is a connection header: fields as in a record header.
    for (std::size_t f = r.data; f < r.end;) {
      if (r.end - f < 4) Fail(f, "a connection header field cut short");
      const std::uint32_t flen = Le32(f);
      if (flen > r.end - f - 4) Fail(f, "a connection header field of " + std::to_string(flen) + " bytes runs past it");
      if (std::string_view(b_.data() + f + 4, flen).find('=') == std::string_view::npos)
        Fail(f, "a connection header field without '='");
      f += 4 + flen;
    }
  }

  std::uint64_t CheckChunkInfo(const Record& r) {
    const std::uint32_t ver = U32(r, "ver"), count = U32(r, "count");
    U64(r, "start_time");
    U64(r, "end_time");
    if (ver != 1) Fail(r.start, "chunk info of version " + std::to_string(ver) + " (expected 1)");
    if (static_cast<std::uint64_t>(count) * 8 != r.end - r.data)
      Fail(r.start, "chunk info of " + std::to_string(count) + " connections in " + std::to_string(r.end - r.data) + " bytes");
    return U64(r, "chunk_pos");
  }

  std::string path_;
  std::string_view b_;
  BagFormatSummary s_;
  std::set<std::uint64_t> record_starts_, chunk_starts_;
  std::uint32_t last_chunk_size_ = 0;
  bool last_chunk_plain_ = false;
  std::set<std::uint64_t> last_chunk_messages_;
};

}  // namespace

BagFormatSummary CheckBagFormat(const std::string& path) {
  // Mapped, not read: a bag of many GB is walked without holding it in memory.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw DataError(path + ": cannot open the bag: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw DataError(path + ": not a regular file");
  }
  const std::size_t size = static_cast<std::size_t>(st.st_size);
  if (size == 0) {
    ::close(fd);
    return Checker(path, std::string_view()).Run();
  }
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) throw DataError(path + ": cannot map the bag: " + std::strerror(errno));
  ::madvise(map, size, MADV_SEQUENTIAL);
  struct Unmap {
    void* p;
    std::size_t n;
    ~Unmap() { ::munmap(p, n); }
  } unmap{map, size};
  return Checker(path, std::string_view(static_cast<const char*>(map), size)).Run();
}

}  // namespace kestrel::rosbag_source
