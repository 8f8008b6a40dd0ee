#include "kestrel/plugin.hpp"
#include "ros_messages.hpp"
#include "ros_source_schema.hpp"
#include "rosbag_source.hpp"

namespace {

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "rosbag";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kDataSource;
  d.summary = "selected topics of a ROS1 bag (librosbag_storage), converted by message type, in stamp order";
  d.description = R"(Reads a ROS1 bag (format 2.0, any compression rosbag supports) and delivers the configured
topics as Kestrel measurements, merged in nondecreasing stamp order.

```yaml
data:
  source: rosbag
  file: test1.bag                 # relative to the pipeline file
  stamp: header                   # header (default) or receive
  reorder_window_s: 0.5
  topics:
    /imu/data: {type: imu}
    /husky_velocity_controller/odom: {type: velocity}     # field twist.twist.linear (body frame)
    /odom_position: {type: position, field: pose.pose.position, frame_id: odom}
    /imu/orientation: {ros_topic: /imu/data, type: orientation}   # a second stream of one bag topic
```

**Type mapping.** Each topic's ROS type is read from the bag; `type:` chooses the Kestrel
measurement type, `field:` the message field where a type offers several (default: the one
listed first). Anything else is a configuration error that says what the topic's ROS type can
produce.

)" + kestrel::ros_common::ConversionTableMarkdown(kestrel::ros_common::Infos(kestrel::rosbag_source::Conversions())) +
                  R"(
)" + kestrel::ros_common::StreamDocs() + R"(
**Errors** name the bag file, the topic and the message index (0-based within the topic; the
same index is in each measurement's origin, `<file>:<topic>#<index>`): a missing file, a file
that is not a bag or is truncated or unindexed (rosbag's message is included), a ROS 2 bag (which names the `rosbag2` source), a configured
topic not in the bag (the bag's topics, types and message counts are listed), an unsupported
ROS type or Kestrel type, a message definition (md5sum) other than this build's, NaN or Inf in
a value or covariance, a message that does not decode, a configured topic with no messages.

**Damaged bags.** librosbag trusts its input: corrupted bytes crashed it (a SEGV in
`Bag::readHeaderFromBuffer`, a heap overflow in `ros::Header::parse` under `Bag::open`). Before
librosbag opens a bag, the source walks the bag's records itself (`bag_format_check.cpp`, the
file mapped, not read into memory): every record's header and data length must fit in the
file or its chunk, every header field in its header (`name=value`), the fixed-size fields must
have their size, and the bag header's index position, each chunk info's chunk position and
each index entry's offset must point at a record of the right kind. A defect is an error
naming the file and the byte ('not a valid ROS bag: a chunk record header of 4294967280 bytes
runs past the end at byte 4117'). Inside compressed chunks (bz2, lz4) the walk does not see;
for a bag that has them the source also reads every message once in a child process
(`fork`): a crash there is an error naming the file ('a corrupt ROS bag: reading it crashes
librosbag (signal 11, ...)'), at the cost of one more read of the bag.)";
  d.schema.Path("file", "the ROS1 bag (relative to the pipeline file)");
  kestrel::ros_common::AddStreamParams(d.schema);
  d.make_source = [](const kestrel::SourceSetup& s) {
    return std::make_unique<kestrel::rosbag_source::RosbagSource>(s);
  };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
