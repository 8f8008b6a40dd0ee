// Micro-benchmark: IMU preintegration per sample (plugins/imu_preintegration),
// with bias Jacobians and the 9x9 covariance, against two baselines measured in
// the same run:
//   * DeltasOnly: the same dR, dV, dP update without Jacobians or covariance
//     (the floor: what any integrator must do per sample);
//   * NaiveDense15: the same deltas and bias Jacobians, with the covariance
//     propagated the textbook way, as a dense 15x15 Sigma' = A Sigma A^T + B Q B^T
//     over [dphi, dv, dp, dba, dbg] (what a straightforward implementation does).
// Each benchmark integrates one state interval (Arg = samples per interval: 20 is
// the study's 200 Hz IMU between 10 Hz states) from a fresh accumulator, so the
// set-up cost of an interval is included. The counter `per_sample` is the time
// per IMU sample (read it as seconds: "45n" = 45 ns).
//
//   build/bin/kestrel_bench_preintegration [--benchmark_repetitions=5 ...]
//
// docs/performance.md reports the figures; scripts/bench.sh runs it.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "imu_preintegration/preintegration.hpp"
#include "kestrel/so3.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using kestrel::imu::ImuNoise;
using kestrel::imu::ImuSample;
using kestrel::imu::Preintegration;

constexpr double kDt = 0.005;  // 200 Hz
constexpr int kPool = 4096;    // distinct samples, cycled (defeats constant folding)

// A quadcopter-like stream: gravity plus manoeuvre on the accelerometer, slow
// rotation on the gyro, white noise on both.
const std::vector<ImuSample>& Samples() {
  static const std::vector<ImuSample> samples = [] {
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0.0, 1.0);
    std::vector<ImuSample> s(kPool);
    for (int k = 0; k < kPool; ++k) {
      const double t = k * kDt;
      s[k].stamp = static_cast<kestrel::Time>(k) * 5'000'000;
      s[k].a_m = Vector3d(0.4 * std::sin(0.7 * t), 0.3 * std::cos(0.5 * t), 9.81) +
                 0.3 * Vector3d(n(rng), n(rng), n(rng));
      s[k].w_m = Vector3d(0.1 * std::sin(0.3 * t), 0.08 * std::cos(0.4 * t), 0.2) +
                 0.03 * Vector3d(n(rng), n(rng), n(rng));
    }
    return s;
  }();
  return samples;
}

const Vector3d kBa(0.02, -0.01, 0.03);
const Vector3d kBg(0.001, 0.002, -0.001);

