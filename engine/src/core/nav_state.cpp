#include "kestrel/nav_state.hpp"

#include "kestrel/so3.hpp"

namespace kestrel {

NavState NavState::Plus(const Tangent& d) const {
  NavState x;
  x.q_WB = (q_WB * so3::ExpQ(d.segment<3>(kPhi))).normalized();
  x.p_W = p_W + d.segment<3>(kP);
  x.v_W = v_W + d.segment<3>(kV);
  x.ba = ba + d.segment<3>(kBa);
  x.bg = bg + d.segment<3>(kBg);
  return x;
}

NavState::Tangent NavState::Minus(const NavState& o) const {
  Tangent d;
  d.segment<3>(kPhi) = so3::Log(o.q_WB.conjugate() * q_WB);
  d.segment<3>(kP) = p_W - o.p_W;
  d.segment<3>(kV) = v_W - o.v_W;
  d.segment<3>(kBa) = ba - o.ba;
  d.segment<3>(kBg) = bg - o.bg;
  return d;
}

}  // namespace kestrel
