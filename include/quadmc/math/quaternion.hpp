#pragma once
/// @file
/// Quaternion arithmetic in scalar type S (double; a batch type in the batched engine):
/// Eigen's Quaternion operations with Eigen's arithmetic in Eigen's order (the project
/// builds Eigen without its packet code), so that for S = double each function returns
/// Eigen::Quaterniond's bits and each lane of a batch the double's bits. Eigen's branches
/// on values (the four cases of the rotation-matrix conversion, the opposite-vector case
/// of FromTwoVectors, the zero norm of inverse) become per-lane selections; a batch
/// evaluates only the cases some lane takes (docs/design.md, "Scalar-templated kernels"
/// and "Batched engine").

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "quadmc/math/scalar.hpp"

namespace quadmc {

/// A quaternion w + x i + y j + z k (Hamilton; as Eigen::Quaternion).
template <class S>
struct QuaternionT {
  S w, x, y, z;
  /// The vector part (x, y, z).
  Vec3<S> vec() const { return Vec3<S>(x, y, z); }
  /// Eigen's coeffs() order (x, y, z, w).
  Vec4<S> coeffs() const { return Vec4<S>(x, y, z, w); }
};

namespace qm {

/// m ? a : b per lane.
template <class S>
inline QuaternionT<S> select(Mask<S> m, const QuaternionT<S>& a,
                             const QuaternionT<S>& b) {
  return {select(m, a.w, b.w), select(m, a.x, b.x), select(m, a.y, b.y),
          select(m, a.z, b.z)};
}

/// The value of the first case whose mask holds, lane by lane; a case's value is
/// computed only when some remaining lane takes it (for double: only the taken case).
template <class S, class T>
class FirstCase {
 public:
  explicit FirstCase(const T& init) : value_(init) {}
  /// Lanes of m not yet decided take f().
  template <class F>
  FirstCase& when(Mask<S> m, F&& f) {
    const Mask<S> take = m && !done_;
    if (any(take)) {
      value_ = select(take, T(f()), value_);
      done_ = done_ || take;
    }
    return *this;
  }
  /// True while some lane has taken no case (for double: no case taken yet).
  bool open() const { return !all(done_); }
  /// The value so far (every lane decided when !open()).
  const T& value() const { return value_; }
  /// The remaining lanes take f().
  template <class F>
  T otherwise(F&& f) {
    if (!all(done_)) value_ = select(done_, value_, T(f()));
    return value_;
  }

 private:
  T value_;
  Mask<S> done_{false};
};

}  // namespace qm

/// Eigen's normalized() of a fixed-size vector: v / |v|, or v itself when |v| = 0.
template <class S, int N>
inline Eigen::Matrix<S, N, 1> normalized(const Eigen::Matrix<S, N, 1>& v) {
  const S n2 = v.squaredNorm();
  return qm::select(n2 > 0.0, Eigen::Matrix<S, N, 1>(v / qm::sqrt(n2)), v);
}

/// Eigen's quaternion product a b.
template <class S>
inline QuaternionT<S> operator*(const QuaternionT<S>& a, const QuaternionT<S>& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y + a.y * b.w + a.z * b.x - a.x * b.z,
          a.w * b.z + a.z * b.w + a.x * b.y - a.y * b.x};
}

/// Eigen's inverse(): the conjugate over the squared norm, zero for a zero quaternion.
template <class S>
inline QuaternionT<S> inverse(const QuaternionT<S>& q) {
  const S n2 = q.coeffs().squaredNorm();
  const auto pos = n2 > 0.0;
  const S z(0.0);
  return {qm::select(pos, S(q.w / n2), z), qm::select(pos, S(-q.x / n2), z),
          qm::select(pos, S(-q.y / n2), z), qm::select(pos, S(-q.z / n2), z)};
}

/// Eigen's Quaternion(const Matrix3&) (Shoemake): the quaternion of rotation matrix m.
template <class S>
inline QuaternionT<S> quaternion_from_rotation(const Mat3<S>& m) {
  const S t = m.trace();
  // Eigen's largest-diagonal case i, and the value of case i (j, k the next axes).
  const auto i1 = m(1, 1) > m(0, 0);
  const auto i2 = m(2, 2) > qm::select(i1, m(1, 1), m(0, 0));
  const auto diagonal = [&m](int i) {
    const int j = (i + 1) % 3, k = (j + 1) % 3;
    S c[3];
    const S r = qm::sqrt(m(i, i) - m(j, j) - m(k, k) + 1.0);
    c[i] = 0.5 * r;
    const S inv = 0.5 / r;
    const S w = (m(k, j) - m(j, k)) * inv;
    c[j] = (m(j, i) + m(i, j)) * inv;
    c[k] = (m(k, i) + m(i, k)) * inv;
    return QuaternionT<S>{w, c[0], c[1], c[2]};
  };
  const S zero(0.0);
  return qm::FirstCase<S, QuaternionT<S>>({zero, zero, zero, zero})
      .when(t > 0.0,
            [&] {
              const S r = qm::sqrt(t + 1.0);
              const S inv = 0.5 / r;
              return QuaternionT<S>{0.5 * r, (m(2, 1) - m(1, 2)) * inv,
                                    (m(0, 2) - m(2, 0)) * inv, (m(1, 0) - m(0, 1)) * inv};
            })
      .when(i2, [&] { return diagonal(2); })
      .when(i1, [&] { return diagonal(1); })
      .otherwise([&] { return diagonal(0); });
}

/// Eigen::Quaterniond::FromTwoVectors(u, v) (src/math/quaternion.cpp: out of line, so
/// that Eigen's SVD, which its opposite-vector case uses, is compiled once).
QuaternionT<double> eigen_from_two_vectors(const Eigen::Vector3d& u,
                                           const Eigen::Vector3d& v);

/// Eigen's Quaternion::FromTwoVectors(a, b): the shortest rotation taking a's direction
/// to b's. Nearly opposite vectors (cos < -1 + 1e-12) take Eigen's SVD construction, for
/// a batch lane by lane in double.
template <class S>
inline QuaternionT<S> quaternion_from_two_vectors(const Vec3<S>& a, const Vec3<S>& b) {
  const Vec3<S> v0 = normalized(a), v1 = normalized(b);
  const S c = v1.dot(v0);
  const auto opposite = c < -1.0 + Eigen::NumTraits<double>::dummy_precision();
  const auto eigen = [](const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    return eigen_from_two_vectors(u, v);
  };
  const auto regular = [&] {
    const Vec3<S> axis = v0.cross(v1);
    const S s = qm::sqrt((1.0 + c) * 2.0);
    const S invs = 1.0 / s;
    const Vec3<S> vec = axis * invs;
    return QuaternionT<S>{s * 0.5, vec[0], vec[1], vec[2]};
  };
  if constexpr (std::is_same_v<S, double>) {
    return opposite ? eigen(a, b) : regular();
  } else {
    QuaternionT<S> q = regular();
    if (qm::any(opposite)) {
      for (int i = 0; i < S::kWidth; ++i) {
        if (!opposite[i]) continue;
        const QuaternionT<double> e = eigen(Eigen::Vector3d(a[0][i], a[1][i], a[2][i]),
                                            Eigen::Vector3d(b[0][i], b[1][i], b[2][i]));
        q.w.set(i, e.w);
        q.x.set(i, e.x);
        q.y.set(i, e.y);
        q.z.set(i, e.z);
      }
    }
    return q;
  }
}

}  // namespace quadmc
