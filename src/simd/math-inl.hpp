// The vector math of one instruction-set path (docs/design.md, "Batched engine"):
// Highway's contrib math (hwy/contrib/math) on lanes of doubles, for one lane (the scalar
// engine's qm functions) and for W lanes (the batch type), from the same templates, so a
// lane's result never depends on the lane count or on its neighbours. A per-target
// header in Highway's sense: included once per instruction-set target by a unit that
// re-includes itself through hwy/foreach_target.h (src/simd/simd.cpp, the variant units
// through batch_math-inl.hpp), each time compiled for that target; everything here
// lives in Highway's per-target namespace, so no inline function is shared between
// paths (an AVX2 copy can never be linked into baseline code).
//
// Beyond Highway: sin and cos are valid on |x| <= 39000, so larger arguments are first
// reduced exactly by fmod(x, 2 pi) (lane by lane, the rare path); atan2 is composed from
// Atan with the quadrant corrections of std::atan2.

#include <cmath>
#include <cstddef>
#include <numbers>

#include "quadmc/math/simd.hpp"

// Per-target include guard (Highway's convention): toggled by foreach_target.h.
#if defined(QUADMC_SIMD_MATH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef QUADMC_SIMD_MATH_INL_H_
#undef QUADMC_SIMD_MATH_INL_H_
#else
#define QUADMC_SIMD_MATH_INL_H_
#endif

#include <hwy/highway.h>
// (after highway.h)
#include <hwy/contrib/math/math-inl.h>

HWY_BEFORE_NAMESPACE();
namespace quadmc::simd {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// Lanes of this target's batched math (1 on the baseline: Highway's scalar target) and
/// of its batch type (math/batch.hpp; the baseline's 2 lanes call the one-lane math).
#if HWY_TARGET == HWY_AVX3
inline constexpr std::size_t kLanes = 8;
inline constexpr int kBatchLanes = 8;
#elif HWY_TARGET == HWY_AVX2
inline constexpr std::size_t kLanes = 4;
inline constexpr int kBatchLanes = 4;
#elif HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128
inline constexpr std::size_t kLanes = 1;
inline constexpr int kBatchLanes = 2;
#else
#error "quadmc: an instruction-set target without a path (math/simd.hpp)"
#endif

/// |x| above which Highway's sin and cos lose accuracy.
inline constexpr double kTrigLimit = 39000.0;

template <class D, class V>
HWY_INLINE V reduce_trig_argument(D d, V x) {
  const auto big = hn::Abs(x) > hn::Set(d, kTrigLimit);
  if (HWY_LIKELY(hn::AllFalse(d, big))) return x;
  constexpr size_t kMax = 8;
  HWY_ALIGN double buf[kMax];
  hn::Store(x, d, buf);
  for (size_t i = 0; i < hn::Lanes(d); ++i)
    if (std::fabs(buf[i]) > kTrigLimit)
      buf[i] = std::fmod(buf[i], 2.0 * std::numbers::pi);
  return hn::Load(d, buf);
}

template <class D, class V>
HWY_INLINE V sin_v(D d, V x) {
  return hn::Sin(d, reduce_trig_argument(d, x));
}
template <class D, class V>
HWY_INLINE V cos_v(D d, V x) {
  return hn::Cos(d, reduce_trig_argument(d, x));
}
/// Highway's tanh; when every lane lies beyond its limit 18.714973875 (where it returns
/// +-1 without using its expm1), the same +-1 without the expm1.
template <class D, class V>
HWY_INLINE V tanh_v(D d, V x) {
  const V sign = hn::And(hn::SignBit(d), x);
  if (hn::AllTrue(d, hn::Xor(x, sign) > hn::Set(d, 18.714973875)))
    return hn::Xor(hn::Set(d, 1.0), sign);
  return hn::Tanh(d, x);
}
template <class D, class V>
HWY_INLINE V exp_v(D d, V x) {
  return hn::Exp(d, x);
}
template <class D, class V>
HWY_INLINE V expm1_v(D d, V x) {
  return hn::Expm1(d, x);
}
/// Highway's acos and asin (valid on [-1, 1]; the callers clamp).
template <class D, class V>
HWY_INLINE V acos_v(D d, V x) {
  return hn::Acos(d, x);
}
template <class D, class V>
HWY_INLINE V asin_v(D d, V x) {
  return hn::Asin(d, x);
}
/// Highway's natural logarithm (valid for x > 0; the callers pass (0, 1)).
template <class D, class V>
HWY_INLINE V log_v(D d, V x) {
  return hn::Log(d, x);
}
/// atan2 as std::atan2 on finite arguments: atan(y/x), plus copysign(pi, y) for x < 0
/// (or x = -0), copysign(pi/2, y) for x = 0 and y != 0, y itself (signed zero) for
/// x = +0 and y = 0.
template <class D, class V>
HWY_INLINE V atan2_v(D d, V y, V x) {
  const V zero = hn::Zero(d);
  const V pi = hn::Set(d, std::numbers::pi);
  const V a = hn::Atan(d, y / x);
  const auto x_neg = hn::CopySign(hn::Set(d, 1.0), x) < zero;  // x < 0 or x = -0
  const V r = hn::IfThenElse(x_neg, a + hn::CopySign(pi, y), a);
  const auto x_zero = x == zero;
  const auto y_zero = y == zero;
  const V on_axis = hn::IfThenElse(y_zero, hn::IfThenElse(x_neg, hn::CopySign(pi, y), y),
                                   hn::CopySign(hn::Set(d, 0.5 * std::numbers::pi), y));
  return hn::IfThenElse(x_zero, on_axis, r);
}

// One lane: the scalar engine's functions.
using D1 = hn::CappedTag<double, 1>;
#define QUADMC_SCALAR1(name)                        \
  inline double name##_1(double x) {                \
    const D1 d;                                     \
    return hn::GetLane(name##_v(d, hn::Set(d, x))); \
  }
QUADMC_SCALAR1(sin)
QUADMC_SCALAR1(cos)
QUADMC_SCALAR1(tanh)
QUADMC_SCALAR1(exp)
QUADMC_SCALAR1(expm1)
QUADMC_SCALAR1(acos)
QUADMC_SCALAR1(asin)
QUADMC_SCALAR1(log)
#undef QUADMC_SCALAR1
inline double atan2_1(double y, double x) {
  const D1 d;
  return hn::GetLane(atan2_v(d, hn::Set(d, y), hn::Set(d, x)));
}

/// The table of this path (qm's double functions call through it).
inline constexpr MathTable kMathTable{&sin_1,   &cos_1,   &tanh_1, &exp_1, &expm1_1,
                                      &atan2_1, &acos_1,  &asin_1, &log_1};

/// Applies function f to n values (W lanes at a time, the tail one lane at a time): the
/// batch form, for tests and benchmarks of lane identity.
template <class F1, class FW>
inline void apply_lanes(F1 f1, FW fw, const double* x, double* out, std::size_t n) {
  const hn::FixedTag<double, kLanes> d;
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) hn::StoreU(fw(d, hn::LoadU(d, x + i)), d, out + i);
  for (; i < n; ++i) out[i] = f1(x[i]);
}

