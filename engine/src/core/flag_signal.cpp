#include "kestrel/flag_signal.hpp"

namespace kestrel {

void FlagSignal::Add(Time stamp, bool on) {
  const bool stale = have_ && stamp - last_ > max_age_;  // a dropout ends the run
  if (on && (!have_ || !on_ || stale)) since_ = stamp;
  have_ = true;
  on_ = on;
  last_ = stamp;
}

bool FlagSignal::On(Time t) const { return have_ && on_ && t - since_ >= settle_ && t - last_ <= max_age_; }

}  // namespace kestrel
