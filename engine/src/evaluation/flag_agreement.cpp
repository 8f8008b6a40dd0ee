#include "evaluation/flag_agreement.hpp"

#include <sstream>

#include "kestrel/error.hpp"

namespace kestrel {

void FlagAgreement::Reference(const Measurement& m) {
  const double v = m.values.size() == 1 ? m.values[0] : -1;
  if (v != 0.0 && v != 1.0) {
    std::ostringstream found;
    if (m.values.size() == 1)
      found << v;
    else
      found << m.values.size() << " values";
    throw DataError(m.origin + ": reference flag of topic '" + counts_.reference + "' must be 0 or 1, found " +
                    found.str());
  }
  reference_.push_back({m.stamp, v == 1.0});
  Resolve(false);
}

void FlagAgreement::Flag(Time stamp, bool value) {
  pending_.push_back({stamp, value});
  last_flag_ = stamp;
  Resolve(false);
}

void FlagAgreement::Finish() { Resolve(true); }

void FlagAgreement::Resolve(bool finished) {
  while (!pending_.empty()) {
    const Sample flag = pending_.front();
    // The held value at the flag's stamp is known once a later reference sample
    // has come (one at the same stamp may still be on its way) or the data ended.
    if (!finished && (reference_.empty() || reference_.back().stamp <= flag.stamp)) break;
    pending_.pop_front();
    while (reference_.size() >= 2 && reference_[1].stamp <= flag.stamp) reference_.pop_front();
    if (reference_.empty() || reference_.front().stamp > flag.stamp) {
      ++counts_.before_reference;
      continue;
    }
    if (reference_.size() == 1 && reference_.front().stamp < flag.stamp) {  // finished, past the last sample
      ++counts_.after_reference;
      continue;
    }
    const bool ref = reference_.front().value;
    if (flag.value && ref) ++counts_.true_positive;
    if (flag.value && !ref) ++counts_.false_positive;
    if (!flag.value && ref) ++counts_.false_negative;
    if (!flag.value && !ref) ++counts_.true_negative;
  }
  // Flags to come are not earlier than the newest one: the samples before the
  // one that holds at its stamp are not needed.
  while (reference_.size() >= 2 && reference_[1].stamp <= last_flag_ &&
         (pending_.empty() || reference_[1].stamp <= pending_.front().stamp))
    reference_.pop_front();
}

}  // namespace kestrel
