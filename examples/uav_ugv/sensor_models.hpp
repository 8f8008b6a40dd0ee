// The sensor models of the UAV + UGV scenario (docs/simulator.md): each turns
// the analytic truth of HoverScenario into the stream a real sensor
// would record, with its own random stream (seeded from the scenario seed and
// the sensor), so changing one sensor's settings never changes another's noise.
#pragma once

#include "scenario_spec.hpp"
#include "sim_streams.hpp"

namespace kestrel::sim {

/// Every stream of one realisation (deterministic in spec.seed).
SimData Simulate(const ScenarioSpec& spec);

}  // namespace kestrel::sim
