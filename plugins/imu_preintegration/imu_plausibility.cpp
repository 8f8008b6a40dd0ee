#include "imu_plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace kestrel::imu {

void ImuPlausibility::Add(Time stamp, const Eigen::Vector3d& a, const Eigen::Vector3d& w) {
  if (n_ > 0 && stamp - first_ > span_) {
    complete_ = true;  // the span is covered: this sample is past it
    return;
  }
  if (n_ == 0) first_ = stamp;
  last_ = stamp;
  ++n_;
  const double an = a.norm(), wn = w.norm();
  sum_a_ += an;
  sum_w_ += wn;
  max_w_ = std::max(max_w_, wn);
}

std::vector<std::string> ImuPlausibility::Findings() const {
  std::vector<std::string> out;
  if (n_ == 0 || !(gravity_ > 0)) return out;
  const double n = static_cast<double>(n_);
  const double mean_a = sum_a_ / n;
  const double mean_w = sum_w_ / n;
  const double seconds = ToSeconds(last_ - first_);
  char buf[400];
  if (std::abs(mean_a - 1.0) < 0.2 && gravity_ > 5.0) {
    std::snprintf(buf, sizeof buf,
                  "the mean specific force over the first %.1f s is %.3g, about 1 where g is %.3g m/s^2: "
                  "is the accelerometer logged in g? (csv: units: [g, g, g, rad/s, rad/s, rad/s])",
                  seconds, mean_a, gravity_);
    out.push_back(buf);
  } else if (mean_a < 0.5 * gravity_ || mean_a > 1.5 * gravity_) {
    std::snprintf(buf, sizeof buf,
                  "the mean specific force over the first %.1f s is %.3g m/s^2, far from g = %.3g: "
                  "check the accelerometer's units and scale (csv: units:)",
                  seconds, mean_a, gravity_);
    out.push_back(buf);
  }
  if (max_w_ > kMaxRate) {
    std::snprintf(buf, sizeof buf,
                  "angular rates up to %.3g rad/s over the first %.1f s, beyond any MEMS gyro's range "
                  "(%.0f rad/s = 2000 deg/s): is the gyro logged in deg/s? (csv: units: [m/s^2, m/s^2, "
                  "m/s^2, deg/s, deg/s, deg/s])",
                  max_w_, seconds, kMaxRate);
    out.push_back(buf);
  } else if (mean_w > kMaxMeanRate) {
    std::snprintf(buf, sizeof buf,
                  "a mean angular rate of %.3g rad/s over the first %.1f s (%.0f deg/s, sustained, as on a "
                  "spinning body): is the gyro logged in deg/s? (csv: units: [m/s^2, m/s^2, m/s^2, deg/s, "
                  "deg/s, deg/s])",
                  mean_w, seconds, mean_w * 180.0 / M_PI);
    out.push_back(buf);
  }
  return out;
}

}  // namespace kestrel::imu
