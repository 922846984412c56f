// The vector math of one instruction-set path (docs/design.md, "Batched engine"):
// Highway's contrib math (hwy/contrib/math) on lanes of doubles, for one lane (the scalar
// engine's qm functions) and for W lanes (the batch type), from the same templates, so a
// lane's result never depends on the lane count or on its neighbours. Included once by
// each path's translation unit (path_*.cpp), compiled for that instruction set;
// everything here lives in Highway's per-target namespace, so no inline function is
// shared between paths (an AVX2 copy can never be linked into baseline code).
//
// Beyond Highway: sin and cos are valid on |x| <= 39000, so larger arguments are first
// reduced exactly by fmod(x, 2 pi) (lane by lane, the rare path); atan2 is composed from
// Atan with the quadrant corrections of std::atan2.

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include <cmath>
#include <numbers>

#include "quadmc/math/simd.hpp"

namespace quadmc::simd {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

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
#undef QUADMC_SCALAR1
inline double atan2_1(double y, double x) {
  const D1 d;
  return hn::GetLane(atan2_v(d, hn::Set(d, y), hn::Set(d, x)));
}

/// The table of this path (qm's double functions call through it).
inline constexpr MathTable kMathTable{&sin_1,   &cos_1,   &tanh_1, &exp_1,
                                      &expm1_1, &atan2_1, &acos_1, &asin_1};

/// Applies function f to n values (W lanes at a time, the tail one lane at a time): the
/// batch form, for tests and benchmarks of lane identity.
template <class F1, class FW>
inline void apply_lanes(F1 f1, FW fw, const double* x, double* out, std::size_t n) {
  const hn::FixedTag<double, kLanes> d;
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes) hn::StoreU(fw(d, hn::LoadU(d, x + i)), d, out + i);
  for (; i < n; ++i) out[i] = f1(x[i]);
}

}  // namespace HWY_NAMESPACE
}  // namespace quadmc::simd

/// Defines a path's exported functions (math_table_<suffix>, apply_lanes_<suffix>), once
/// per path translation unit, after `kLanes` (the batch width of the path's math).
#define QUADMC_DEFINE_SIMD_PATH(suffix)                                                 \
  namespace quadmc::simd {                                                              \
  const MathTable& math_table_##suffix() { return HWY_NAMESPACE::kMathTable; }          \
  void apply_lanes_##suffix(Function f, const double* x, const double* x2, double* out, \
                            std::size_t n) {                                            \
    namespace N = HWY_NAMESPACE;                                                        \
    namespace hn = hwy::HWY_NAMESPACE;                                                  \
    const auto each = [&](auto f1, auto fw) { N::apply_lanes(f1, fw, x, out, n); };     \
    switch (f) {                                                                        \
      case Function::kSin:                                                              \
        return each(N::sin_1, [](auto d, auto v) { return N::sin_v(d, v); });           \
      case Function::kCos:                                                              \
        return each(N::cos_1, [](auto d, auto v) { return N::cos_v(d, v); });           \
      case Function::kTanh:                                                             \
        return each(N::tanh_1, [](auto d, auto v) { return N::tanh_v(d, v); });         \
      case Function::kExp:                                                              \
        return each(N::exp_1, [](auto d, auto v) { return N::exp_v(d, v); });           \
      case Function::kExpm1:                                                            \
        return each(N::expm1_1, [](auto d, auto v) { return N::expm1_v(d, v); });       \
      case Function::kAcos:                                                             \
        return each(N::acos_1, [](auto d, auto v) { return N::acos_v(d, v); });         \
      case Function::kAsin:                                                             \
        return each(N::asin_1, [](auto d, auto v) { return N::asin_v(d, v); });         \
      case Function::kAtan2: {                                                          \
        const hn::FixedTag<double, N::kLanes> d;                                        \
        std::size_t i = 0;                                                              \
        for (; i + N::kLanes <= n; i += N::kLanes)                                      \
          hn::StoreU(N::atan2_v(d, hn::LoadU(d, x + i), hn::LoadU(d, x2 + i)), d,       \
                     out + i);                                                          \
        for (; i < n; ++i) out[i] = N::atan2_1(x[i], x2[i]);                            \
        return;                                                                         \
      }                                                                                 \
    }                                                                                   \
  }                                                                                     \
  }  // namespace quadmc::simd
