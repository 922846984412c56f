#pragma once
/// @file
/// The scalar vocabulary of the kernels (plant derivatives, laws, saturations, switching
/// functions, disturbances, metric accumulation). Every kernel is a template on its
/// scalar type `S` and uses only the functions of namespace `quadmc::qm` below for
/// arithmetic beyond + - * /, and `qm::select` instead of a branch on a value of type S.
/// This file gives them for `double` (the scalar engine) and, at its end, includes the
/// batch type (math/batch.hpp), which holds several samples (one per SIMD lane) and
/// provides the same functions, so that every kernel sees both and needs no change to run
/// several samples per instruction (docs/design.md, "Scalar-templated kernels").
///
/// The transcendental functions (sin, cos, tanh, exp, expm1, atan2, acos, asin, log) are
/// one lane of the vector math the batch type uses (Highway's contrib math on the instruction-set path
/// chosen at start, math/simd.hpp): a sample gives the same bits in the scalar and the
/// batched engine. The rest is IEEE arithmetic (+ - * /, sqrt) and the C++ conditional
/// operator.

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "quadmc/math/simd.hpp"

namespace quadmc {

/// Fixed-size vectors and matrices of a scalar type.
template <class S>
using Vec2 = Eigen::Matrix<S, 2, 1>;
template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using Vec4 = Eigen::Matrix<S, 4, 1>;
template <class S>
using Mat3 = Eigen::Matrix<S, 3, 3>;

namespace qm {

/// Per-scalar-type facts: the type of a comparison result (`Mask`).
template <class S>
struct ScalarTraits;

/// A plain double: comparisons give bool.
template <>
struct ScalarTraits<double> {
  using Mask = bool;
};

/// The comparison-result type of S (bool for double).
template <class S>
using Mask = typename ScalarTraits<S>::Mask;

/// `m ? a : b`, element by element for batch types.
inline double select(bool m, double a, double b) { return m ? a : b; }

/// `m ? a : b` on fixed-size Eigen objects of doubles (the whole object: one mask).
template <class Derived>
inline typename Derived::PlainObject select(bool m, const Eigen::MatrixBase<Derived>& a,
                                            const Eigen::MatrixBase<Derived>& b) {
  return m ? a.eval() : b.eval();
}

/// `m ? a() : b()` evaluating only the selected side for a scalar (a batch type
/// evaluates both and blends): for branches that avoid an expensive function.
template <class FA, class FB>
inline double select_lazy(bool m, const FA& a, const FB& b) {
  return m ? a() : b();
}

/// True when every lane of m is set (the mask itself for a scalar).
inline bool all(bool m) { return m; }
/// True when some lane of m is set.
inline bool any(bool m) { return m; }

/// Absolute value.
inline double abs(double x) { return std::fabs(x); }
/// |mag| with the sign of sgn.
inline double copysign(double mag, double sgn) { return std::copysign(mag, sgn); }
/// std::min semantics: `b < a ? b : a`.
inline double min(double a, double b) { return b < a ? b : a; }
/// std::max semantics: `a < b ? b : a`.
inline double max(double a, double b) { return a < b ? b : a; }
/// fmax: the other operand when one is NaN, else `a < b ? b : a` (as the batch type).
inline double fmax(double a, double b) {
  return std::isnan(a) ? b : (std::isnan(b) ? a : (a < b ? b : a));
}
/// Square root.
inline double sqrt(double x) { return std::sqrt(x); }
/// Sine [rad] (3 ULP).
inline double sin(double x) { return simd::math().sin(x); }
/// Cosine [rad] (3 ULP).
inline double cos(double x) { return simd::math().cos(x); }
/// Hyperbolic tangent (4 ULP).
inline double tanh(double x) { return simd::math().tanh(x); }
/// Exponential (1 ULP; x <= 706).
inline double exp(double x) { return simd::math().exp(x); }
/// exp(x) - 1, accurate near 0 (4 ULP; x <= 706).
inline double expm1(double x) { return simd::math().expm1(x); }
/// Four-quadrant arctangent of y/x [rad] (atan(y/x) with quadrant corrections).
inline double atan2(double y, double x) { return simd::math().atan2(y, x); }
/// Arc cosine [rad] on [-1, 1] (2 ULP).
inline double acos(double x) { return simd::math().acos(x); }
/// Arc sine [rad] on [-1, 1] (2 ULP).
inline double asin(double x) { return simd::math().asin(x); }
/// Natural logarithm for x > 0 (1 ULP).
inline double log(double x) { return simd::math().log(x); }
/// Not NaN and not infinite.
inline bool isfinite(double x) { return std::isfinite(x); }
/// NaN test.
inline bool isnan(double x) { return std::isnan(x); }

/// True when no coefficient of a fixed-size Eigen object of doubles is NaN or infinite.
template <class Derived>
requires std::is_same_v<typename Derived::Scalar, double>
inline bool all_finite(const Eigen::MatrixBase<Derived>& x) {
  bool ok = true;
  for (Eigen::Index i = 0; i < x.size(); ++i) ok = ok && std::isfinite(x.coeff(i));
  return ok;
}

/// Lanes of scalar type S: 1 for double, W for a batch (math/batch.hpp).
template <class S>
inline constexpr int width = 1;

/// Lane i of a value (the value itself for double).
inline double lane(double x, int) { return x; }
/// Lane i of a mask (the mask itself for bool).
inline bool lane(bool m, int) { return m; }
/// Sets lane i of x (x itself for double), of a mask.
inline void set_lane(double& x, int, double v) { x = v; }
inline void set_lane(bool& m, int, bool v) { m = v; }
/// Lane i of a fixed-size Eigen object (the object itself, evaluated, for double).
template <class Derived>
inline auto lane_of(const Eigen::MatrixBase<Derived>& m, int i) {
  Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> r;
  for (Eigen::Index k = 0; k < m.size(); ++k) r.coeffRef(k) = lane(m.coeff(k), i);
  return r;
}

}  // namespace qm

/// Wraps an angle [rad] to (-pi, pi].
inline double wrap_angle(double a) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (a > -kPi && a <= kPi) return a;
  double r = std::fmod(a + kPi, kTwoPi);
  if (r <= 0.0) r += kTwoPi;
  return r - kPi;
}

}  // namespace quadmc

// The batch type and its overloads of the functions above, declared before any kernel.
#include "quadmc/math/batch.hpp"
