// Times of a derived stream relative to its input's first measurement.
#pragma once

#include <optional>

#include "kestrel/time.hpp"

namespace kestrel::streams {

/// Seconds since the first measurement the stream saw (that one: 0).
class StreamClock {
 public:
  double SecondsSinceStart(Time t) {
    if (!start_) start_ = t;
    return ToSeconds(t - *start_);
  }

 private:
  std::optional<Time> start_;
};

}  // namespace kestrel::streams
