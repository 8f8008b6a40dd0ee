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

/// How the estimate is aligned to the truth before the errors are taken (as
/// in rpg_trajectory_evaluation and evo): none; SE(3) (rotation and
/// translation, least squares over the positions, Umeyama); Sim(3) (with a
/// scale); posyaw (yaw about the world z axis and translation).
enum class Alignment { kNone, kSe3, kSim3, kPosYaw };
const char* AlignmentName(Alignment a);

struct TrajectoryMetrics {
  int samples = 0;
  bool attitude = true;  ///< the truth has attitude (else attitude_* are not computed)
  Alignment alignment = Alignment::kNone;
  Eigen::Matrix3d R_align = Eigen::Matrix3d::Identity();  ///< p_truth ~ s R p_est + t
  Eigen::Vector3d t_align = Eigen::Vector3d::Zero();
  double scale = 1.0;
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
  /// Without an alignment the metrics are accumulated one state at a time;
  /// with one, the state pairs are kept (7 + 7 numbers each) until Get().
  explicit MetricsAccumulator(Alignment alignment = Alignment::kNone) : alignment_(alignment) {}
  /// One estimated state against the truth at its time; `truth_attitude`
  /// false: the truth is a position only.
  void Add(const NavState& estimate, const NavState& truth, bool truth_attitude = true);
  TrajectoryMetrics Get() const;

 private:
  struct Acc {
    double sum2 = 0, max = 0;
    void Add(double e);
    AxisStats Get(int n) const;
  };
  void Accumulate(const NavState& estimate, const NavState& truth, bool truth_attitude);
  Alignment alignment_;
  bool attitude_ = true;
  std::vector<std::pair<NavState, NavState>> pairs_;  ///< with an alignment
  int samples_ = 0;
  Acc pos_[3], pos3_, vel3_, rpy_[3], ang_;
};

TrajectoryMetrics ComputeMetrics(const std::vector<EstimatedState>& estimate, const TruthTrack& truth);

}  // namespace kestrel
