#pragma once
/// @file
/// `qm::Batch<W, I>`: W doubles, one independent sample per SIMD lane, with the scalar
/// vocabulary of math/scalar.hpp (arithmetic, comparisons giving a `BatchMask<W, I>`,
/// `qm::select`, and the functions), so that every scalar-templated kernel runs W samples
/// per instruction (docs/design.md, "Batched engine").
///
/// Bit identity with the scalar engine: + - * / and sqrt are IEEE operations lane by
/// lane (correctly rounded, as for double; the project builds with -ffp-contract=off so
/// no multiply-add is fused), comparisons and selects are exact, and the transcendental
/// functions give every lane the bits of the scalar function (math/scalar.hpp,
/// math/simd.hpp). Eigen treats a batch as a real scalar with double's costs, so every
/// fixed-size expression is unrolled and ordered as for double.

#include <Eigen/Core>
#include <cstring>
#include <numbers>

#include "quadmc/math/rotation.hpp"
#include "quadmc/math/scalar.hpp"

// A batch wider than the unit's instruction set is passed in two halves: only an ABI
// note between units built for different sets, and batches never cross units by value.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace quadmc::qm {

/// GCC vector types of W doubles and W 64-bit lane masks.
template <int W>
struct LaneTypes;
template <>
struct LaneTypes<1> {
  typedef double D __attribute__((vector_size(8)));
  typedef long long M __attribute__((vector_size(8)));
};
template <>
struct LaneTypes<2> {
  typedef double D __attribute__((vector_size(16)));
  typedef long long M __attribute__((vector_size(16)));
};
template <>
struct LaneTypes<4> {
  typedef double D __attribute__((vector_size(32)));
  typedef long long M __attribute__((vector_size(32)));
};
template <>
struct LaneTypes<8> {
  typedef double D __attribute__((vector_size(64)));
  typedef long long M __attribute__((vector_size(64)));
};

/// Result of comparing batches: lane i all ones (true) or zero (false).
template <int W, int I = 0>
struct BatchMask {
  using M = typename LaneTypes<W>::M;
  M m;
  BatchMask() = default;
  /// The same truth value in every lane.
  BatchMask(bool b) : m(M{} + (b ? -1LL : 0LL)) {}  // NOLINT: broadcast
  explicit BatchMask(M v) : m(v) {}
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

/// W samples of a double quantity, one per lane. I distinguishes the batch types of the
/// instruction-set paths (0: generic, lane-by-lane transcendental functions), so that a
/// path's kernels never share an instantiation with another unit's.
template <int W, int I = 0>
struct Batch {
  static constexpr int kWidth = W;
  using D = typename LaneTypes<W>::D;
  D v;
  Batch() = default;
  /// The same value in every lane.
  Batch(double x) : v(D{} + x) {}  // NOLINT: broadcast, as a double literal in a kernel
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

