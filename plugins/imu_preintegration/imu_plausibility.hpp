// Set-up doubts about an IMU stream, from its first seconds: a specific force
// whose mean is far from g (or about 1: logged in g), rates beyond any MEMS
// gyro's range or sustained as a spinning body's (logged in deg/s?). Not
// flagged: small rates of a still IMU in deg/s (a 13 deg/s bias read as
// 0.23 rad/s looks like the steady yaw turn of the figure-eight example: the
// IMU alone cannot tell them apart).
// Read as SI, such data gives a wrong solution without any error; the motion
// model reports these through FactorContext::Warn (a health warning).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "kestrel/time.hpp"

namespace kestrel::imu {

class ImuPlausibility {
 public:
  /// `span`: how much of the start to look at; `gravity`: |g| of the model, m/s^2.
  ImuPlausibility(Time span, double gravity) : span_(span), gravity_(gravity) {}

  /// One sample (m/s^2, rad/s as read); ignored once the span is complete.
  void Add(Time stamp, const Eigen::Vector3d& a, const Eigen::Vector3d& w);
  /// True once a sample past the span has arrived (the span is covered).
  bool Ready() const { return complete_; }
  /// The doubts, each a sentence naming the figures and what to check.
  std::vector<std::string> Findings() const;

  // Limits (documented in docs/pipeline.md 15.8, `plausibility`).
  static constexpr double kMaxRate = 35.0;         ///< rad/s: 2000 deg/s, the widest common MEMS range
  static constexpr double kMaxMeanRate = 5.0;      ///< rad/s (286 deg/s) sustained over the span: a spinning body

 private:
  Time span_;
  double gravity_;
  long n_ = 0;
  bool complete_ = false;
  Time first_ = 0, last_ = 0;
  double sum_a_ = 0, sum_w_ = 0, max_w_ = 0;
};

}  // namespace kestrel::imu
