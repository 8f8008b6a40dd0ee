// One run of a pipeline: creates the plugins, reads the data source in time
// order, creates states, routes measurements, associates every factor with
// the states at its own time, sets initial values, solves, and reports.
//
// Event order (also what a future fixed-lag estimator relies on): before a
// measurement with stamp t is delivered, every state with stamp <= t exists
// whose body's motion data has reached it, and each new state's motion
// factors were added from the motion measurements with stamps < the state's stamp.
#pragma once

#include <ceres/loss_function.h>

#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "estimation/batch_smoother.hpp"
#include "evaluation/truth_track.hpp"
#include "graph/graph.hpp"
#include "kestrel/data_source.hpp"
#include "kestrel/factor_context.hpp"
#include "pipeline/pipeline.hpp"

namespace kestrel {

/// Counts for one factor instance (or a body's motion model or prior).
struct InstanceStats {
  std::string name;
  std::string plugin;
  std::string kind;  ///< "factor", "motion", "prior"
  long measurements = 0;  ///< seen on its topic
  long factors = 0;       ///< added to the graph
  long rejected = 0;      ///< by the chi-square gate
  std::map<std::string, long> skipped;  ///< reason -> count
  double chi2 = 0;        ///< sum of r^T r at the solution over active factors
  long dof = 0;           ///< sum of residual dimensions of active factors
};

struct RunReport {
  std::vector<SolveReport> solves;
  int initialisation_solves = 0;
  double initialisation_seconds = 0;
  std::vector<InstanceStats> instances;
  double wall_seconds = 0;
  double read_seconds = 0;
  long measurements = 0;
  Time first_stamp = 0, last_stamp = 0;
  std::vector<std::vector<NavState::Tangent>> sigmas;  ///< per body, per state (may be empty)
  std::string covariance_error;
};

class Session final : public FactorContext {
 public:
  explicit Session(const Pipeline& pipeline);
  ~Session() override;

  /// Creates the data source and every plugin and checks topics against the
  /// pipeline (all problems at once, as ConfigError). Run() calls it.
  void Prepare();

  /// Reads everything, builds the graph, solves. Throws kestrel::Error.
  void Run();

  const Graph& graph() const { return graph_; }
  const RunReport& report() const { return report_; }
  const TruthTrack& truth(int body) const { return bodies_.at(body).truth; }
  const Pipeline& pipeline() const { return pipeline_; }

  // FactorContext
  void AddAt(Time stamp, const std::vector<int>& bodies, std::unique_ptr<StateResidual> residual,
             const Measurement* measurement) override;
  void AddOn(const std::vector<StateRef>& states, std::unique_ptr<StateResidual> residual,
             const Measurement* measurement) override;
  void Skip(const Measurement& measurement, const std::string& reason) override;
  NavState Estimate(const StateRef& state) const override { return graph_.Get(state); }
  const std::vector<StateInfo>& States(int body) const override { return graph_.States(body); }
  int BodyId(const std::string& name) const override { return pipeline_.BodyIndex(name); }

 private:
  struct BodyRuntime {
    const BodyConfig* cfg = nullptr;
    std::unique_ptr<MotionModel> motion;
    int motion_instance = -1;
    Time period = 0;
    bool started = false;
    Time next_stamp = 0;
    Time last_motion_stamp = 0;
    TruthTrack truth;
    std::vector<int> followers;
    NavState initial_value;  ///< of the first state, before any solve
  };
  struct Instance {
    const FactorConfig* cfg = nullptr;
    std::unique_ptr<FactorPlugin> plugin;
    std::unique_ptr<ceres::LossFunction> loss;
    double gate = 0;
    bool nearest = false;
  };
  struct Request {  ///< an AddAt waiting for the state after its stamp (nearest association)
    Time stamp;
    std::vector<int> bodies;
    std::shared_ptr<StateResidual> residual;
    int instance;
    std::string origin;
  };
  struct Consumer {
    enum Kind { kMotion, kFactor, kTruth } kind;
    int index;
  };

  bool prepared_ = false;
  void Deliver(const Measurement& m);
  /// Creates the states due before measurement m is delivered.
  void CreateStatesUpTo(const Measurement& m);
  /// After the last measurement: states up to each body's last motion data.
  void CreateFinalStates();
  void CreateState(int body, Time stamp);
  bool TryResolve(Request& r, bool final_pass);
  /// Initial values of every state not yet initialised (the first state from
  /// truth or values, later ones predicted or from truth).
  void InitialiseEstimates();
  /// Incremental initialisation: initialise the new states, then solve the
  /// trailing window ending at t.
  void InitialisationSolve(Time t);
  void AddFirstStatePriors();
  void RefreshPredictors();
  void Solve();
  void CollectStats();
  NavState InitialFirstState(int body) const;

  const Pipeline& pipeline_;
  Graph graph_;
  std::unique_ptr<DataSource> source_;
  std::vector<BodyRuntime> bodies_;
  std::vector<Instance> instances_;  ///< factor instances, then motion and prior pseudo-instances
  std::vector<InstanceStats> stats_;
  std::map<std::string, std::vector<Consumer>> routes_;
  std::vector<Request> pending_;
  int current_instance_ = -1;
  std::vector<std::size_t> initialised_;  ///< per body: states with initial values
  Time next_init_solve_ = std::numeric_limits<Time>::min();
  int init_solves_ = 0;
  bool data_done_ = false;
  RunReport report_;
  std::unique_ptr<BatchSmoother> smoother_;
};

}  // namespace kestrel
