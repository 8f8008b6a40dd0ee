// Errors of an estimated trajectory against truth (docs/math.md "Metrics"),
// evaluated at the estimate's state times inside the truth's time span.
#pragma once

#include <string>
#include <vector>

#include "evaluation/truth_track.hpp"
#include "kestrel/factor_context.hpp"
#include "kestrel/nav_state.hpp"

namespace kestrel {

struct AxisStats {
  double rms = 0;
  double max = 0;  ///< max |e|
};

struct TrajectoryMetrics {
  int samples = 0;
  std::string frame;  ///< "enu" or "ned": the axes of position_axes
  AxisStats position_axes[3];  ///< x, y, z of the world frame
  AxisStats position_3d;       ///< |e|
  AxisStats velocity_3d;
  /// roll, pitch, yaw of the estimate minus those of the truth, wrapped to (-pi, pi], rad.
  AxisStats attitude_rpy[3];
  /// |Log(R_true^T R_est)|, rad.
  AxisStats attitude_angle;
};

struct EstimatedState {
  Time stamp;
  NavState x;
};

/// The metrics, one state at a time (long runs: no trajectory held).
class MetricsAccumulator {
 public:
  /// One estimated state against the truth at its time.
  void Add(const NavState& estimate, const NavState& truth);
  TrajectoryMetrics Get() const;

 private:
  struct Acc {
    double sum2 = 0, max = 0;
    void Add(double e);
    AxisStats Get(int n) const;
  };
  int samples_ = 0;
  Acc pos_[3], pos3_, vel3_, rpy_[3], ang_;
};

TrajectoryMetrics ComputeMetrics(const std::vector<EstimatedState>& estimate, const TruthTrack& truth);

}  // namespace kestrel
