// A checked walk over the record structure of a ROS1 bag (format 2.0), before
// librosbag, which trusts every length and offset it reads, sees the file.
//
// Every record's header and data length must fit in the file (or in its
// chunk), every header field must fit in its header and hold "name=value",
// the fields librosbag reads as fixed-size integers must have that size, the
// bag header's index position, every chunk info's chunk position and every
// index entry's offset must point where a record of the right kind is. An
// uncompressed chunk's records are walked the same way; a compressed chunk's
// (bz2, lz4) are not decompressed here: its declared size is bounded, and the
// source's check process (ProbeBag) reads it. Errors name the file, the byte
// offset and what is wrong.
#pragma once

#include <cstdint>
#include <string>

namespace kestrel::rosbag_source {

struct BagFormatSummary {
  long records = 0, chunks = 0, compressed_chunks = 0, connections = 0, messages_in_plain_chunks = 0;
};

/// Throws kestrel::DataError "<path>: not a valid ROS bag: ... at byte N" on
/// the first defect.
BagFormatSummary CheckBagFormat(const std::string& path);

}  // namespace kestrel::rosbag_source
