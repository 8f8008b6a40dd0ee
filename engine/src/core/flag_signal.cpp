#include "kestrel/flag_signal.hpp"

namespace kestrel {

void FlagSignal::Add(Time stamp, bool on) {
  if (on && (!have_ || !on_)) since_ = stamp;
  have_ = true;
  on_ = on;
  last_ = stamp;
}

bool FlagSignal::On(Time t) const { return have_ && on_ && t - since_ >= settle_ && t - last_ <= max_age_; }

}  // namespace kestrel
