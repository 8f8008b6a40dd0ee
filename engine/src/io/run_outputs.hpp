// What a run writes into its output folder:
//   pipeline.resolved.yaml      the pipeline after extends and --set
//   trajectory_<body>.tum       t x y z qx qy qz qw (seconds, m, Hamilton quaternion R_WB)
//   states_<body>.csv           t, position, quaternion, velocity, biases (+ 1-sigma columns with
//                               estimator.covariance: true)
//   summary.json                counts, solver report, timings, metrics against truth
#pragma once

#include <string>
#include <vector>

#include "estimation/session.hpp"

namespace kestrel {

/// Writes the resolved pipeline first (before the run, so a failed run keeps it).
std::string WriteResolvedPipeline(const Pipeline& pipeline, const std::string& dir,
                                  const std::string& name = "pipeline.resolved.yaml");

/// Writes every result file (the trajectories: puts the archive's files in
/// place); returns their paths. `summary_json`, when given, receives the
/// summary's JSON text (what summary.json holds, also when outputs.summary is false).
std::vector<std::string> WriteRunOutputs(Session& session, const std::string& dir,
                                         std::string* summary_json = nullptr);

}  // namespace kestrel
