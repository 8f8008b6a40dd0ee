// Filling ROS message fields from simulated samples, for both bag writers (ROS1's
// roscpp classes in bag_writer.cpp, ROS 2's structs in bag2_writer.cpp): the
// messages use the same field names, so one template serves both.
#pragma once

#include <Eigen/Core>
#include <cstddef>

namespace kestrel::sim {

/// Row-major 3x3 (sensor_msgs) or the leading 3x3 block of a 6x6 (geometry_msgs): diagonal `var`.
template <class Array>
void SetDiagonal3(double var, int stride, Array* c) {
  for (int k = 0; k < 3; ++k) (*c)[static_cast<std::size_t>(k * stride + k)] = var;
}

/// v[at], v[at + 1], v[at + 2] into a message's x, y, z (Point, Vector3).
template <class Xyz>
void SetXyz(const Eigen::VectorXd& v, int at, Xyz* m) {
  m->x = v[at];
  m->y = v[at + 1];
  m->z = v[at + 2];
}

/// Position v[0..2] and quaternion v[3..6] (x y z w) into a geometry_msgs Pose.
template <class Pose>
void SetPose(const Eigen::VectorXd& v, Pose* m) {
  SetXyz(v, 0, &m->position);
  m->orientation.x = v[3];
  m->orientation.y = v[4];
  m->orientation.z = v[5];
  m->orientation.w = v[6];
}

}  // namespace kestrel::sim
