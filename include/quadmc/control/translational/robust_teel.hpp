#pragma once
/// @file
/// The dissertation's robust bounded law (5.3.2, (5.20), (5.24)), one axis:
///   nu = -s3(y3 + c k2 sgn(y2) + s2(y2 + c k1 sgn(y1) + s1(y1))) - k3 sgn(y3)
/// with c = +1 (`theorem`: the sign the dissertation's own theorem requires) or c = -1
/// (`as_printed`, erratum 2 of docs/design.md). |nu| <= M3 + k3 for every state.

#include "quadmc/control/nested_saturation.hpp"

namespace quadmc::translational {

/// `rteel`.
struct RobustTeel {
  static constexpr const char* kName = "rteel";
  template <class S>
  static NestedSaturationOutput<S> nu(const S& y1, const S& y2, const S& y3,
                                      const NestedSaturationAxisT<S>& g,
                                      const NestedSaturationParamsT<S>& p) {
    const SaturationKind kind = p.saturation;
    const double c = p.inner_sign == InnerSign::kTheorem ? 1.0 : -1.0;
    const SwitchingT<S>& sw = p.switching;
    const S a2 = y2 + c * g.k[0] * sw(y1) + saturate(y1, g.level[0], kind);
    const S a3 = y3 + c * g.k[1] * sw(y2) + saturate(a2, g.level[1], kind);
    return {-saturate(a3, g.level[2], kind) - g.k[2] * sw(y3),
            beyond_linear(a3, g.level[2], kind)};
  }
};

}  // namespace quadmc::translational
