#pragma once
/// @file
/// The chain of three integrators the nested-saturation laws act on (docs/design.md,
/// "Translational laws"; dissertation 5.3),
///   y1' = y2 + y3 + nu,  y2' = y3 + nu,  y3' = nu,
/// with y = (x1 + 2 x2 + x3, x2 + x3, x3) of x = (chi, e_p, e_v) (5.25), and the
/// evaluation of a law on one axis. A law is a type (control/translational/*.hpp) with
///   static constexpr const char* kName;
///   template <class S> static NestedSaturationOutput<S> nu(y1, y2, y3, axis, params);
/// One implementation serves the triple integrator (`integrator3` plant) and each
/// inertial axis of the quadrotor.

#include "quadmc/control/nested_saturation_params.hpp"
#include "quadmc/math/scalar.hpp"

namespace quadmc {

/// Output of a law on one axis.
template <class S = double>
struct NestedSaturationOutput {
  S nu;                             ///< virtual control (acceleration units)
  qm::Mask<S> outer_beyond_linear;  ///< sigma3's argument beyond its linear region
};

/// Evaluates law `Law` on one axis in the y coordinates.
template <class Law, class S>
inline NestedSaturationOutput<S> nested_saturation(const S& y1, const S& y2, const S& y3,
                                                   const NestedSaturationAxisT<S>& g,
                                                   const NestedSaturationParamsT<S>& p) {
  return Law::nu(y1, y2, y3, g, p);
}

/// Evaluates law `Law` from x = (chi, e_p, e_v) of one axis.
template <class Law, class S>
inline NestedSaturationOutput<S> nested_saturation_x(
    const S& chi, const S& ep, const S& ev, const NestedSaturationAxisT<S>& g,
    const NestedSaturationParamsT<S>& p) {
  return Law::nu(S(chi + 2.0 * ep + ev), S(ep + ev), ev, g, p);
}

}  // namespace quadmc
