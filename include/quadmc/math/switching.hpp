#pragma once
/// @file
/// Switching (signum-like) functions of the sliding-mode terms.

#include <cmath>

namespace quadmc {

/// Continuous or discontinuous approximation of sign(s).
enum class SwitchingKind {
  kTanh,  ///< tanh(s / w): the boundary-layer form used in the dissertation's
          ///< simulations.
  kSign,  ///< sign(s) with sign(0) = 0 (w ignored).
  kSat,   ///< clamp(s / w, -1, 1).
};

/// Switching function with boundary-layer width w (> 0, same units as s).
struct Switching {
  SwitchingKind kind{SwitchingKind::kTanh};
  double width{0.001};

  /// Evaluates sgn(s). Inline: it sits in the time-step loop.
  double operator()(double s) const {
    switch (kind) {
      case SwitchingKind::kTanh:
        return std::tanh(s / width);
      case SwitchingKind::kSat: {
        const double r = s / width;
        return r > 1.0 ? 1.0 : (r < -1.0 ? -1.0 : r);
      }
      case SwitchingKind::kSign:
      default:
        return s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0);
    }
  }
};

}  // namespace quadmc
