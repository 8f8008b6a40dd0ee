#include "decompress.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>

namespace kestrel::rosbag2 {

namespace {

/// The first output buffer; it doubles whenever the decompressor fills it.
constexpr std::uint64_t kFirstBuffer = std::uint64_t{1} << 20;

/// Grows `out` (doubling, at most to `max_out`); false when it is at `max_out` already.
bool Grow(std::vector<std::uint8_t>* out, std::uint64_t max_out) {
  if (out->size() >= max_out) return false;
  out->resize(std::min<std::uint64_t>(max_out, std::max<std::uint64_t>(kFirstBuffer, 2 * out->size())));
  return true;
}

std::runtime_error TooLong(const char* codec, std::uint64_t max_out) {
  return std::runtime_error(std::string(codec) + ": it decompresses to more than " + std::to_string(max_out) + " bytes");
}

}  // namespace

void ZstdInflate(const std::uint8_t* src, std::size_t n, std::uint64_t max_out, std::vector<std::uint8_t>* out) {
  std::unique_ptr<ZSTD_DStream, decltype(&ZSTD_freeDStream)> ds(ZSTD_createDStream(), &ZSTD_freeDStream);
  if (!ds) throw std::runtime_error("zstd: no decompression context");
  out->clear();
  std::size_t pos = 0;
  ZSTD_inBuffer in{src, n, 0};
  while (true) {
    if (pos == out->size() && !Grow(out, max_out)) {
      // Full: the frame may still be complete (its last byte consumed, nothing left to flush).
      std::uint8_t probe = 0;
      ZSTD_outBuffer o{&probe, 1, 0};
      const std::size_t r = ZSTD_decompressStream(ds.get(), &o, &in);
      if (!ZSTD_isError(r) && r == 0 && o.pos == 0) break;
      throw TooLong("zstd", max_out);
    }
    ZSTD_outBuffer o{out->data(), out->size(), pos};
    const std::size_t r = ZSTD_decompressStream(ds.get(), &o, &in);
    pos = o.pos;
    if (ZSTD_isError(r)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(r));
    if (r == 0) break;  // the frame is complete
    if (o.pos < o.size && in.pos == in.size) throw std::runtime_error("zstd: the frame is cut short");
  }
  out->resize(pos);
}

void Lz4Inflate(const std::uint8_t* src, std::size_t n, std::uint64_t max_out, std::vector<std::uint8_t>* out) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION)))
    throw std::runtime_error("lz4: no decompression context");
  std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(raw, &LZ4F_freeDecompressionContext);
  out->clear();
  std::size_t in_pos = 0, pos = 0, r = 1;
  while (r != 0) {
    if (pos == out->size() && !Grow(out, max_out)) throw TooLong("lz4", max_out);
    std::size_t in_n = n - in_pos, out_n = out->size() - pos;
    r = LZ4F_decompress(ctx.get(), out->data() + pos, &out_n, src + in_pos, &in_n, nullptr);
    if (LZ4F_isError(r)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(r));
    in_pos += in_n;
    pos += out_n;
    if (r != 0 && in_n == 0 && out_n == 0 && pos < out->size())
      throw std::runtime_error(in_pos == n ? "lz4: the frame is cut short" : "lz4: no progress (damaged)");
  }
  out->resize(pos);
}

}  // namespace kestrel::rosbag2
