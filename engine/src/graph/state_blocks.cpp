#include "graph/state_blocks.hpp"

namespace kestrel {

double* StateBlocks::Block(int k) {
  switch (k) {
    case 0: return q;
    case 1: return p;
    case 2: return v;
    case 3: return ba;
    default: return bg;
  }
}
const double* StateBlocks::Block(int k) const { return const_cast<StateBlocks*>(this)->Block(k); }

NavState StateBlocks::FromBlocks(const double* const* b) {
  NavState x;
  x.q_WB = Eigen::Map<const Eigen::Quaterniond>(b[0]);
  x.p_W = Eigen::Map<const Eigen::Vector3d>(b[1]);
  x.v_W = Eigen::Map<const Eigen::Vector3d>(b[2]);
  x.ba = Eigen::Map<const Eigen::Vector3d>(b[3]);
  x.bg = Eigen::Map<const Eigen::Vector3d>(b[4]);
  return x;
}

NavState StateBlocks::Get() const {
  const double* b[5] = {q, p, v, ba, bg};
  return FromBlocks(b);
}

void StateBlocks::Set(const NavState& x) {
  Eigen::Map<Eigen::Quaterniond> mq(q);
  mq = x.q_WB.normalized();
  Eigen::Map<Eigen::Vector3d> mp(p), mv(v), mba(ba), mbg(bg);
  mp = x.p_W;
  mv = x.v_W;
  mba = x.ba;
  mbg = x.bg;
}

}  // namespace kestrel
