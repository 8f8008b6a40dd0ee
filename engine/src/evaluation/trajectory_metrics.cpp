#include "evaluation/trajectory_metrics.hpp"

#include <cmath>

#include "kestrel/so3.hpp"

namespace kestrel {

namespace {
struct Acc {
  double sum2 = 0, max = 0;
  void Add(double e) {
    sum2 += e * e;
    max = std::max(max, std::abs(e));
  }
  AxisStats Get(int n) const { return {n ? std::sqrt(sum2 / n) : 0.0, max}; }
};
}  // namespace

TrajectoryMetrics ComputeMetrics(const std::vector<EstimatedState>& estimate, const TruthTrack& truth) {
  TrajectoryMetrics m;
  Acc pos[3], pos3, vel3, rpy[3], ang;
  for (const auto& e : estimate) {
    auto t = truth.At(e.stamp);
    if (!t) continue;
    ++m.samples;
    Eigen::Vector3d dp = e.x.p_W - t->p_W;
    for (int i = 0; i < 3; ++i) pos[i].Add(dp[i]);
    pos3.Add(dp.norm());
    vel3.Add((e.x.v_W - t->v_W).norm());
    Eigen::Vector3d a = so3::RollPitchYaw(e.x.R_WB()), b = so3::RollPitchYaw(t->R_WB());
    for (int i = 0; i < 3; ++i) rpy[i].Add(so3::WrapAngle(a[i] - b[i]));
    ang.Add(so3::Log(Eigen::Quaterniond(t->q_WB.conjugate() * e.x.q_WB)).norm());
  }
  for (int i = 0; i < 3; ++i) {
    m.position_axes[i] = pos[i].Get(m.samples);
    m.attitude_rpy[i] = rpy[i].Get(m.samples);
  }
  m.position_3d = pos3.Get(m.samples);
  m.velocity_3d = vel3.Get(m.samples);
  m.attitude_angle = ang.Get(m.samples);
  return m;
}

}  // namespace kestrel
