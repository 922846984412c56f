#pragma once
/// @file
/// Switching (signum-like) functions of the sliding-mode terms.

#include "quadmc/math/scalar.hpp"

namespace quadmc {

/// Continuous or discontinuous approximation of sign(s).
enum class SwitchingKind {
  kTanh,  ///< tanh(s / w): the boundary-layer form used in the dissertation's
          ///< simulations.
  kSign,  ///< sign(s) with sign(0) = 0 (w ignored).
  kSat,   ///< clamp(s / w, -1, 1).
};

/// Switching function with boundary-layer width w (> 0, same units as s), in scalar
/// type P (double; a batch type for per-sample widths in the batched engine).
template <class P = double>
struct SwitchingT {
  SwitchingKind kind{SwitchingKind::kTanh};
  P width{0.001};

  /// Evaluates sgn(s). Inline: it sits in the time-step loop.
  template <class S>
  S operator()(const S& s) const {
    switch (kind) {
      case SwitchingKind::kTanh:
        return qm::tanh(s / width);
      case SwitchingKind::kSat: {
        const S r = s / width;
        return qm::select(r > 1.0, S(1.0), qm::select(r < -1.0, S(-1.0), r));
      }
      case SwitchingKind::kSign:
      default:
        return qm::select(s > 0.0, S(1.0), qm::select(s < 0.0, S(-1.0), S(0.0)));
    }
  }
};
using Switching = SwitchingT<double>;

}  // namespace quadmc
