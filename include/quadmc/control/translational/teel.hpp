#pragma once
/// @file
/// Teel's nested-saturation law (dissertation 5.3.1, (5.13)), one axis:
///   nu = -s3(y3 + s2(y2 + s1(y1))).
/// In the linear region the closed chain is (s+1)^3; |nu| <= M3 for every state.

#include "quadmc/control/nested_saturation.hpp"

namespace quadmc::translational {

/// `teel` (variant name of the integrator3 plant and first half of `teel+<attitude>`).
struct Teel {
  static constexpr const char* kName = "teel";
  template <class S>
  static NestedSaturationOutput<S> nu(const S& y1, const S& y2, const S& y3,
                                      const NestedSaturationAxisT<S>& g,
                                      const NestedSaturationParamsT<S>& p) {
    const SaturationKind kind = p.saturation;
    const S a2 = y2 + saturate(y1, g.level[0], kind);
    const S a3 = y3 + saturate(a2, g.level[1], kind);
    return {-saturate(a3, g.level[2], kind), beyond_linear(a3, g.level[2], kind)};
  }
};

}  // namespace quadmc::translational
