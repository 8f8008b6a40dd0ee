// Truth of a body, interpolated at any time: poses (type "pose": linear in
// position, slerp in attitude) or positions only (type "position": RTK,
// Vicon markers); velocity by central differences.
#pragma once

#include <deque>
#include <optional>
#include <vector>

#include "kestrel/measurement.hpp"
#include "kestrel/nav_state.hpp"

namespace kestrel {

class TruthTrack {
 public:
  /// Appends a pose or position measurement; throws DataError when it is
  /// neither, not finite, not after the previous one, or of the other kind.
  void Add(const Measurement& m);
  /// False for position-only truth: At() then gives an identity attitude that
  /// means nothing (attitude metrics and NEES leave it out).
  bool has_attitude() const { return has_attitude_; }
  bool empty() const { return stamps_.empty(); }
  std::size_t size() const { return stamps_.size(); }
  Time first() const { return stamps_.front(); }
  Time last() const { return stamps_.back(); }

  /// Pose and velocity at t (zero biases); nullopt outside [first, last].
  std::optional<NavState> At(Time t) const;

  /// True when At(t) can no longer change as samples are added: two samples
  /// after t exist (the interpolation's and the velocity difference's).
  bool Settled(Time t) const;

  /// Forgets the samples that no At(t') with t' >= t needs (long runs:
  /// the truth is kept only around the states still to be compared).
  void DropBefore(Time t);

 private:
  std::deque<Time> stamps_;
  std::deque<Eigen::Vector3d> p_;
  std::deque<Eigen::Quaterniond> q_;
  bool has_attitude_ = true;
  bool typed_ = false;  ///< the first sample fixed has_attitude_
};

}  // namespace kestrel
