#pragma once
/// @file
/// Teel's nested-saturation law and the dissertation's robust bounded variant (DESIGN
/// section 4, dissertation 5.3), for one chain of three integrators
///   y1' = y2 + y3 + nu,  y2' = y3 + nu,  y3' = nu,
/// with y = (x1 + 2 x2 + x3, x2 + x3, x3) of x = (chi, e_p, e_v) (5.25).
///
///   teel : nu = -s3(y3 + s2(y2 + s1(y1)))
///   rteel: nu = -s3(y3 + c k2 sgn(y2) + s2(y2 + c k1 sgn(y1) + s1(y1))) - k3 sgn(y3)
/// with c = +1 (`theorem`, the sign the dissertation's own theorem requires) or c = -1
/// (`as_printed`, the sign printed in (5.20)/(5.24), kept to document the erratum).
/// |nu| <= M3 + k3 for every state. One implementation serves the triple integrator
/// (`integrator3` plant) and each inertial axis of the quadrotor.

#include <array>
#include <string>

#include "quadmc/math/saturation.hpp"
#include "quadmc/math/switching.hpp"

namespace quadmc {

/// Translational law family.
enum class TranslationalLaw { kTeel, kRobustTeel };

/// Sign of the inner sliding terms of the robust law.
enum class InnerSign { kTheorem, kAsPrinted };

/// Gains of one axis by saturation level i = 1, 2, 3 (sigma1 innermost).
struct NestedSaturationAxis {
  std::array<SaturationLevel, 3> level{
      {{1.2, 3.0}, {1.2, 3.0}, {1.2, 3.0}}};  ///< (L_i, M_i)
  std::array<double, 3> k{0.5, 0.3,
                          1.5};  ///< sliding-term magnitudes k_i >= 0 (rteel only)
};

/// Parameters of the law on three axes (x, y, z). Defaults: dissertation ch. 8.
struct NestedSaturationParams {
  std::array<NestedSaturationAxis, 3> axis{};
  SaturationKind saturation{SaturationKind::kExp};
  Switching switching{SwitchingKind::kTanh, 0.001};
  InnerSign inner_sign{InnerSign::kTheorem};
  /// Throws std::invalid_argument naming `gains.translational.<key>`: 0 < L_i <= M_i,
  /// k_i >= 0, width > 0.
  void validate() const;
};

/// Output of the law on one axis.
struct NestedSaturationOutput {
  double nu;                 ///< virtual control (acceleration units)
  bool outer_beyond_linear;  ///< sigma3's argument beyond its linear region
};

/// Evaluates the law on one axis. Inline: the time-step loop calls it three times.
template <TranslationalLaw Law>
inline NestedSaturationOutput nested_saturation(double y1, double y2, double y3,
                                                const NestedSaturationAxis& g,
                                                const NestedSaturationParams& p) {
  const SaturationKind kind = p.saturation;
  if constexpr (Law == TranslationalLaw::kTeel) {
    const double a2 = y2 + saturate(y1, g.level[0], kind);
    const double a3 = y3 + saturate(a2, g.level[1], kind);
    return {-saturate(a3, g.level[2], kind), beyond_linear(a3, g.level[2], kind)};
  } else {
    const double c = p.inner_sign == InnerSign::kTheorem ? 1.0 : -1.0;
    const Switching& sw = p.switching;
    const double a2 = y2 + c * g.k[0] * sw(y1) + saturate(y1, g.level[0], kind);
    const double a3 = y3 + c * g.k[1] * sw(y2) + saturate(a2, g.level[1], kind);
    return {-saturate(a3, g.level[2], kind) - g.k[2] * sw(y3),
            beyond_linear(a3, g.level[2], kind)};
  }
}

/// Evaluates the law from x = (chi, e_p, e_v) of one axis.
template <TranslationalLaw Law>
inline NestedSaturationOutput nested_saturation_x(double chi, double ep, double ev,
                                                  const NestedSaturationAxis& g,
                                                  const NestedSaturationParams& p) {
  return nested_saturation<Law>(chi + 2.0 * ep + ev, ep + ev, ev, g, p);
}

/// Names as the config spells them.
std::string translational_law_name(TranslationalLaw l);

}  // namespace quadmc
