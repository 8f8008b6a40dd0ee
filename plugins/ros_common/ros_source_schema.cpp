#include "ros_source_schema.hpp"

#include "ros_streams.hpp"

namespace kestrel::ros_common {

void AddStreamParams(ParamSchema& schema) {
  std::vector<std::string> types;
  for (const auto& t : MeasurementTypes()) types.push_back(t.name);
  ParamSchema topic;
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
  schema.Enum("stamp", {"header", "receive"}, "header.stamp of each message, or the bag's receive time")
      .Default("header");
  schema.Double("reorder_window_s", "s", "how far header stamps may run behind the newest stamp read")
      .Default(0.5)
      .Min(0)
      .Max(kMaxReorderWindowS);
  schema.Map("topics", topic, "stream name -> {type, field, stamp, frame_id, ros_topic}");
}

std::string StreamDocs() {
  return R"(`sensor_msgs/NavSatFix` gives `geodetic` measurements (latitude, longitude, altitude); the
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
always use the receive time. ROS time (`sec`, `nsec`/`nanosec`) becomes integer nanoseconds
exactly. A header stamp of 0 (not set by the publisher) is an error. Within a topic, stamps
must increase.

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
)";
}

}  // namespace kestrel::ros_common