void PerSample(benchmark::State& state) {
  state.counters["per_sample"] = benchmark::Counter(
      static_cast<double>(state.range(0)),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

// The plugin's Integrate: deltas, bias Jacobians, 9x9 covariance.
void BM_Preintegration_Full(benchmark::State& state) {
  const auto& s = Samples();
  const int n = static_cast<int>(state.range(0));
  const ImuNoise noise;
  int k = 0;
  for (auto _ : state) {
    Preintegration pim(noise, kBa, kBg);
    for (int i = 0; i < n; ++i) {
      pim.Integrate(s[k].a_m, s[k].w_m, kDt);
      k = (k + 1) & (kPool - 1);
    }
    benchmark::DoNotOptimize(pim.Covariance().data());
    benchmark::DoNotOptimize(pim.J_p_bg().data());
    benchmark::ClobberMemory();
  }
  PerSample(state);
}

// What the motion model calls: IntegrateSamples over a stamped interval
// (zero-order hold, sample lookup included).
void BM_Preintegration_IntegrateSamples(benchmark::State& state) {
  const auto& s = Samples();
  const int n = static_cast<int>(state.range(0));
  const ImuNoise noise;
  int k = 0;
  for (auto _ : state) {
    Preintegration pim(noise, kBa, kBg);
    const int k0 = k + n < kPool ? k : 0;
    kestrel::imu::IntegrateSamples(s, s[k0].stamp, s[k0 + n].stamp, &pim);
    k = k0 + n;
    benchmark::DoNotOptimize(pim.Covariance().data());
    benchmark::ClobberMemory();
  }
  PerSample(state);
}

// Baseline 1: the deltas alone, in the plugin's update order.
void BM_Baseline_DeltasOnly(benchmark::State& state) {
  const auto& s = Samples();
  const int n = static_cast<int>(state.range(0));
  int k = 0;
  for (auto _ : state) {
    Matrix3d dR = Matrix3d::Identity();
    Vector3d dV = Vector3d::Zero(), dP = Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      const Vector3d a = s[k].a_m - kBa;
      const Vector3d w = s[k].w_m - kBg;
      const Vector3d dRa = dR * a;
      dP += dV * kDt + 0.5 * dRa * kDt * kDt;
      dV += dRa * kDt;
      dR = dR * kestrel::so3::Exp(w * kDt);
      k = (k + 1) & (kPool - 1);
    }
    benchmark::DoNotOptimize(dR.data());
    benchmark::DoNotOptimize(dP.data());
    benchmark::DoNotOptimize(dV.data());
    benchmark::ClobberMemory();
  }
  PerSample(state);
}

// Baseline 2: deltas and bias Jacobians as in the plugin, covariance as a dense
// 15x15 propagation over [dphi, dv, dp, dba, dbg] (bias random walk included).
void BM_Baseline_NaiveDense15(benchmark::State& state) {
  using Matrix15d = Eigen::Matrix<double, 15, 15>;
  using Matrix15x12d = Eigen::Matrix<double, 15, 12>;
  using Matrix12d = Eigen::Matrix<double, 12, 12>;
  const auto& s = Samples();
  const int n = static_cast<int>(state.range(0));
  const ImuNoise noise;
  Matrix12d Q = Matrix12d::Zero();
  Q.block<3, 3>(0, 0).diagonal().setConstant(noise.gyro_noise_density * noise.gyro_noise_density / kDt);
  Q.block<3, 3>(3, 3).diagonal().setConstant(noise.accel_noise_density * noise.accel_noise_density / kDt);
  Q.block<3, 3>(6, 6).diagonal().setConstant(noise.accel_bias_rw * noise.accel_bias_rw / kDt);
  Q.block<3, 3>(9, 9).diagonal().setConstant(noise.gyro_bias_rw * noise.gyro_bias_rw / kDt);
  int k = 0;
  for (auto _ : state) {
    Matrix3d dR = Matrix3d::Identity();
    Vector3d dV = Vector3d::Zero(), dP = Vector3d::Zero();
    Matrix3d J_R_bg = Matrix3d::Zero(), J_v_ba = Matrix3d::Zero(), J_v_bg = Matrix3d::Zero(),
             J_p_ba = Matrix3d::Zero(), J_p_bg = Matrix3d::Zero();
    Matrix15d Sigma = Matrix15d::Zero();
    for (int i = 0; i < n; ++i) {
      const Vector3d a = s[k].a_m - kBa;
      const Vector3d w = s[k].w_m - kBg;
      const Vector3d phi = w * kDt;
      const Matrix3d dRk = kestrel::so3::Exp(phi);
      const Matrix3d Jr = kestrel::so3::RightJacobian(phi);
      const Matrix3d a_x = kestrel::so3::Skew(a);
      const double dt2 = kDt * kDt;
      Matrix15d A = Matrix15d::Identity();
      A.block<3, 3>(0, 0) = dRk.transpose();
      A.block<3, 3>(0, 12) = -Jr * kDt;
      A.block<3, 3>(3, 0) = -dR * a_x * kDt;
      A.block<3, 3>(3, 9) = -dR * kDt;
      A.block<3, 3>(6, 0) = -0.5 * dR * a_x * dt2;
      A.block<3, 3>(6, 3) = Matrix3d::Identity() * kDt;
      A.block<3, 3>(6, 9) = -0.5 * dR * dt2;
      Matrix15x12d B = Matrix15x12d::Zero();
      B.block<3, 3>(0, 0) = Jr * kDt;
      B.block<3, 3>(3, 3) = dR * kDt;
      B.block<3, 3>(6, 3) = 0.5 * dR * dt2;
      B.block<3, 3>(9, 6) = Matrix3d::Identity() * kDt;
      B.block<3, 3>(12, 9) = Matrix3d::Identity() * kDt;
      Sigma = A * Sigma * A.transpose() + B * Q * B.transpose();
      const Vector3d dRa = dR * a;
      const Matrix3d dRax_JRbg = dR * a_x * J_R_bg;
      dP += dV * kDt + 0.5 * dRa * dt2;
      dV += dRa * kDt;
      J_p_ba += J_v_ba * kDt - 0.5 * dR * dt2;
      J_p_bg += J_v_bg * kDt - 0.5 * dRax_JRbg * dt2;
      J_v_ba += -dR * kDt;
      J_v_bg += -dRax_JRbg * kDt;
      J_R_bg = dRk.transpose() * J_R_bg - Jr * kDt;
      dR = dR * dRk;
      k = (k + 1) & (kPool - 1);
    }
    benchmark::DoNotOptimize(Sigma.data());
    benchmark::DoNotOptimize(J_p_bg.data());
    benchmark::DoNotOptimize(dP.data());
    benchmark::ClobberMemory();
  }
  PerSample(state);
}

}  // namespace

BENCHMARK(BM_Preintegration_Full)->Arg(20)->Arg(200);
BENCHMARK(BM_Preintegration_IntegrateSamples)->Arg(20)->Arg(200);
BENCHMARK(BM_Baseline_DeltasOnly)->Arg(20)->Arg(200);
BENCHMARK(BM_Baseline_NaiveDense15)->Arg(20)->Arg(200);

BENCHMARK_MAIN();
