// The run's trajectories, one state at a time, as each becomes final: a
// state of the smoothed trajectory once its value will not change any more
// (fixed-lag: as it leaves the window; batch: after the last solve), a state
// of the real-time trajectory as estimated when it was its body's newest.
//
// A recorder compares each state with the truth as soon as the truth around
// it has arrived (TruthTrack::Settled: the metrics and the NEES are those of
// the whole truth), then writes its rows: into pending files in the output
// folder (StreamTo: a long run holds no trajectory in memory) or into memory.
// Commit() puts the files in place; files never committed are removed, so
// that a failed run leaves the outputs of the run before it as they were.
#pragma once

#include <Eigen/Core>

#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "evaluation/trajectory_metrics.hpp"
#include "evaluation/truth_track.hpp"
#include "kestrel/nav_state.hpp"

namespace kestrel {

struct RecordedState {
  Time stamp = 0;
  NavState x;
  std::optional<NavState::Tangent> sigma;  ///< 1-sigma, tangent order (the csv's sig_* columns)
  /// For the NEES: the covariance of [attitude (3), position (3)] (6x6), or
  /// of the position alone (3x3, a position-only body); empty: none.
  Eigen::MatrixXd pose_cov;
};

class TrajectoryRecorder {
 public:
  struct Options {
    std::string name;      ///< files trajectory_<name>.tum, states_<name>.csv
    bool tum = true;
    bool csv = true;
    bool sigma_columns = false;  ///< sig_* columns (NaN where a state has none)
    bool nees_column = false;
    bool has_truth = false;      ///< false: rows are written at once, no metrics
    Alignment alignment = Alignment::kNone;  ///< of the estimate to the truth, for the metrics
    bool keep_states = false;    ///< also keep every state in memory (states(): the Python module)
  };
  /// `dir` empty: rows kept in memory until Commit.
  TrajectoryRecorder(Options options, const std::string& dir);
  ~TrajectoryRecorder();
  TrajectoryRecorder(const TrajectoryRecorder&) = delete;
  TrajectoryRecorder& operator=(const TrajectoryRecorder&) = delete;

  /// States arrive in time order.
  void Add(RecordedState s);
  /// Scores and writes the states whose truth has settled; every one with `final`.
  void Settle(const TruthTrack& truth, bool final);
  /// Stamp of the oldest state not yet scored (max when none).
  Time OldestPending() const {
    return pending_.empty() ? std::numeric_limits<Time>::max() : pending_.front().stamp;
  }
  /// Writes the files into `dir` (streamed: renames them there); their paths.
  std::vector<std::string> Commit(const std::string& dir);

  const Options& options() const { return options_; }
  long count() const { return count_; }
  Time first_stamp() const { return first_stamp_; }
  const RecordedState& last() const { return last_; }
  const MetricsAccumulator& metrics() const { return metrics_; }
  /// Every state added, in time order, as estimated (full precision; the files
  /// hold 9 significant digits); empty unless Options::keep_states.
  const std::vector<RecordedState>& states() const { return kept_; }
  double nees_sum() const { return nees_sum_; }
  long nees_samples() const { return nees_n_; }
  int nees_dimension() const { return nees_dim_; }

 private:
  struct Output {
    std::string file;  ///< e.g. trajectory_uav.tum
    std::string pending;  ///< streamed: the file being written; empty: in memory
    std::ofstream stream;
    std::ostringstream memory;
    std::ostream& out() { return pending.empty() ? static_cast<std::ostream&>(memory) : stream; }
  };
  void Open(Output& o, const std::string& file, const std::string& dir);
  void Write(const RecordedState& s, double nees);

  Options options_;
  std::vector<std::unique_ptr<Output>> outputs_;  ///< tum, csv (as wanted)
  Output* tum_ = nullptr;
  Output* csv_ = nullptr;
  std::deque<RecordedState> pending_;
  long count_ = 0;
  Time first_stamp_ = 0;
  RecordedState last_;
  std::vector<RecordedState> kept_;
  MetricsAccumulator metrics_;
  double nees_sum_ = 0;
  long nees_n_ = 0;
  int nees_dim_ = 0;
  bool committed_ = false;
};

/// The recorders of a run: per body its smoothed ("final") and real-time trajectory.
class TrajectoryArchive {
 public:
  /// From the pipeline's outputs.trajectory list ("tum", "csv").
  void SetFormats(bool tum, bool csv) {
    tum_ = tum;
    csv_ = csv;
  }
  /// The alignment of a body's metrics (before its recorders are made).
  void SetAlignment(int body, Alignment a) { alignment_[body] = a; }
  /// Rows go to pending files in `dir` from now on (before the first Add).
  void StreamTo(const std::string& dir) { dir_ = dir; }
  const std::string& stream_dir() const { return dir_; }
  /// Every recorder also keeps its states in memory (before the first Add).
  void KeepStates(bool keep) { keep_states_ = keep; }

  /// The body's recorder, made at the first call with these options.
  TrajectoryRecorder& Final(int body, const std::string& name, bool sigma_columns, bool has_truth);
  TrajectoryRecorder& Realtime(int body, const std::string& name, bool covariance, bool has_truth);
  /// nullptr when the body has none.
  const TrajectoryRecorder* FinalOf(int body) const;
  const TrajectoryRecorder* RealtimeOf(int body) const;

  /// Settles both recorders of `body` against its truth.
  void Settle(int body, const TruthTrack& truth, bool final);
  /// Oldest stamp the body's recorders still need the truth for.
  Time OldestPending(int body) const;

  /// Every recorder's files, into `dir`.
  std::vector<std::string> Commit(const std::string& dir);

 private:
  std::string dir_;
  bool tum_ = true, csv_ = true;
  bool keep_states_ = false;
  std::map<int, std::unique_ptr<TrajectoryRecorder>> final_, realtime_;
  std::map<int, Alignment> alignment_;
};

}  // namespace kestrel
