// A truth measurement (type "pose") for tests of the truth track and metrics.
#pragma once

#include <Eigen/Geometry>

#include "kestrel/measurement.hpp"

namespace kestrel::test {

inline Measurement TruthPose(Time t, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  Measurement m;
  m.stamp = t;
  m.topic = "/truth";
  m.type = "pose";
  m.values.resize(7);
  m.values << p, q.x(), q.y(), q.z(), q.w();
  m.origin = "test";
  return m;
}

}  // namespace kestrel::test
