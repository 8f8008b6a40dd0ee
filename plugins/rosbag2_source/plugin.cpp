#include "kestrel/plugin.hpp"
#include "ros2_messages.hpp"
#include "ros_source_schema.hpp"
#include "ros_streams.hpp"
#include "rosbag2_source.hpp"

namespace {

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "rosbag2";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kDataSource;
  d.summary = "selected topics of a ROS 2 bag (MCAP or SQLite storage, CDR messages), converted by type, in stamp order";
  d.description = R"(Reads a ROS 2 bag and delivers the configured topics as Kestrel measurements, merged in
nondecreasing stamp order: the same conversions, checks and reordering as the ROS1 `rosbag`
source, from a different storage.

```yaml
data:
  source: rosbag2
  file: flight_bag                # a bag folder (metadata.yaml), or one .mcap or .db3 file
  stamp: header                   # header (default) or receive
  reorder_window_s: 0.5
  topics:
    /imu/data: {type: imu}
    /odom: {type: velocity}       # field twist.twist.linear (body frame)
    /fix: {type: geodetic}
```

**Storage.** A bag folder is read through its `metadata.yaml` (`storage_identifier` mcap or
sqlite3; its `relative_file_paths` in order, so split bags are read as one). A single file is
recognised by its first bytes. *MCAP*: chunks compressed with zstd or lz4 (frame format), or
not at all; where the file has a summary (schemas, channels, statistics, chunk index) it is
used to list the topics without reading the data and to read only the chunks that hold the
configured topics; a file without one is scanned linearly, once to list its topics, then to
read (and, for a stream whose frame id the engine checks at set-up, up to that topic's first
message). A file cut off while recording has no summary, and its cut record is an error naming
the byte. Chunk CRCs are checked. *SQLite* (.db3): the `topics` and
`messages` tables, read in (timestamp, id) order by one streaming query (rosbag2's
`timestamp_idx` makes that a walk of the index; without it SQLite sorts, in its own temporary
storage). Memory does not grow with the file: one chunk (as large as it decompresses to, at most
the size its record claims), or one row, at a time. Bag-level compression: `compression_mode:
MESSAGE` with zstd is undone per message; `FILE` is refused (decompress the bag first).

**Converting ROS1 bags.** `kestrel-ros1-to-ros2 IN.bag OUT_FOLDER [--storage mcap|sqlite3]
[--compression zstd|lz4|none]` (built with the `rosbag` source) writes a ROS1 bag's topics of
the types below as a ROS 2 bag, keeping topic names and receive times: the same pipeline then
gives the same trajectory from either bag (tested on robot_localization's test1.bag).

**Messages.** Messages must be CDR (`serialization_format: cdr`, the ROS 2 default), little or
big endian. ROS 2 type names (`sensor_msgs/msg/Imu`) map to the table below; trailing bytes
after the fields this source reads are ignored (a newer distribution's added fields). Where the
bag stores the definition (MCAP's `ros2msg` schemas), it is compared with the one this source
decodes, reduced to the primitive fields in order (comments, constants, defaults and spelling of
type names do not matter): a type of a standard name with another layout is an error naming the
first field that differs, never numbers read from the wrong bytes; fields appended at the end
are allowed. Humble's SQLite bags store no definitions: there the name is trusted.

)" + kestrel::ros_common::ConversionTableMarkdown(kestrel::ros_common::Infos(kestrel::rosbag2::Conversions()), true) +
                  R"(
)" + kestrel::ros_common::StreamDocs() + R"(
**Errors** name the bag path, the topic and the message index (0-based within the topic; the
same index is in each measurement's origin, `<path>:<topic>#<index>`), and for storage defects
the file and byte offset (MCAP) or row (SQLite): a missing path; a ROS1 bag (which names the
`rosbag` source); a folder without metadata.yaml; a storage file metadata.yaml lists but that
is missing; an unknown storage or compression (`the chunk at byte 4117 is compressed with
'brotli', which this source does not read`); a truncated or damaged record or chunk (`the
Chunk record at byte 4117 claims 65536 bytes, past the end of the file`); a configured topic
not in the bag (the bag's topics, types and message counts are listed); a ROS type this source
cannot decode (it names the type and the types it can); a non-CDR topic; a message that does
not decode (named by topic, index and byte offset); NaN or Inf in a value or covariance.)";
  d.schema.Path("file", "the ROS 2 bag: its folder (with metadata.yaml) or one .mcap or .db3 file (relative to the pipeline file)");
  kestrel::ros_common::AddStreamParams(d.schema);
  d.make_source = [](const kestrel::SourceSetup& s) { return std::make_unique<kestrel::rosbag2::Rosbag2Source>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
