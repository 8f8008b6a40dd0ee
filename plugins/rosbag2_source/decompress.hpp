// zstd and lz4 (frame format) decompression for MCAP chunks and rosbag2's per-message
// compression. The output buffer grows as the decompressor produces data, never past
// `max_out` bytes, so a size claimed by damaged bytes cannot make the reader allocate what the
// data does not hold.
#pragma once

#include <cstdint>
#include <vector>

namespace kestrel::rosbag2 {

/// Decompresses one zstd frame (`n` bytes at `src`) into `out` (resized to the output's size).
/// Throws std::runtime_error ("zstd: ...") when the frame is damaged, cut short, or would
/// produce more than `max_out` bytes.
void ZstdInflate(const std::uint8_t* src, std::size_t n, std::uint64_t max_out, std::vector<std::uint8_t>* out);

/// The same for an LZ4 frame.
void Lz4Inflate(const std::uint8_t* src, std::size_t n, std::uint64_t max_out, std::vector<std::uint8_t>* out);

}  // namespace kestrel::rosbag2
