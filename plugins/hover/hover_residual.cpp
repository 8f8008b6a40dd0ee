#include "hover_residual.hpp"

namespace kestrel::hover {

void HoverSignal::Add(kestrel::Time stamp, bool hovering) {
  if (hovering && (!have_ || !hovering_)) since_ = stamp;
  have_ = true;
  hovering_ = hovering;
  last_ = stamp;
}

bool HoverSignal::Hovering(kestrel::Time t) const {
  return have_ && hovering_ && t - since_ >= settle_ && t - last_ <= max_age_;
}

}  // namespace kestrel::hover
