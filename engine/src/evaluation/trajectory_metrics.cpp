#include "evaluation/trajectory_metrics.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "kestrel/so3.hpp"

namespace kestrel {

void MetricsAccumulator::Acc::Add(double e) {
  sum2 += e * e;
  max = std::max(max, std::abs(e));
}

AxisStats MetricsAccumulator::Acc::Get(int n) const { return {n ? std::sqrt(sum2 / n) : 0.0, max}; }

const char* AlignmentName(Alignment a) {
  switch (a) {
    case Alignment::kNone: return "none";
    case Alignment::kSe3: return "se3";
    case Alignment::kSim3: return "sim3";
    case Alignment::kPosYaw: return "posyaw";
  }
  return "?";
}

void MetricsAccumulator::Add(const NavState& e, const NavState& t, bool truth_attitude) {
  attitude_ = attitude_ && truth_attitude;
  if (alignment_ != Alignment::kNone) {
    pairs_.emplace_back(e, t);
    return;
  }
  Accumulate(e, t, truth_attitude);
}

void MetricsAccumulator::Accumulate(const NavState& e, const NavState& t, bool truth_attitude) {
  ++samples_;
  const Eigen::Vector3d dp = e.p_W - t.p_W;
  for (int i = 0; i < 3; ++i) pos_[i].Add(dp[i]);
  pos3_.Add(dp.norm());
  vel3_.Add((e.v_W - t.v_W).norm());
  if (!truth_attitude) return;
  const Eigen::Vector3d a = so3::RollPitchYaw(e.R_WB()), b = so3::RollPitchYaw(t.R_WB());
  for (int i = 0; i < 3; ++i) rpy_[i].Add(so3::WrapAngle(a[i] - b[i]));
  ang_.Add(so3::Log(Eigen::Quaterniond(t.q_WB.conjugate() * e.q_WB)).norm());
}

namespace {

/// p_truth ~ s R p_est + t over the pairs' positions.
void Align(Alignment a, const std::vector<std::pair<NavState, NavState>>& pairs, Eigen::Matrix3d* R,
           Eigen::Vector3d* t, double* s) {
  const Eigen::Index n = static_cast<Eigen::Index>(pairs.size());
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    src.col(i) = pairs[static_cast<std::size_t>(i)].first.p_W;
    dst.col(i) = pairs[static_cast<std::size_t>(i)].second.p_W;
  }
  *R = Eigen::Matrix3d::Identity();
  *t = Eigen::Vector3d::Zero();
  *s = 1.0;
  if (n == 0) return;
  const Eigen::Vector3d ms = src.rowwise().mean(), md = dst.rowwise().mean();
  if (a == Alignment::kPosYaw || n < 3) {
    // Yaw about z: maximise sum (R_z(y) a_i) . b_i over the centred horizontal components.
    double sc = 0, ss = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d u = src.col(i) - ms, v = dst.col(i) - md;
      sc += u.x() * v.x() + u.y() * v.y();
      ss += u.x() * v.y() - u.y() * v.x();
    }
    const double yaw = a == Alignment::kPosYaw && (sc != 0 || ss != 0) ? std::atan2(ss, sc) : 0.0;
    *R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    *t = md - *R * ms;
    return;
  }
  const Eigen::Matrix4d T = Eigen::umeyama(src, dst, a == Alignment::kSim3);
  *s = a == Alignment::kSim3 ? std::cbrt(T.topLeftCorner<3, 3>().determinant()) : 1.0;
  *R = T.topLeftCorner<3, 3>() / *s;
  *t = T.topRightCorner<3, 1>();
}

}  // namespace

TrajectoryMetrics MetricsAccumulator::Get() const {
  if (alignment_ != Alignment::kNone) {
    MetricsAccumulator aligned;
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    double s = 1;
    Align(alignment_, pairs_, &R, &t, &s);
    const Eigen::Quaterniond q(R);
    for (const auto& [e, tr] : pairs_) {
      NavState x = e;
      x.p_W = s * (R * e.p_W) + t;
      x.v_W = s * (R * e.v_W);
      x.q_WB = (q * e.q_WB).normalized();
      aligned.Accumulate(x, tr, attitude_);
    }
    TrajectoryMetrics m = aligned.Get();
    m.alignment = alignment_;
    m.R_align = R;
    m.t_align = t;
    m.scale = s;
    m.attitude = attitude_;
    return m;
  }
  TrajectoryMetrics m;
  m.attitude = attitude_;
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
    if (auto t = truth.At(e.stamp)) acc.Add(e.x, *t, truth.has_attitude());
  return acc.Get();
}

}  // namespace kestrel
