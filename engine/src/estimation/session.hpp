// One run of a pipeline: creates the plugins, reads the data source in time
// order, creates states, routes measurements, associates every factor with
// the states at its own time, sets initial values, solves, and reports.
//
// Event order (what the estimators rely on, estimator.hpp): before a
// measurement with stamp t is delivered, every state with stamp <= t exists
// whose body's motion data has reached it, and each new state's motion
// factors were added from the motion measurements with stamps < the state's
// stamp. Right after a state (and its followers) is created and the factors
// waiting for it are resolved, the estimator's OnNewState runs; after the
// last measurement, the final states, then the estimator's Finish.
//
// The session decides nothing about solving: the estimator does.
#pragma once

#include <ceres/loss_function.h>

#include <limits>
#include <deque>
#include <map>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "estimation/estimator.hpp"
#include "estimation/run_report.hpp"
#include "estimation/solution_health.hpp"
#include "evaluation/truth_track.hpp"
#include "graph/graph.hpp"
#include "kestrel/data_source.hpp"
#include "kestrel/factor_context.hpp"
#include "evaluation/flag_agreement.hpp"
#include "kestrel/stream_processor.hpp"
#include "pipeline/pipeline.hpp"

namespace kestrel {

class Session final : public FactorContext, public EstimatorHost {
 public:
  explicit Session(const Pipeline& pipeline);
  ~Session() override;

  /// Creates the data source and every plugin and checks topics against the
  /// pipeline (all problems at once, as ConfigError). Run() calls it.
  void Prepare();

  /// Reads everything, builds the graph; the estimator solves. Throws
  /// kestrel::Error. A diverged estimate ends reading early (report().health).
  void Run();

  /// From now on the trajectories are written into pending files in `dir`
  /// as their states become final (before Run; without it they are held in
  /// memory). WriteRunOutputs puts them in place.
  void StreamOutputsTo(const std::string& dir) { archive_.StreamTo(dir); }
  /// The trajectories (complete once Run has returned).
  TrajectoryArchive& archive() { return archive_; }
  const TrajectoryArchive& archive() const { return archive_; }

  const Graph& graph() const { return graph_; }
  const RunReport& report() const { return report_; }
  const TruthTrack& truth(int body) const override { return bodies_.at(body).truth; }
  const Pipeline& pipeline() const override { return pipeline_; }

  // EstimatorHost
  Graph& graph() override { return graph_; }
  void InitialiseNewStates() override;
  void InitialiseFromFirstStates() override;
  bool Relinearize() override;
  void RefreshPredictors() override;
  InstanceStats& stats(int instance) override { return stats_.at(instance); }
  std::vector<InstanceStats>& all_stats() override { return stats_; }
  RunReport& report() override { return report_; }
  SolutionHealth& health() override { return *report_.health; }
  void Retire(const std::vector<int>& state_end, std::size_t factor_end) override;
  void RecordRealtime(int body, RecordedState s) override;

  // FactorContext
  void AddAt(Time stamp, const std::vector<int>& bodies, std::unique_ptr<StateResidual> residual,
             const Measurement* measurement) override;
  void AddOn(const std::vector<StateRef>& states, std::unique_ptr<StateResidual> residual,
             const Measurement* measurement) override;
  void Skip(const Measurement& measurement, const std::string& reason) override;
  NavState Estimate(const StateRef& state) const override { return graph_.Get(state); }
  const StateList& States(int body) const override { return graph_.States(body); }
  int BodyId(const std::string& name) const override { return pipeline_.BodyIndex(name); }
  void Warn(const std::string& message) override;
  std::optional<Eigen::Vector3d> AngularRate(int body, Time t) const override;
  std::vector<double> VariableValue(int id) const override;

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
    std::optional<NavState> sensor_start;  ///< initial.from: sensors, computed by PreRead
    std::optional<Time> truth_first;       ///< initial.from: truth: the truth's first stamp (PreRead)
    std::optional<Eigen::Quaterniond> attitude_start;  ///< initial.attitude_from (PreRead)
  };
  /// The variable blocks of a residual's VariableIds(); a PluginError naming `who`
  /// when an id does not exist or the residual is not a VariableResidual.
  std::vector<StateCost::VariableSlot> VariableSlots(const StateResidual& r, const std::string& who) const;
  /// Why `frame_id` is not the frame a consumer of its topic expects (its
  /// sensor_frame, or else one of its bodies' frames), or "" when it is.
  std::string FrameIdMismatch(const std::string& frame_id, const SensorFrameConfig& sf,
                              const std::vector<std::string>& bodies, const std::string& consumer) const;
  /// Refuses a measurement whose frame_id is not the frame its consumer
  /// expects (the sensor_frame, or the body's frame when none is named).
  void CheckFrameId(const Measurement& m, const SensorFrameConfig& sf, const std::vector<std::string>& bodies,
                    const std::string& consumer) const;

  struct StreamRuntime {
    const StreamConfig* cfg = nullptr;
    std::unique_ptr<StreamProcessor> processor;
    std::string type;  ///< of the emitted measurements
    StreamStats stats;
    Time last = std::numeric_limits<Time>::min();  ///< stamp of the last emitted
    std::optional<FlagAgreement> agreement;  ///< with streams.X.reference
  };
  /// Runs stream `index` on `input` (nullptr: its Finish) and delivers what it emits.
  void RunStream(std::size_t index, const Measurement* input);
  /// initial.from: sensors: reads ahead the first still_s of each such body's
  /// motion data (kept in preread_, delivered as usual) and sets sensor_start.
  void PreRead();
  std::optional<Measurement> NextMeasurement();
  std::deque<Measurement> preread_;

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
    enum Kind { kMotion, kFactor, kTruth, kStream, kStreamReference } kind;
    int index;
  };

  bool prepared_ = false;
  void Deliver(const Measurement& m);
  /// Creates the states due before measurement m is delivered.
  void CreateStatesUpTo(const Measurement& m);
  /// After the last measurement: states up to each body's last motion data.
  void CreateFinalStates();
  /// A state of `body` (and its followers), then the estimator's OnNewState.
  void NewState(int body, Time stamp);
  void CreateState(int body, Time stamp);
  /// false (and counted as skipped) when the estimator no longer accepts the state.
  bool Accepts(const StateRef& s, InstanceStats& st);
  bool TryResolve(Request& r, bool final_pass);
  /// The prior on a body's first state, centred on its initial value.
  void AddFirstStatePrior(int body);
  NavState InitialFirstState(int body) const;
  /// After the estimator's Finish: the states still in the graph to the archive.
  void ArchiveRemaining();
  /// The graph's size into the report's peaks.
  void CountGraphPeak();
  bool HasTruth(int body) const { return !bodies_.at(body).cfg->truth_topic.empty(); }

  const Pipeline& pipeline_;
  Graph graph_;
  std::unique_ptr<DataSource> source_;
  std::vector<BodyRuntime> bodies_;
  std::vector<Instance> instances_;
  std::vector<StreamRuntime> streams_;  ///< in pipeline order
  std::vector<InstanceStats> stats_;  ///< factor instances, then motion and prior pseudo-instances
  std::map<std::string, std::vector<Consumer>> routes_;
  std::vector<Request> pending_;
  int current_instance_ = -1;
  std::vector<std::size_t> initialised_;  ///< per body: states with initial values
  bool data_done_ = false;
  RunReport report_;
  TrajectoryArchive archive_;
  std::unique_ptr<Estimator> estimator_;
};

}  // namespace kestrel
