// A recorded trajectory (TrajectoryRecorder::states) as numpy arrays.
#pragma once

#include <pybind11/pybind11.h>

#include <vector>

#include "io/trajectory_archive.hpp"

namespace kestrel::python {

/// {"t_ns": (N,) int64, "t": (N,) float64 seconds, "position", "velocity",
/// "accel_bias", "gyro_bias": (N,3), "quaternion": (N,4) x y z w (R_WB),
/// "sigma": (N,15) 1-sigma in tangent order or None, "pose_covariance":
/// (N,6,6) [attitude, position] or (N,3,3) [position] or None}. Missing
/// values of states without them are NaN.
pybind11::dict TrajectoryArrays(const std::vector<RecordedState>& states);

}  // namespace kestrel::python
