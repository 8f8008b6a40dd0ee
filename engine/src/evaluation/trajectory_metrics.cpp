#include "evaluation/trajectory_metrics.hpp"

#include <cmath>

#include "kestrel/so3.hpp"

namespace kestrel {

void MetricsAccumulator::Acc::Add(double e) {
  sum2 += e * e;
  max = std::max(max, std::abs(e));
}

AxisStats MetricsAccumulator::Acc::Get(int n) const { return {n ? std::sqrt(sum2 / n) : 0.0, max}; }

void MetricsAccumulator::Add(const NavState& e, const NavState& t) {
  ++samples_;
  const Eigen::Vector3d dp = e.p_W - t.p_W;
  for (int i = 0; i < 3; ++i) pos_[i].Add(dp[i]);
  pos3_.Add(dp.norm());
  vel3_.Add((e.v_W - t.v_W).norm());
  const Eigen::Vector3d a = so3::RollPitchYaw(e.R_WB()), b = so3::RollPitchYaw(t.R_WB());
  for (int i = 0; i < 3; ++i) rpy_[i].Add(so3::WrapAngle(a[i] - b[i]));
  ang_.Add(so3::Log(Eigen::Quaterniond(t.q_WB.conjugate() * e.q_WB)).norm());
}

TrajectoryMetrics MetricsAccumulator::Get() const {
  TrajectoryMetrics m;
  m.samples = samples_;
  for (int i = 0; i < 3; ++i) {
    m.position_axes[i] = pos_[i].Get(samples_);
    m.attitude_rpy[i] = rpy_[i].Get(samples_);
  }
  m.position_3d = pos3_.Get(samples_);
  m.velocity_3d = vel3_.Get(samples_);
  m.attitude_angle = ang_.Get(samples_);
  return m;
}

TrajectoryMetrics ComputeMetrics(const std::vector<EstimatedState>& estimate, const TruthTrack& truth) {
  MetricsAccumulator acc;
  for (const auto& e : estimate)
    if (auto t = truth.At(e.stamp)) acc.Add(e.x, *t);
  return acc.Get();
}

}  // namespace kestrel
