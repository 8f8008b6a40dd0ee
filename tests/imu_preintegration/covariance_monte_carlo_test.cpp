// Monte-Carlo check of the preintegrated covariance: integrate the same
// noise-free motion many times with white noise of the stated densities added
// to every sample, and compare the sample covariance of the errors
//   e = ( Log(dR_true^T dR_noisy), dV_noisy - dV_true, dP_noisy - dP_true )
// with the covariance Preintegration propagates (docs/math.md).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "imu_preintegration/preintegration.hpp"
#include "kestrel/so3.hpp"
#include "kestrel/testing/scenario.hpp"

namespace kestrel::imu {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// Standard normal deviates from mt19937's raw output (Box-Muller), so the
/// sequence is the same with every standard library.
class Gaussian {
 public:
  explicit Gaussian(unsigned seed) : gen_(seed) {}
  double operator()() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(gen_()) + 1.0) / 4294967297.0;  // (0, 1)
    const double u2 = static_cast<double>(gen_()) / 4294967296.0;          // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    have_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }
  Vector3d Vec() {
    const double x = (*this)(), y = (*this)(), z = (*this)();
    return {x, y, z};
  }

 private:
  std::mt19937 gen_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

TEST(CovarianceMonteCarlo, DiagonalWithinFivePercent) {
  constexpr int kRuns = 20000;
  constexpr int kSamples = 200;  // 1 s at 200 Hz
  constexpr double kDt = 1.0 / 200.0;
  const Vector3d g(0.0, 0.0, -9.81);
  ImuNoise noise;
  noise.gravity_W = g;
  noise.accel_noise_density = 0.05;  // a little above the defaults, still linear:
  noise.gyro_noise_density = 0.005;  // ~5 mrad of attitude error after 1 s
  const Vector3d ba_bar(0.02, -0.01, 0.03), bg_bar(0.002, 0.001, -0.003);

  // A moving case: 1 s of the figure-of-eight, biases on the measurements
  // equal to the linearisation point.
  const testing::SmoothScenario s = testing::SmoothScenario::Figure8();
  std::vector<Vector3d> a_true(kSamples), w_true(kSamples);
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::Matrix<double, 6, 1> m = s.Imu(11.0 + k * kDt, g);
    a_true[k] = m.head<3>() + ba_bar;
    w_true[k] = m.tail<3>() + bg_bar;
  }
  Preintegration reference(noise, ba_bar, bg_bar);
  for (int k = 0; k < kSamples; ++k) reference.Integrate(a_true[k], w_true[k], kDt);
  const Matrix9d P = reference.Covariance();
  const Matrix3d dR_true_T = reference.dR().transpose();

  // Discrete white noise of a sample held dt: sigma / sqrt(dt) per axis.
  const double sa = noise.accel_noise_density / std::sqrt(kDt);
  const double sg = noise.gyro_noise_density / std::sqrt(kDt);
  Gaussian n(20240611u);
  Vector9d sum = Vector9d::Zero();
  Matrix9d sum_sq = Matrix9d::Zero();
  const Eigen::LLT<Matrix9d> P_llt(P);
  ASSERT_EQ(P_llt.info(), Eigen::Success);
  double nees_sum = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    Preintegration pim(noise, ba_bar, bg_bar);
    for (int k = 0; k < kSamples; ++k) {
      const Vector3d na = n.Vec(), ng = n.Vec();
      pim.Integrate(a_true[k] + sa * na, w_true[k] + sg * ng, kDt);
    }
    Vector9d e;
    e.segment<3>(0) = so3::Log(Matrix3d(dR_true_T * pim.dR()));
    e.segment<3>(3) = pim.dV() - reference.dV();
    e.segment<3>(6) = pim.dP() - reference.dP();
    sum += e;
    sum_sq += e * e.transpose();
    nees_sum += e.dot(P_llt.solve(e));
  }
  const Vector9d mean = sum / kRuns;
  const Matrix9d S = (sum_sq - kRuns * mean * mean.transpose()) / (kRuns - 1);

  // The relative standard error of a sample variance from N = 20000 Gaussian
  // draws is sqrt(2/N) = 1 %, so 5 % is a 5-sigma bound.
  double max_dev = 0.0;
  int worst = 0;
  for (int i = 0; i < 9; ++i) {
    const double dev = std::abs(S(i, i) / P(i, i) - 1.0);
    EXPECT_LT(dev, 0.05) << "component " << i << ": sample variance " << S(i, i) << ", propagated "
                         << P(i, i);
    if (dev > max_dev) {
      max_dev = dev;
      worst = i;
    }
  }
  // Correlations: the standard error of a sample correlation is <= 1/sqrt(N)
  // = 0.7 %; allow 0.03 (over 4 sigma) for each of the 36 pairs.
  double max_corr_dev = 0.0;
  for (int i = 0; i < 9; ++i) {
    for (int j = i + 1; j < 9; ++j) {
      const double rs = S(i, j) / std::sqrt(S(i, i) * S(j, j));
      const double rp = P(i, j) / std::sqrt(P(i, i) * P(j, j));
      EXPECT_NEAR(rs, rp, 0.03) << "correlation of components " << i << " and " << j;
      max_corr_dev = std::max(max_corr_dev, std::abs(rs - rp));
    }
  }
  // Mean NEES: expected 9, standard error sqrt(2*9/N) = 0.03.
  const double nees = nees_sum / kRuns;
  EXPECT_NEAR(nees, 9.0, 0.15);
  // The errors are zero-mean to first order: |mean| within 5 standard errors.
  for (int i = 0; i < 9; ++i)
    EXPECT_LT(std::abs(mean(i)), 5.0 * std::sqrt(P(i, i) / kRuns)) << "component " << i;

  std::printf(
      "[ monte carlo ] %d runs: max |sample/propagated - 1| on the diagonal = %.4f "
      "(component %d), max correlation difference = %.4f, mean NEES = %.3f (9 expected)\n",
      kRuns, max_dev, worst, max_corr_dev, nees);
  ::testing::Test::RecordProperty("max_diagonal_relative_deviation", std::to_string(max_dev));
}

}  // namespace
}  // namespace kestrel::imu
