// A run's outputs reach their folder together or not at all.
//
// Every file of a run (the resolved pipeline, the streamed trajectories, the
// summary, the CSV files) is written into a stage folder inside the output
// folder, <dir>/.kestrel-stage.<pid>/. When the run has ended, Commit() moves
// them in: it first writes a journal (<dir>/.kestrel-commit: the stage, the
// files to put, the previous run's files to drop), then renames each file into
// place, drops what the previous run wrote and this one did not, writes the
// folder's manifest (<dir>/.kestrel-manifest: the files of the run it holds)
// and removes the journal. A run killed before the journal leaves the previous
// run's outputs untouched (its stage is removed by the next run); a run killed
// during the renames leaves the journal, and the next run into the folder
// finishes the commit before anything else (roll-forward), so the folder holds
// one run's files, never a mix. Taken under the folder's OutputLock.
#pragma once

#include <string>
#include <vector>

namespace kestrel {

class OutputStage {
 public:
  /// Finishes a commit a killed run left, removes stages of dead runs and
  /// makes this run's stage. Throws kestrel::Error naming the folder when it
  /// cannot be written (check CheckOutputLocation() first for a clear message).
  explicit OutputStage(const std::string& dir);
  ~OutputStage();
  OutputStage(const OutputStage&) = delete;
  OutputStage& operator=(const OutputStage&) = delete;

  /// Where the run writes its files.
  const std::string& path() const { return stage_; }

  /// Moves the staged files (paths inside path(), as the writers returned
  /// them) into the folder, dropping the previous run's other files and the
  /// names in `stale` (e.g. an earlier failed run's pipeline); returns their
  /// final paths.
  std::vector<std::string> Commit(const std::vector<std::string>& staged, const std::vector<std::string>& stale = {});

  /// A failed run: the staged file `name` (its resolved pipeline) goes to
  /// <dir>/<as> for the user to see, the rest of the stage is removed; the
  /// previous run's outputs stay as they were.
  void Abandon(const std::string& name, const std::string& as);

  /// The previous commit was interrupted and finished by this constructor.
  bool recovered() const { return recovered_; }

 private:
  std::string dir_, stage_;
  bool done_ = false, recovered_ = false;
};

/// Creates `dir` if needed and checks that a run can write there: throws
/// kestrel::Error naming the folder when it is read-only or full (less than
/// 4 MiB free). Called before anything is done, so a run never fails late on it.
void CheckOutputLocation(const std::string& dir);

/// Finishes an interrupted commit in `dir` if its journal is there (true if so).
bool RecoverOutputCommit(const std::string& dir);

}  // namespace kestrel
