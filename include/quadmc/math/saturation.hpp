#pragma once
/// @file
/// Saturation functions of Teel's nested-saturation law, dissertation (5.7)-(5.8).
///
/// A saturation function sigma with constants 0 < L <= M is continuous, non-decreasing,
/// s sigma(s) > 0 for s != 0, sigma(s) = s for |s| <= L and |sigma(s)| <= M.

#include "quadmc/math/scalar.hpp"

namespace quadmc {

/// Shape of the saturation function.
enum class SaturationKind {
  kExp,   ///< (5.8): linear to L, then L + (M-L)(1 - exp(-(|s|-L)/tau)), tau = M - L
          ///< (C^1).
  kHard,  ///< (5.7): sign(s) min(|s|, M); the linear region is |s| <= M.
};

/// One saturation level: linear bound L and saturation level M (same units as s), in
/// scalar type S (double; a batch type for per-sample gains in the batched engine).
template <class S = double>
struct SaturationLevelT {
  S L{1.0};  ///< Linear-region bound (exp form); ignored by the hard form.
  S M{1.0};  ///< Saturation level, |sigma(s)| <= M.
};
using SaturationLevel = SaturationLevelT<double>;

/// Evaluates sigma(s). Inline because it sits in the time-step loop.
template <class S>
inline S saturate(const S& s, const SaturationLevelT<S>& lv, SaturationKind kind) {
  const S a = qm::abs(s);
  if (kind == SaturationKind::kHard)
    return qm::select(a <= lv.M, s, qm::copysign(lv.M, s));
  const S tau = lv.M - lv.L;
  const S linear_or_M = qm::select(a <= lv.L, s, qm::copysign(lv.M, s));
  return qm::select_lazy(
      tau <= 0.0, [&] { return linear_or_M; },
      [&] {
        return qm::select_lazy(
            a <= lv.L, [&] { return s; },
            [&] {
              return qm::copysign(lv.L + tau * (1.0 - qm::exp(-(a - lv.L) / tau)), s);
            });
      });
}
/// True when |s| lies beyond the linear region of the level (L for exp, M for hard).
template <class S>
inline qm::Mask<S> beyond_linear(const S& s, const SaturationLevelT<S>& lv,
                                 SaturationKind kind) {
  return qm::abs(s) > (kind == SaturationKind::kHard ? lv.M : lv.L);
}

}  // namespace quadmc
