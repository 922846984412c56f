#pragma once
/// @file
/// `qm::Batch<W, M>`: W doubles, one independent sample per SIMD lane, with the scalar
/// vocabulary of math/scalar.hpp (arithmetic, comparisons giving a `BatchMask<W, M>`,
/// `qm::select`, and the functions), so that every scalar-templated kernel runs W samples
/// per instruction (docs/design.md, "Batched engine"). Included by math/scalar.hpp at its
/// end, so every kernel sees these overloads; include that header, not this one.
///
/// M is the batch's math: a type with static functions sqrt, sin, cos, tanh, exp, expm1,
/// acos, asin, log and atan2 on Batch<W, M>. `LaneMath` (below) computes them lane by lane
/// through the double functions; an instruction-set path's math
/// (src/simd/batch_math-inl.hpp, `simd::<target>::BatchMath`) computes W lanes per
/// instruction with the same bits. M also makes every instruction-set path's batch type
/// its own type, so no template instantiation is shared between paths.
///
/// Bit identity with the scalar engine: + - * / and sqrt are IEEE operations lane by
/// lane (correctly rounded, as for double; the project builds with -ffp-contract=off so
/// no multiply-add is fused), comparisons and selects are exact, and the transcendental
/// functions give every lane the bits of the scalar function (math/scalar.hpp,
/// math/simd.hpp). Eigen treats a batch as a real scalar with double's costs, so every
/// fixed-size expression is unrolled and ordered as for double.

#include <Eigen/Core>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <type_traits>

// The double vocabulary first (when this header is included directly; scalar.hpp ends by
// including this one).
#include "quadmc/math/scalar.hpp"

// A batch wider than the unit's instruction set is passed in memory by functions built
// without it: only an ABI note, since every function taking a path's batch is inlined
// into that path's flattened loop (docs/design.md, "Batched engine").
#pragma GCC diagnostic ignored "-Wpsabi"

