// kestrel-figure8-sim: writes the bundled example data set, a smooth 3D
// figure-of-eight flight (kestrel::testing::SmoothScenario::Figure8) with
//   imu.csv       200 Hz specific force + angular rate with white noise, constant
//                 bias offsets and a bias random walk (MEMS-class values below)
//   position.csv  10 Hz world positions with 0.1 m white noise (optionally taken
//                 --position-offset seconds after the state times)
//   truth.csv     100 Hz true poses (t x y z qx qy qz qw)
//   truth_bias.csv the true biases at the IMU rate
// Each IMU sample stamped t_k holds the value at the middle of [t_k, t_k+dt),
// the interval a zero-order-hold integrator applies it to.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "kestrel/testing/scenario.hpp"
#include "kestrel/time.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Generate the figure-of-eight example data set (CSV)"};
  std::string out = "figure8_data";
  unsigned seed = 1;
  double duration = 60.0, imu_hz = 200.0, pos_hz = 10.0, truth_hz = 100.0, pos_sigma = 0.1;
  double accel_nd = 0.02, gyro_nd = 0.002, accel_rw = 1e-4, gyro_rw = 1e-5;
  double position_offset = 0.0, bias_scale = 1.0;
  std::string shape = "figure8";
  app.add_option("-o,--output", out, "output folder");
  app.add_option("--seed", seed, "random seed");
  app.add_option("--duration", duration, "seconds")->check(CLI::PositiveNumber);
  app.add_option("--imu-rate", imu_hz, "Hz")->check(CLI::PositiveNumber);
  app.add_option("--position-rate", pos_hz, "Hz")->check(CLI::PositiveNumber);
  app.add_option("--position-sigma", pos_sigma, "m");
  app.add_option("--accel-noise", accel_nd, "m/s^2/sqrt(Hz)");
  app.add_option("--gyro-noise", gyro_nd, "rad/s/sqrt(Hz)");
  app.add_option("--accel-bias-rw", accel_rw, "m/s^3/sqrt(Hz)");
  app.add_option("--gyro-bias-rw", gyro_rw, "rad/s^2/sqrt(Hz)");
  app.add_option("--position-offset", position_offset,
                 "s: position fixes are taken this long after each multiple of the period")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--bias-scale", bias_scale, "scales the IMU bias offsets (0: no bias)");
  app.add_option("--shape", shape, "figure8, or line: 2 m/s along x with a constant attitude")
      ->check(CLI::IsMember({"figure8", "line"}));
  CLI11_PARSE(app, argc, argv);

  std::filesystem::create_directories(out);
  using Axis = kestrel::testing::SmoothScenario::Axis;
  const auto scenario = shape == "line"
                            ? kestrel::testing::SmoothScenario(Axis{0, 0, 0, 0, 0, 0, 0, 2.0}, Axis{1.0}, Axis{2.0},
                                                               Axis{0.02}, Axis{-0.03}, Axis{0.4})
                            : kestrel::testing::SmoothScenario::Figure8();
  const Eigen::Vector3d g(0, 0, -9.81);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto noise3 = [&](double s) { return Eigen::Vector3d(s * n01(rng), s * n01(rng), s * n01(rng)); };

  const double t0 = 100.0;  // stamps start at 100 s: the data's own clock
  std::ofstream imu(out + "/imu.csv"), pos(out + "/position.csv"), truth(out + "/truth.csv"),
      bias(out + "/truth_bias.csv");
  if (!imu || !pos || !truth || !bias) {
    std::cerr << out << ": cannot write the data files\n";
    return 1;
  }
  imu << "t,ax,ay,az,wx,wy,wz\n";
  pos << "t,x,y,z\n";
  truth << "t,x,y,z,qx,qy,qz,qw\n";
  bias << "t,bax,bay,baz,bgx,bgy,bgz\n";
  char line[512];
  Eigen::Vector3d ba = bias_scale * Eigen::Vector3d(0.05, -0.04, 0.08);
  Eigen::Vector3d bg = bias_scale * Eigen::Vector3d(0.003, -0.002, 0.004);
  const double dt = 1.0 / imu_hz;
  const long n_imu = static_cast<long>(std::floor(duration * imu_hz)) + 1;
  for (long k = 0; k < n_imu; ++k) {
    const double t = k * dt;
    Eigen::Matrix<double, 6, 1> m = scenario.Imu(t + 0.5 * dt, g);
    Eigen::Vector3d a = m.head<3>() + ba + noise3(accel_nd / std::sqrt(dt));
    Eigen::Vector3d w = m.tail<3>() + bg + noise3(gyro_nd / std::sqrt(dt));
    const std::string ts = kestrel::FormatSeconds(kestrel::FromSeconds(t0 + t));
    std::snprintf(line, sizeof line, "%s,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", ts.c_str(), a.x(), a.y(),
                  a.z(), w.x(), w.y(), w.z());
    imu << line;
    std::snprintf(line, sizeof line, "%s,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", ts.c_str(), ba.x(), ba.y(),
                  ba.z(), bg.x(), bg.y(), bg.z());
    bias << line;
    ba += noise3(accel_rw * std::sqrt(dt));
    bg += noise3(gyro_rw * std::sqrt(dt));
  }
  for (long k = 0; k * (1.0 / pos_hz) + position_offset <= duration + 1e-9; ++k) {
    const double t = k / pos_hz + position_offset;
    Eigen::Vector3d p = scenario.Position(t) + noise3(pos_sigma);
    std::snprintf(line, sizeof line, "%s,%.6f,%.6f,%.6f\n",
                  kestrel::FormatSeconds(kestrel::FromSeconds(t0 + t)).c_str(), p.x(), p.y(), p.z());
    pos << line;
  }
  for (long k = 0; k * (1.0 / truth_hz) <= duration + 1e-9; ++k) {
    const double t = k / truth_hz;
    Eigen::Vector3d p = scenario.Position(t);
    Eigen::Quaterniond q(scenario.Rotation(t));
    std::snprintf(line, sizeof line, "%s,%.9f,%.9f,%.9f,%.12f,%.12f,%.12f,%.12f\n",
                  kestrel::FormatSeconds(kestrel::FromSeconds(t0 + t)).c_str(), p.x(), p.y(), p.z(),
                  q.x(), q.y(), q.z(), q.w());
    truth << line;
  }
  std::cout << "wrote " << n_imu << " IMU samples, " << duration << " s, to " << out << "\n";
  return 0;
}
