#include "evaluation/truth_track.hpp"

#include <algorithm>

#include "kestrel/error.hpp"

namespace kestrel {

void TruthTrack::Add(const Measurement& m) {
  const bool pose = m.type == "pose" && m.values.size() == 7;
  const bool position = m.type == "position" && m.values.size() == 3;
  if (!pose && !position)
    throw DataError(m.origin + ": truth topic '" + m.topic +
                    "' must carry type pose (x y z qx qy qz qw) or position (x y z), found " + m.type);
  if (typed_ && pose != has_attitude_)
    throw DataError(m.origin + ": truth topic '" + m.topic + "' mixes poses and positions");
  typed_ = true;
  has_attitude_ = pose;
  if (!m.values.allFinite()) throw DataError(m.origin + ": truth is not finite");
  if (!stamps_.empty() && m.stamp <= stamps_.back())
    throw DataError(m.origin + ": truth stamps must increase");
  if (position) {
    stamps_.push_back(m.stamp);
    p_.push_back(m.values.head<3>());
    q_.push_back(Eigen::Quaterniond::Identity());
    return;
  }
  Eigen::Quaterniond q(m.values[6], m.values[3], m.values[4], m.values[5]);
  if (std::abs(q.norm() - 1.0) > 1e-3)
    throw DataError(m.origin + ": truth quaternion is not unit (norm " + std::to_string(q.norm()) + ")");
  stamps_.push_back(m.stamp);
  p_.push_back(m.values.head<3>());
  q_.push_back(q.normalized());
}

std::optional<NavState> TruthTrack::At(Time t) const {
  if (stamps_.empty() || t < stamps_.front() || t > stamps_.back()) return std::nullopt;
  auto it = std::upper_bound(stamps_.begin(), stamps_.end(), t);
  std::size_t j = std::min<std::size_t>(it - stamps_.begin(), stamps_.size() - 1);
  std::size_t i = j == 0 ? 0 : j - 1;
  if (stamps_.size() == 1) i = j = 0;
  NavState x;
  double a = i == j ? 0.0 : ToSeconds(t - stamps_[i]) / ToSeconds(stamps_[j] - stamps_[i]);
  x.p_W = (1 - a) * p_[i] + a * p_[j];
  x.q_WB = q_[i].slerp(a, q_[j]);
  // Central difference over neighbouring samples.
  std::size_t lo = i == 0 ? 0 : i - (a < 0.5 && i > 0 ? 1 : 0);
  std::size_t hi = std::min(j + (a >= 0.5 && j + 1 < stamps_.size() ? 1 : 0), stamps_.size() - 1);
  if (hi == lo) {
    lo = i;
    hi = j;
  }
  if (hi > lo) x.v_W = (p_[hi] - p_[lo]) / ToSeconds(stamps_[hi] - stamps_[lo]);
  return x;
}

bool TruthTrack::Settled(Time t) const {
  auto it = std::upper_bound(stamps_.begin(), stamps_.end(), t);
  return stamps_.end() - it >= 2;
}

void TruthTrack::DropBefore(Time t) {
  // At(t') reads samples from upper_bound(t') - 2 on.
  const auto it = std::upper_bound(stamps_.begin(), stamps_.end(), t);
  const std::ptrdiff_t n = (it - stamps_.begin()) - 2;
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    stamps_.pop_front();
    p_.pop_front();
    q_.pop_front();
  }
}

}  // namespace kestrel