namespace quadmc::qm {

/// GCC vector types of W doubles and W 64-bit lane masks (W a power of two, 1 ... 16),
/// aligned to their size in every function: without the explicit alignment GCC aligns a
/// vector only as far as the instruction set of the context that lays the type out
/// allows (16 bytes on the baseline), so code built for AVX-512 and baseline code (an
/// allocator, a copy) would disagree about a 64-byte batch's alignment.
template <int W>
struct LaneTypes {
  static_assert(W >= 1 && W <= 16 && (W & (W - 1)) == 0, "W: a power of two, 1 ... 16");
  typedef double D __attribute__((vector_size(8 * W), aligned(8 * W)));
  typedef long long M __attribute__((vector_size(8 * W), aligned(8 * W)));
};

/// The comparisons and the blend of the lane vectors, for a batch math to define in its
/// own body: where the batch math is built for one instruction set (the per-target
/// BatchMath of src/simd/batch_math-inl.hpp), the comparison's mask type is that
/// instruction set's (an AVX-512 k-mask). Written once here, expanded in each math: a
/// comparison written in a function built for the baseline gets the baseline's mask type
/// and, inlined into an AVX-512 loop, is split into one scalar compare per lane.
#define QUADMC_BATCH_VECTOR_OPS                                  \
  template <class A, class B>                                    \
  static auto lt(A a, B b) {                                     \
    return a < b;                                                \
  }                                                              \
  template <class A, class B>                                    \
  static auto le(A a, B b) {                                     \
    return a <= b;                                               \
  }                                                              \
  template <class A, class B>                                    \
  static auto gt(A a, B b) {                                     \
    return a > b;                                                \
  }                                                              \
  template <class A, class B>                                    \
  static auto ge(A a, B b) {                                     \
    return a >= b;                                               \
  }                                                              \
  template <class A, class B>                                    \
  static auto eq(A a, B b) {                                     \
    return a == b;                                               \
  }                                                              \
  template <class A, class B>                                    \
  static auto ne(A a, B b) {                                     \
    return a != b;                                               \
  }                                                              \
  template <class MV, class V>                                   \
  static V blend(MV m, V a, V b) {                               \
    return m ? a : b;                                            \
  }                                                              \
  /* Lane l of batch type B: counter_unit(splitmix_mix(seed[l]   \
     ^ h)) (math/counter_normal.hpp) in 64-bit integer lanes:    \
     exact, so the bits of the scalar function. */               \
  template <class B>                                             \
  static B counter_units(const std::uint64_t* seed,              \
                         std::uint64_t h) {                      \
    typedef unsigned long long U                                 \
        __attribute__((vector_size(8 * B::kWidth)));             \
    typedef long long I __attribute__((vector_size(8 * B::kWidth))); \
    U z;                                                         \
    __builtin_memcpy(&z, seed, sizeof z);                        \
    z = (z ^ h) + 0x9e3779b97f4a7c15ULL;                         \
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;                 \
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;                 \
    z = (z ^ (z >> 31)) >> 11; /* < 2^53: converts exactly */    \
    B r;                                                         \
    r.v = (__builtin_convertvector((I)z, typename B::D) + 0.5) * 0x1.0p-53; \
    return r;                                                    \
  }

struct LaneMath;

/// Result of comparing batches: lane i all ones (true) or zero (false).
template <int W, class Math = LaneMath>
struct BatchMask {
  using M = typename LaneTypes<W>::M;
  M m;
  BatchMask() = default;
  /// The same truth value in every lane.
  BatchMask(bool b) : m(M{} + (b ? -1LL : 0LL)) {}  // NOLINT: broadcast
  explicit BatchMask(M v) : m(v) {}
  /// The mask of a comparison's result (a vector of W 64-bit integers, long or long long).
  template <class V>
  static BatchMask of(V v) {
    static_assert(sizeof(V) == sizeof(M));
    return BatchMask((M)v);
  }
  /// Lane i [0, W).
  bool operator[](int i) const { return m[i] != 0; }
  friend BatchMask operator||(BatchMask a, BatchMask b) { return BatchMask(a.m | b.m); }
  friend BatchMask operator&&(BatchMask a, BatchMask b) { return BatchMask(a.m & b.m); }
  friend BatchMask operator|(BatchMask a, BatchMask b) { return BatchMask(a.m | b.m); }
  friend BatchMask operator&(BatchMask a, BatchMask b) { return BatchMask(a.m & b.m); }
  friend BatchMask operator!(BatchMask a) { return BatchMask(~a.m); }
  BatchMask& operator|=(BatchMask b) {
    m |= b.m;
    return *this;
  }
};

/// W samples of a double quantity, one per lane, computing its transcendental functions
/// with Math (by default lane by lane: LaneMath).
template <int W, class Math = LaneMath>
struct Batch {
  static constexpr int kWidth = W;
  using MathType = Math;  ///< the batch's math (its functions)
  using D = typename LaneTypes<W>::D;
  D v;
  Batch() = default;
  /// The same value in every lane (its bits: -0 stays -0, which D{} + x would not).
  Batch(double x) : v{} {  // NOLINT: broadcast, as a double literal in a kernel
    for (int i = 0; i < W; ++i) v[i] = x;
  }
  explicit Batch(D x) : v(x) {}
  /// Lane i [0, W).
  double operator[](int i) const { return v[i]; }
  void set(int i, double x) { v[i] = x; }

  Batch& operator+=(Batch b) {
    v += b.v;
    return *this;
  }
  Batch& operator-=(Batch b) {
    v -= b.v;
    return *this;
  }
  Batch& operator*=(Batch b) {
    v *= b.v;
    return *this;
  }
  Batch& operator/=(Batch b) {
    v /= b.v;
    return *this;
  }
  friend Batch operator-(Batch a) { return Batch(-a.v); }
  friend Batch operator+(Batch a) { return a; }
  friend Batch operator+(Batch a, Batch b) { return Batch(a.v + b.v); }
  friend Batch operator-(Batch a, Batch b) { return Batch(a.v - b.v); }
  friend Batch operator*(Batch a, Batch b) { return Batch(a.v * b.v); }
  friend Batch operator/(Batch a, Batch b) { return Batch(a.v / b.v); }
  friend Batch operator+(Batch a, double b) { return Batch(a.v + b); }
  friend Batch operator-(Batch a, double b) { return Batch(a.v - b); }
  friend Batch operator*(Batch a, double b) { return Batch(a.v * b); }
  friend Batch operator/(Batch a, double b) { return Batch(a.v / b); }
  friend Batch operator+(double a, Batch b) { return Batch(a + b.v); }
  friend Batch operator-(double a, Batch b) { return Batch(a - b.v); }
  friend Batch operator*(double a, Batch b) { return Batch(a * b.v); }
  friend Batch operator/(double a, Batch b) { return Batch(a / b.v); }

