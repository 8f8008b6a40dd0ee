// Role "data source": delivers measurements of all topics in time order.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/measurement.hpp"
#include "kestrel/params.hpp"

namespace kestrel {

struct TopicInfo {
  std::string name;    ///< "/uav/imu"
  std::string type;    ///< measurement type, e.g. "imu"
  std::string origin;  ///< where it is read from (a file), for messages
  /// The frame of the topic's first message, when the source can tell at set-up
  /// (a ROS message's header.frame_id, for sensor-frame types); "" otherwise.
  /// The engine checks it against the consumer's sensor_frame before the run, as
  /// it checks every measurement's frame_id during it.
  std::string frame_id;
};

struct SourceSetup {
  Params params;  ///< validated; path parameters are already absolute
};

class DataSource {
 public:
  virtual ~DataSource() = default;
  /// Every topic the source provides. Known before the first Next().
  virtual std::vector<TopicInfo> Topics() const = 0;
  /// The next measurement of any topic in nondecreasing stamp order, or
  /// nullopt at the end. Throws DataError naming file and line (or message)
  /// on bad data.
  virtual std::optional<Measurement> Next() = 0;
  /// Measurements the source left out on purpose (e.g. duplicate rows under
  /// a topic's duplicate policy): topic -> reason -> count, for summary.json.
  /// Default: none.
  virtual std::map<std::string, std::map<std::string, long>> Dropped() const { return {}; }
};

}  // namespace kestrel
