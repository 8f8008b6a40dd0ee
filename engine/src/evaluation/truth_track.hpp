// Truth poses of a body (type "pose" measurements), interpolated at any time:
// linear in position, slerp in attitude; velocity by central differences.
#pragma once

#include <optional>
#include <vector>

#include "kestrel/measurement.hpp"
#include "kestrel/nav_state.hpp"

namespace kestrel {

class TruthTrack {
 public:
  /// Appends a pose measurement; throws DataError when it is not a pose, not
  /// finite or not after the previous one.
  void Add(const Measurement& m);
  bool empty() const { return stamps_.empty(); }
  std::size_t size() const { return stamps_.size(); }
  Time first() const { return stamps_.front(); }
  Time last() const { return stamps_.back(); }

  /// Pose and velocity at t (zero biases); nullopt outside [first, last].
  std::optional<NavState> At(Time t) const;

 private:
  std::vector<Time> stamps_;
  std::vector<Eigen::Vector3d> p_;
  std::vector<Eigen::Quaterniond> q_;
};

}  // namespace kestrel
