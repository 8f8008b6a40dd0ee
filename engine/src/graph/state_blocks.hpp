// Storage of one state's variables as Ceres parameter blocks.
#pragma once

#include <array>

#include "kestrel/nav_state.hpp"

namespace kestrel {

/// Parameter blocks of a state, in NavState tangent order:
/// 0: q_WB (x y z w, 4, right-perturbed manifold), 1: p_W (3), 2: v_W (3),
/// 3: ba (3), 4: bg (3).
struct StateBlocks {
  static constexpr int kNumBlocks = 5;
  static constexpr std::array<int, kNumBlocks> kAmbientSizes = {4, 3, 3, 3, 3};

  Time stamp = 0;
  double q[4] = {0, 0, 0, 1};
  double p[3] = {0, 0, 0};
  double v[3] = {0, 0, 0};
  double ba[3] = {0, 0, 0};
  double bg[3] = {0, 0, 0};

  double* Block(int k);
  const double* Block(int k) const;
  NavState Get() const;
  void Set(const NavState& x);
  /// Builds a NavState from raw block pointers (as Ceres passes them).
  static NavState FromBlocks(const double* const* blocks);
};

}  // namespace kestrel