/// Evaluates f on n values, W lanes at a time (the batch form; the last n mod W values
/// one lane at a time); atan2 takes y from x and x from x2.
inline void apply_function(Function f, const double* x, const double* x2, double* out,
                           std::size_t n) {
  const auto each = [&](auto f1, auto fw) { apply_lanes(f1, fw, x, out, n); };
  switch (f) {
    case Function::kSin:
      return each(sin_1, [](auto d, auto v) { return sin_v(d, v); });
    case Function::kCos:
      return each(cos_1, [](auto d, auto v) { return cos_v(d, v); });
    case Function::kTanh:
      return each(tanh_1, [](auto d, auto v) { return tanh_v(d, v); });
    case Function::kExp:
      return each(exp_1, [](auto d, auto v) { return exp_v(d, v); });
    case Function::kExpm1:
      return each(expm1_1, [](auto d, auto v) { return expm1_v(d, v); });
    case Function::kAcos:
      return each(acos_1, [](auto d, auto v) { return acos_v(d, v); });
    case Function::kAsin:
      return each(asin_1, [](auto d, auto v) { return asin_v(d, v); });
    case Function::kLog:
      return each(log_1, [](auto d, auto v) { return log_v(d, v); });
    case Function::kAtan2: {
      const hn::FixedTag<double, kLanes> d;
      std::size_t i = 0;
      for (; i + kLanes <= n; i += kLanes)
        hn::StoreU(atan2_v(d, hn::LoadU(d, x + i), hn::LoadU(d, x2 + i)), d, out + i);
      for (; i < n; ++i) out[i] = atan2_1(x[i], x2[i]);
      return;
    }
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace quadmc::simd
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
