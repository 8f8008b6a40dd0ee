// What the motion-model tests share: a FactorContext that records, and IMU
// measurements.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/factor_context.hpp"
#include "kestrel/measurement.hpp"

namespace kestrel::imu {

/// A FactorContext that keeps every factor and serves estimates from a map.
class FakeContext final : public FactorContext {
 public:
  struct Added {
    std::vector<StateRef> states;
    std::unique_ptr<StateResidual> residual;
  };
  void AddAt(Time, const std::vector<int>&, std::unique_ptr<StateResidual>,
             const Measurement*) override {
    ADD_FAILURE() << "the motion model adds factors on explicit states";
  }
  void AddOn(const std::vector<StateRef>& refs, std::unique_ptr<StateResidual> residual,
             const Measurement*) override {
    added.push_back({refs, std::move(residual)});
  }
  void Skip(const Measurement&, const std::string& reason) override { skipped.push_back(reason); }
  NavState Estimate(const StateRef& s) const override { return estimates.at(s.index); }
  const StateList& States(int) const override { return state_list; }
  int BodyId(const std::string&) const override { return 0; }
  void Warn(const std::string& message) override { warnings.push_back(message); }
  std::optional<Eigen::Vector3d> AngularRate(int, Time) const override { return std::nullopt; }
  std::vector<double> VariableValue(int id) const override { return variables.at(id); }

  std::vector<Added> added;
  std::vector<std::string> skipped;
  std::vector<std::string> warnings;
  std::map<int, NavState> estimates;
  std::map<int, std::vector<double>> variables;
  StateList state_list;
};

inline Measurement ImuMeasurement(Time stamp, const Eigen::Vector3d& a, const Eigen::Vector3d& w) {
  Measurement m;
  m.stamp = stamp;
  m.topic = "/uav/imu";
  m.type = "imu";
  m.values.resize(6);
  m.values << a, w;
  m.origin = "imu.csv:" + std::to_string(stamp / 1000000);
  return m;
}

}  // namespace kestrel::imu