  using Mask = BatchMask<W, Math>;
  friend Mask operator<(Batch a, Batch b) { return Mask::of(Math::lt(a.v, b.v)); }
  friend Mask operator<=(Batch a, Batch b) { return Mask::of(Math::le(a.v, b.v)); }
  friend Mask operator>(Batch a, Batch b) { return Mask::of(Math::gt(a.v, b.v)); }
  friend Mask operator>=(Batch a, Batch b) { return Mask::of(Math::ge(a.v, b.v)); }
  friend Mask operator==(Batch a, Batch b) { return Mask::of(Math::eq(a.v, b.v)); }
  friend Mask operator!=(Batch a, Batch b) { return Mask::of(Math::ne(a.v, b.v)); }
  friend Mask operator<(Batch a, double b) { return Mask::of(Math::lt(a.v, b)); }
  friend Mask operator<=(Batch a, double b) { return Mask::of(Math::le(a.v, b)); }
  friend Mask operator>(Batch a, double b) { return Mask::of(Math::gt(a.v, b)); }
  friend Mask operator>=(Batch a, double b) { return Mask::of(Math::ge(a.v, b)); }
  friend Mask operator<(double a, Batch b) { return Mask::of(Math::lt(a, b.v)); }
  friend Mask operator<=(double a, Batch b) { return Mask::of(Math::le(a, b.v)); }
  friend Mask operator>(double a, Batch b) { return Mask::of(Math::gt(a, b.v)); }
  friend Mask operator>=(double a, Batch b) { return Mask::of(Math::ge(a, b.v)); }
};

/// A batch's comparison result is a BatchMask.
template <int W, class M>
struct ScalarTraits<Batch<W, M>> {
  using Mask = BatchMask<W, M>;
};
template <int W, class M>
inline constexpr int width<Batch<W, M>> = W;

/// Lane i of a batch, of a mask.
template <int W, class M>
inline double lane(const Batch<W, M>& x, int i) {
  return x.v[i];
}
template <int W, class M>
inline bool lane(const BatchMask<W, M>& m, int i) {
  return m.m[i] != 0;
}
template <int W, class M>
inline void set_lane(Batch<W, M>& x, int i, double v) {
  x.v[i] = v;
}
template <int W, class M>
inline void set_lane(BatchMask<W, M>& m, int i, bool v) {
  m.m[i] = v ? -1 : 0;
}
/// A mask of scalar type S whose lanes [0, n) are set (for double: n > 0).
template <class S>
inline Mask<S> first_lanes(int n) {
  if constexpr (width<S> == 1) {
    return n > 0;
  } else {
    Mask<S> m(false);
    for (int i = 0; i < width<S> && i < n; ++i) m.m[i] = -1;
    return m;
  }
}

/// `m ? a : b` lane by lane.
template <int W, class M>
inline Batch<W, M> select(BatchMask<W, M> m, Batch<W, M> a, Batch<W, M> b) {
  return Batch<W, M>(M::blend(m.m, a.v, b.v));
}
template <int W, class M>
inline Batch<W, M> select(BatchMask<W, M> m, double a, Batch<W, M> b) {
  return select(m, Batch<W, M>(a), b);
}
template <int W, class M>
inline Batch<W, M> select(BatchMask<W, M> m, Batch<W, M> a, double b) {
  return select(m, a, Batch<W, M>(b));
}
/// `m ? a : b` lane by lane of masks.
template <int W, class M>
inline BatchMask<W, M> select(BatchMask<W, M> m, BatchMask<W, M> a, BatchMask<W, M> b) {
  return BatchMask<W, M>((m.m & a.m) | (~m.m & b.m));
}
/// `m ? a : b` coefficient by coefficient of fixed-size Eigen objects of batches.
template <int W, class M, class Derived>
inline typename Derived::PlainObject select(BatchMask<W, M> m,
                                            const Eigen::MatrixBase<Derived>& a,
                                            const Eigen::MatrixBase<Derived>& b) {
  typename Derived::PlainObject r;
  for (Eigen::Index i = 0; i < r.size(); ++i)
    r.coeffRef(i) = select(m, a.coeff(i), b.coeff(i));
  return r;
}

/// True when every lane of m is set.
template <int W, class M>
inline bool all(BatchMask<W, M> m) {
  bool r = true;
  for (int i = 0; i < W; ++i) r = r && m.m[i] != 0;
  return r;
}
/// True when some lane of m is set.
template <int W, class M>
inline bool any(BatchMask<W, M> m) {
  bool r = false;
  for (int i = 0; i < W; ++i) r = r || m.m[i] != 0;
  return r;
}

/// Only a() when every lane selects it, only b() when none does; otherwise both sides
/// are evaluated and blended (a lane cannot skip an instruction). Each lane gets the
/// value of its side either way.
template <int W, class M, class FA, class FB>
inline auto select_lazy(BatchMask<W, M> m, const FA& a, const FB& b) {
  using R = decltype(select(m, a(), b()));
  if (all(m)) return R(a());
  if (!any(m)) return R(b());
  return select(m, a(), b());
}

/// The lanes' bit patterns (for sign operations).
template <int W, class M>
inline typename LaneTypes<W>::M bits(Batch<W, M> x) {
  typename LaneTypes<W>::M r;
  std::memcpy(&r, &x.v, sizeof r);
  return r;
}
template <int W, class M>
inline Batch<W, M> from_bits(typename LaneTypes<W>::M m) {
  Batch<W, M> r;
  std::memcpy(&r.v, &m, sizeof m);
  return r;
}
inline constexpr long long kSignBit = static_cast<long long>(0x8000000000000000ULL);

/// |x| (clears the sign bit, as fabs).
template <int W, class M>
inline Batch<W, M> abs(Batch<W, M> x) {
  return from_bits<W, M>(bits(x) & ~kSignBit);
}
/// |mag| with the sign bit of sgn (as copysign).
template <int W, class M>
inline Batch<W, M> copysign(Batch<W, M> mag, Batch<W, M> sgn) {
  return from_bits<W, M>((bits(mag) & ~kSignBit) | (bits(sgn) & kSignBit));
}
template <int W, class M>
inline Batch<W, M> copysign(double mag, Batch<W, M> sgn) {
  return copysign(Batch<W, M>(mag), sgn);
}
/// `b < a ? b : a` (std::min).
template <int W, class M>
inline Batch<W, M> min(Batch<W, M> a, Batch<W, M> b) {
  return select(b < a, b, a);
}
/// `a < b ? b : a` (std::max).
template <int W, class M>
inline Batch<W, M> max(Batch<W, M> a, Batch<W, M> b) {
  return select(a < b, b, a);
}
/// fmax as qm::fmax(double): the other operand when one is NaN.
template <int W, class M>
inline Batch<W, M> fmax(Batch<W, M> a, Batch<W, M> b) {
  return select(a != a, b, select(b != b, a, select(a < b, b, a)));
}
/// Not NaN and not infinite.
template <int W, class M>
inline BatchMask<W, M> isfinite(Batch<W, M> x) {
  return (x - x) == Batch<W, M>(0.0);
}
/// NaN.
template <int W, class M>
inline BatchMask<W, M> isnan(Batch<W, M> x) {
  return x != x;
}
/// Lanes where no coefficient of a fixed-size Eigen object of batches is NaN or infinite.
template <class Derived>
requires(!std::is_same_v<typename Derived::Scalar, double>) inline auto all_finite(
    const Eigen::MatrixBase<Derived>& x) -> typename Derived::Scalar::Mask {
  auto ok = typename Derived::Scalar::Mask(true);
  for (Eigen::Index i = 0; i < x.size(); ++i) ok = ok && isfinite(x.coeff(i));
  return ok;
}

/// The functions of the batch's math M (same bits per lane as the double functions).
#define QUADMC_BATCH_MATH1(name)                   \
  template <int W, class M>                        \
  inline Batch<W, M> name(Batch<W, M> x) {         \
    return M::name(x);                             \
  }
QUADMC_BATCH_MATH1(sqrt)
QUADMC_BATCH_MATH1(sin)
QUADMC_BATCH_MATH1(cos)
QUADMC_BATCH_MATH1(tanh)
QUADMC_BATCH_MATH1(exp)
QUADMC_BATCH_MATH1(expm1)
QUADMC_BATCH_MATH1(acos)
QUADMC_BATCH_MATH1(asin)
QUADMC_BATCH_MATH1(log)
#undef QUADMC_BATCH_MATH1
/// Four-quadrant arctangent of y/x [rad].
template <int W, class M>
inline Batch<W, M> atan2(Batch<W, M> y, Batch<W, M> x) {
  return M::atan2(y, x);
}

/// The generic math: lane by lane through the double functions (math/scalar.hpp), so
/// bit-identical to the scalar engine by construction; the default math of Batch<W>, for
/// tests (the engines use each path's BatchMath, src/simd/batch_math-inl.hpp).
struct LaneMath {
  QUADMC_BATCH_VECTOR_OPS
#define QUADMC_LANE_MATH1(name, f)                      \
  template <int W>                                      \
  static Batch<W, LaneMath> name(Batch<W, LaneMath> x) { \
    Batch<W, LaneMath> r;                               \
    for (int i = 0; i < W; ++i) r.v[i] = f(x.v[i]);     \
    return r;                                           \
  }
  QUADMC_LANE_MATH1(sqrt, __builtin_sqrt)
  QUADMC_LANE_MATH1(sin, qm::sin)
  QUADMC_LANE_MATH1(cos, qm::cos)
  QUADMC_LANE_MATH1(tanh, qm::tanh)
  QUADMC_LANE_MATH1(exp, qm::exp)
  QUADMC_LANE_MATH1(expm1, qm::expm1)
  QUADMC_LANE_MATH1(acos, qm::acos)
  QUADMC_LANE_MATH1(asin, qm::asin)
  QUADMC_LANE_MATH1(log, qm::log)
#undef QUADMC_LANE_MATH1
  template <int W>
  static Batch<W, LaneMath> atan2(Batch<W, LaneMath> y, Batch<W, LaneMath> x) {
    Batch<W, LaneMath> r;
    for (int i = 0; i < W; ++i) r.v[i] = qm::atan2(y.v[i], x.v[i]);
    return r;
  }
};

/// wrap_angle (math/scalar.hpp) lane by lane: the lanes already in (-pi, pi] pass, the
/// others take the scalar function's fmod path.
template <int W, class M>
inline Batch<W, M> wrap_angle(Batch<W, M> a) {
  constexpr double kPi = std::numbers::pi;
  if (all((a > -kPi) && (a <= kPi))) return a;
  Batch<W, M> r;
  for (int i = 0; i < W; ++i) r.v[i] = quadmc::wrap_angle(double(a.v[i]));
  return r;
}

}  // namespace quadmc::qm

namespace Eigen {

/// Eigen sees a batch as a real scalar with the costs of double, so that it unrolls and
/// orders every fixed-size expression as it does for double (bit identity per lane; the
/// project builds Eigen without its own packet code, EIGEN_DONT_VECTORIZE).
template <int W, class M>
struct NumTraits<quadmc::qm::Batch<W, M>> : GenericNumTraits<double> {
  using Real = quadmc::qm::Batch<W, M>;
  using NonInteger = quadmc::qm::Batch<W, M>;
  using Nested = quadmc::qm::Batch<W, M>;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
};

/// double (constants, gains) combined with batches gives batches.
template <int W, class M, class Op>
struct ScalarBinaryOpTraits<double, quadmc::qm::Batch<W, M>, Op> {
  using ReturnType = quadmc::qm::Batch<W, M>;
};
template <int W, class M, class Op>
struct ScalarBinaryOpTraits<quadmc::qm::Batch<W, M>, double, Op> {
  using ReturnType = quadmc::qm::Batch<W, M>;
};

}  // namespace Eigen
