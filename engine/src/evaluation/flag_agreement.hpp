// Agreement of a flag stream with a reference flag stream: a zero-velocity
// detector's flags against stance labels, say. Each flag is compared with the
// reference's value at its stamp (the reference's latest sample at or before
// it, a zero-order hold); flags before the reference's first sample or after its
// last are counted apart, not compared. 1 is the positive class.
#pragma once

#include <deque>
#include <limits>
#include <string>

#include "kestrel/measurement.hpp"

namespace kestrel {

struct FlagAgreementCounts {
  std::string reference;  ///< the reference topic
  long true_positive = 0, false_positive = 0, false_negative = 0, true_negative = 0;
  long before_reference = 0;  ///< flags before the reference's first sample
  long after_reference = 0;   ///< flags after its last
  long compared() const { return true_positive + false_positive + false_negative + true_negative; }
};

class FlagAgreement {
 public:
  explicit FlagAgreement(std::string reference_topic) { counts_.reference = std::move(reference_topic); }
  /// A reference sample (value 0 or 1, else a DataError naming its origin).
  void Reference(const Measurement& m);
  /// A flag of the evaluated stream; stamps nondecreasing.
  void Flag(Time stamp, bool value);
  /// After the last measurement: compares what waits for a later reference sample.
  void Finish();
  const FlagAgreementCounts& counts() const { return counts_; }

 private:
  void Resolve(bool finished);

  struct Sample {
    Time stamp;
    bool value;
  };
  std::deque<Sample> reference_;  ///< from the last sample at or before the oldest pending flag on
  std::deque<Sample> pending_;    ///< flags not yet compared
  FlagAgreementCounts counts_;
  Time last_flag_ = std::numeric_limits<Time>::min();
};

}  // namespace kestrel
