#include "kestrel/plugin.hpp"
#include "ros_messages.hpp"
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

)" + kestrel::rosbag_source::ConversionTableMarkdown() +
                  R"(
`sensor_msgs/NavSatFix` gives `geodetic` measurements (latitude, longitude, altitude); the
`gnss_position` factor converts them to the local world frame (GeographicLib).

**Streams.** Each key of `topics:` is a stream the pipeline consumes; it reads the bag topic of
the same name, or the one `ros_topic:` names, so that one bag topic can give several streams
(a `sensor_msgs/Imu`'s rates as `imu` and its attitude as `orientation`).

**Frames.** Values are passed on as they are in the message: no transforms are applied here.
For the types that are in a sensor's frame (`imu` and `orientation` from `sensor_msgs/Imu`,
Odometry `velocity`) the message's frame id goes with the measurement, and the engine checks it
against the consumer's `sensor_frame:` (or the body's frame when it names none): a frame
without its declared transform is an error that says which transform to declare
(docs/pipeline.md, "Frames and extrinsics").
Positions and poses are taken to be in the pipeline's world frame (their `header.frame_id`);
an IMU is in its own frame; `nav_msgs/Odometry` velocity is `twist.twist.linear`, which ROS
defines in the **child frame** (`child_frame_id`, the body), so consume it with
`frame: body`. `frame_id:` (optional, per topic) makes every message's `header.frame_id`
(`child_frame_id` for Odometry velocity) be checked against the given name (a leading `/` is
ignored). Quaternions are `x y z w` (Hamilton), as in ROS and Kestrel's `pose`; they must be unit
(within 1e-3).

**Covariance.** Where the message carries one (ROS convention: element 0 = -1 means "not
given", all zeros "unknown", both leave `Measurement::covariance` empty), it is copied as the
table says. For `pose` it is the message's 6x6 over (position, rotation vector), not over the
seven values.

**Stamps.** `stamp: header` (default; per topic `stamp:` overrides) uses `header.stamp`,
`stamp: receive` the time the bag recorded the message. Types without a header (`std_msgs/*`)
always use the receive time. ROS time (`sec`, `nsec`) becomes integer nanoseconds exactly. A
header stamp of 0 (not set by the publisher) is an error. Within a topic, stamps must increase.

**Duplicates.** A message whose stamp equals the previous one's of its stream is an error,
unless the stream says `duplicates: drop_exact` (an exact copy is dropped; the same stamp with
other values stays an error) or `duplicates: keep_last` (the later message replaces the
earlier, which must still be within `reorder_window_s` of the newest stamp). What is dropped
is counted per stream under `data_dropped` in summary.json.

**Clocks.** `time_offset_s` (per stream) is added to every stamp, after `stamp:` chose header or
receive time: a fixed offset between a sensor's clock and the others (estimating it is
separate work).

**Order.** A bag is ordered by receive time, so header stamps of different topics can be out of
order. Messages are buffered and released in stamp order once the newest stamp read is
`reorder_window_s` past them. Equal stamps are delivered in topic name order, then bag order
(a bag does not define the order of equal receive times, and the engine's result can depend
on it; the csv source orders ties the same way). A message whose stamp is earlier
than one already delivered (more than the window late) is an error naming its topic and index;
raise `reorder_window_s`. Memory is bounded by the messages within one window.

**Errors** name the bag file, the topic and the message index (0-based within the topic; the
same index is in each measurement's origin, `<file>:<topic>#<index>`): a missing file, a file
that is not a bag or is truncated or unindexed (rosbag's message is included), a configured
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
  std::vector<std::string> types;
  for (const auto& t : kestrel::MeasurementTypes()) types.push_back(t.name);
  std::vector<std::string> fields;
  for (const auto& c : kestrel::rosbag_source::Conversions()) fields.push_back(c.field);
  kestrel::ParamSchema topic;
  topic.Enum("type", types, "Kestrel measurement type to produce (see the type mapping)");
  topic.String("field", "message field to read where the ROS type offers several for `type` (default: the first listed)")
      .Optional();
  topic.Enum("stamp", {"header", "receive"}, "this topic's stamp (default: the source's `stamp`)").Optional();
  topic.String("frame_id", "if set, every message's frame id must be this").Optional();
  topic.Enum("duplicates", {"error", "drop_exact", "keep_last"},
             "a message with the previous one's stamp (of this stream): an error; dropped if it is an exact copy "
             "(other values stay an error); or it replaces the earlier one (within reorder_window_s). Dropped messages "
             "are counted in summary.json (data_dropped)")
      .Default("error");
  topic.Double("time_offset_s", "s", "added to every stamp of this stream (a sensor clock's fixed offset; a shift "
               "larger than reorder_window_s needs a larger window)").Default(0.0).Min(-3600).Max(3600);
  topic.String("ros_topic", "the bag topic to read (default: the key); several keys may read one bag topic, e.g. an "
               "Imu's rates and its orientation as two streams").Optional();
  d.schema.Path("file", "the ROS1 bag (relative to the pipeline file)");
  d.schema.Enum("stamp", {"header", "receive"}, "header.stamp of each message, or the bag's receive time")
      .Default("header");
  d.schema.Double("reorder_window_s", "s", "how far header stamps may run behind the newest stamp read")
      .Default(0.5)
      .Min(0)
      .Max(kestrel::rosbag_source::kMaxReorderWindowS);
  d.schema.Map("topics", topic, "stream name -> {type, field, stamp, frame_id, ros_topic}");
  d.make_source = [](const kestrel::SourceSetup& s) {
    return std::make_unique<kestrel::rosbag_source::RosbagSource>(s);
  };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
