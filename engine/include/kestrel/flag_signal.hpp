// A boolean signal reported by a stream of samples (e.g. an autopilot's hover
// flag): each sample holds from its stamp until the next one, for at most
// `max_age`. Used by plugins that constrain the states inside reported
// intervals (hover, level_hover, ...).
#pragma once

#include "kestrel/time.hpp"

namespace kestrel {

class FlagSignal {
 public:
  /// settle: how long the flag must have been on before On() is true;
  /// max_age: a sample older than this no longer counts (stream dropouts).
  FlagSignal(Time settle, Time max_age) : settle_(settle), max_age_(max_age) {}

  /// A new sample; stamps must not decrease.
  void Add(Time stamp, bool on);

  /// True when the flag is on at t, has been for at least `settle`, and its
  /// last sample is at most `max_age` old. Valid for t >= the last sample's
  /// stamp (the signal only looks forward).
  bool On(Time t) const;

 private:
  Time settle_, max_age_;
  bool have_ = false, on_ = false;
  Time last_ = 0, since_ = 0;
};

}  // namespace kestrel
