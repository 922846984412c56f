#pragma once
/// @file
/// Second-order forward-mode jet: a scalar function of time carried with its first and
/// second time derivatives, so compositions (sin, cos, products) give exact derivatives
/// of analytic references without numerical differentiation.

#include <cmath>

namespace quadmc {

/// f(t) with f'(t) and f''(t).
struct Jet2 {
  double v{0.0};   ///< value
  double d1{0.0};  ///< first derivative
  double d2{0.0};  ///< second derivative

  friend Jet2 operator+(const Jet2& a, const Jet2& b) {
    return {a.v + b.v, a.d1 + b.d1, a.d2 + b.d2};
  }
  friend Jet2 operator-(const Jet2& a, const Jet2& b) {
    return {a.v - b.v, a.d1 - b.d1, a.d2 - b.d2};
  }
  friend Jet2 operator-(const Jet2& a) { return {-a.v, -a.d1, -a.d2}; }
  friend Jet2 operator*(const Jet2& a, const Jet2& b) {
    return {a.v * b.v, a.d1 * b.v + a.v * b.d1,
            a.d2 * b.v + 2.0 * a.d1 * b.d1 + a.v * b.d2};
  }
  friend Jet2 operator*(double s, const Jet2& a) { return {s * a.v, s * a.d1, s * a.d2}; }
};

/// sin of a jet.
inline Jet2 sin(const Jet2& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return {s, c * a.d1, c * a.d2 - s * a.d1 * a.d1};
}
/// cos of a jet.
inline Jet2 cos(const Jet2& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return {c, -s * a.d1, -s * a.d2 - c * a.d1 * a.d1};
}

}  // namespace quadmc