  using Mask = BatchMask<W, I>;
  friend Mask operator<(Batch a, Batch b) { return Mask(a.v < b.v); }
  friend Mask operator<=(Batch a, Batch b) { return Mask(a.v <= b.v); }
  friend Mask operator>(Batch a, Batch b) { return Mask(a.v > b.v); }
  friend Mask operator>=(Batch a, Batch b) { return Mask(a.v >= b.v); }
  friend Mask operator==(Batch a, Batch b) { return Mask(a.v == b.v); }
  friend Mask operator!=(Batch a, Batch b) { return Mask(a.v != b.v); }
  friend Mask operator<(Batch a, double b) { return Mask(a.v < b); }
  friend Mask operator<=(Batch a, double b) { return Mask(a.v <= b); }
  friend Mask operator>(Batch a, double b) { return Mask(a.v > b); }
  friend Mask operator>=(Batch a, double b) { return Mask(a.v >= b); }
  friend Mask operator<(double a, Batch b) { return Mask(a < b.v); }
  friend Mask operator<=(double a, Batch b) { return Mask(a <= b.v); }
  friend Mask operator>(double a, Batch b) { return Mask(a > b.v); }
  friend Mask operator>=(double a, Batch b) { return Mask(a >= b.v); }
};

/// A batch's comparison result is a BatchMask.
template <int W, int I>
struct ScalarTraits<Batch<W, I>> {
  using Mask = BatchMask<W, I>;
};

/// `m ? a : b` lane by lane.
template <int W, int I>
inline Batch<W, I> select(BatchMask<W, I> m, Batch<W, I> a, Batch<W, I> b) {
  return Batch<W, I>(m.m ? a.v : b.v);
}
template <int W, int I>
inline Batch<W, I> select(BatchMask<W, I> m, double a, Batch<W, I> b) {
  return select(m, Batch<W, I>(a), b);
}
template <int W, int I>
inline Batch<W, I> select(BatchMask<W, I> m, Batch<W, I> a, double b) {
  return select(m, a, Batch<W, I>(b));
}
/// `m ? a : b` coefficient by coefficient of fixed-size Eigen objects of batches.
template <int W, int I, class Derived>
inline typename Derived::PlainObject select(BatchMask<W, I> m,
                                            const Eigen::MatrixBase<Derived>& a,
                                            const Eigen::MatrixBase<Derived>& b) {
  typename Derived::PlainObject r;
  for (Eigen::Index i = 0; i < r.size(); ++i)
    r.coeffRef(i) = select(m, a.coeff(i), b.coeff(i));
  return r;
}
/// Only a() when every lane selects it, only b() when none does; otherwise both sides
/// are evaluated and blended (a lane cannot skip an instruction). Each lane gets the
/// value of its side either way.
template <int W, int I, class FA, class FB>
inline auto select_lazy(BatchMask<W, I> m, const FA& a, const FB& b) {
  using R = decltype(select(m, a(), b()));
  if (all(m)) return R(a());
  if (!any(m)) return R(b());
  return select(m, a(), b());
}

/// True when every lane of m is set.
template <int W, int I>
inline bool all(BatchMask<W, I> m) {
  bool r = true;
  for (int i = 0; i < W; ++i) r = r && m.m[i] != 0;
  return r;
}
/// True when some lane of m is set.
template <int W, int I>
inline bool any(BatchMask<W, I> m) {
  bool r = false;
  for (int i = 0; i < W; ++i) r = r || m.m[i] != 0;
  return r;
}

/// The lanes' bit patterns (for sign operations).
template <int W, int I>
inline typename LaneTypes<W>::M bits(Batch<W, I> x) {
  typename LaneTypes<W>::M r;
  std::memcpy(&r, &x.v, sizeof r);
  return r;
}
template <int W, int I>
inline Batch<W, I> from_bits(typename LaneTypes<W>::M m) {
  Batch<W, I> r;
  std::memcpy(&r.v, &m, sizeof m);
  return r;
}
inline constexpr long long kSignBit = static_cast<long long>(0x8000000000000000ULL);

/// |x| (clears the sign bit, as fabs).
template <int W, int I>
inline Batch<W, I> abs(Batch<W, I> x) {
  return from_bits<W, I>(bits(x) & ~kSignBit);
}
/// |mag| with the sign bit of sgn (as copysign).
template <int W, int I>
inline Batch<W, I> copysign(Batch<W, I> mag, Batch<W, I> sgn) {
  return from_bits<W, I>((bits(mag) & ~kSignBit) | (bits(sgn) & kSignBit));
}
template <int W, int I>
inline Batch<W, I> copysign(double mag, Batch<W, I> sgn) {
  return copysign(Batch<W, I>(mag), sgn);
}
/// `b < a ? b : a` (std::min).
template <int W, int I>
inline Batch<W, I> min(Batch<W, I> a, Batch<W, I> b) {
  return select(b < a, b, a);
}
/// `a < b ? b : a` (std::max).
template <int W, int I>
inline Batch<W, I> max(Batch<W, I> a, Batch<W, I> b) {
  return select(a < b, b, a);
}
/// fmax as qm::fmax(double): the other operand when one is NaN.
template <int W, int I>
inline Batch<W, I> fmax(Batch<W, I> a, Batch<W, I> b) {
  return select(a != a, b, select(b != b, a, select(a < b, b, a)));
}
/// Not NaN and not infinite.
template <int W, int I>
inline BatchMask<W, I> isfinite(Batch<W, I> x) {
  return (x - x) == Batch<W, I>(0.0);
}
/// NaN.
template <int W, int I>
inline BatchMask<W, I> isnan(Batch<W, I> x) {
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
/// Square root (correctly rounded lane by lane, as std::sqrt).
template <int W, int I>
inline Batch<W, I> sqrt(Batch<W, I> x) {
  Batch<W, I> r;
  for (int i = 0; i < W; ++i) r.v[i] = __builtin_sqrt(x.v[i]);
  return r;
}

/// The transcendental functions, lane by lane through the scalar ones: bit-identical to
/// the scalar engine by construction. A batched path's translation unit provides faster
/// non-template overloads for its own width (W lanes per instruction, the same bits:
/// src/simd/math-inl.hpp); a template never outranks them.
#define QUADMC_BATCH_LANEWISE1(name)                               \
  template <int W, int I>                                          \
  inline Batch<W, I> name(Batch<W, I> x) {                         \
    Batch<W, I> r;                                                 \
    for (int i = 0; i < W; ++i) r.v[i] = qm::name(double(x.v[i])); \
    return r;                                                      \
  }
QUADMC_BATCH_LANEWISE1(sin)
QUADMC_BATCH_LANEWISE1(cos)
QUADMC_BATCH_LANEWISE1(tanh)
QUADMC_BATCH_LANEWISE1(exp)
QUADMC_BATCH_LANEWISE1(expm1)
QUADMC_BATCH_LANEWISE1(acos)
QUADMC_BATCH_LANEWISE1(asin)
#undef QUADMC_BATCH_LANEWISE1
/// Four-quadrant arctangent of y/x [rad], lane by lane.
template <int W, int I>
inline Batch<W, I> atan2(Batch<W, I> y, Batch<W, I> x) {
  Batch<W, I> r;
  for (int i = 0; i < W; ++i) r.v[i] = qm::atan2(double(y.v[i]), double(x.v[i]));
  return r;
}

/// wrap_angle (math/rotation.hpp) lane by lane: the lanes already in (-pi, pi] pass, the
/// others take the scalar function's fmod path.
template <int W, int I>
inline Batch<W, I> wrap_angle(Batch<W, I> a) {
  constexpr double kPi = std::numbers::pi;
  if (all((a > -kPi) && (a <= kPi))) return a;
  Batch<W, I> r;
  for (int i = 0; i < W; ++i) r.v[i] = quadmc::wrap_angle(double(a.v[i]));
  return r;
}

}  // namespace quadmc::qm

namespace Eigen {

/// Eigen sees a batch as a real scalar with the costs of double, so that it unrolls and
/// orders every fixed-size expression as it does for double (bit identity per lane; the
/// project builds Eigen without its own packet code, EIGEN_DONT_VECTORIZE).
template <int W, int I>
struct NumTraits<quadmc::qm::Batch<W, I>> : GenericNumTraits<double> {
  using Real = quadmc::qm::Batch<W, I>;
  using NonInteger = quadmc::qm::Batch<W, I>;
  using Nested = quadmc::qm::Batch<W, I>;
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
template <int W, int I, class Op>
struct ScalarBinaryOpTraits<double, quadmc::qm::Batch<W, I>, Op> {
  using ReturnType = quadmc::qm::Batch<W, I>;
};
template <int W, int I, class Op>
struct ScalarBinaryOpTraits<quadmc::qm::Batch<W, I>, double, Op> {
  using ReturnType = quadmc::qm::Batch<W, I>;
};

}  // namespace Eigen
