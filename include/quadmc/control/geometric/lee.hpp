#pragma once
/// @file
/// The geometric tracking law on SE(3) of Lee, Leok and McClamroch (CDC 2010), as
/// published, in quadmc's frames (inertial NED, body FRD: m x'' = m g e3 - f R e3,
/// docs/design.md, "Baseline laws"):
///
///   ex = x - xd, ev = v - vd,  A = -kx ex - kv ev - m g e3 + m xd''
///   f = -A . R e3,  b3d = -A / |A|,  b2d = b3d x b1d / |b3d x b1d|,
///   Rd = [b2d x b3d, b2d, b3d],  b1d = (cos psi_d, sin psi_d, 0)
///   eR = 1/2 (Rd^T R - R^T Rd)^v,  eW = W - R^T Rd Wd
///   M = -kR eR - kW eW + W x J W - J (W^ R^T Rd Wd - R^T Rd Wd')
///
/// Wd = (Rd^T Rd')^v and Wd' = (Rd^T Rd'')^v (the symmetric part -Wd^2 of
/// d/dt(Rd^T Rd') drops out of the vee) follow exactly from A, A', A'' and b1d, b1d',
/// b1d''. A' and A'' need the vehicle's acceleration and jerk: as in the paper's
/// derivation they are those of the controller's model (nominal mass, no disturbance):
/// x'' = g e3 - f/m R e3, x''' = -(f' R e3 + f R W^ e3)/m, with f' = -A' . R e3 - A . R
/// W^ e3 — no numerical differentiation and no filter; the reference supplies jerk and
/// snap. Tested in tests/control/lee_test.cpp.
///
/// The kernels are templates on the scalar type S (double; a batch type in the batched
/// engine, docs/design.md, "Batched engine"): the reference and the heading b1d are
/// shared by the lanes and stay double, and a singular case is a mask (its lanes' values
/// are meaningless), with the double form returning early as before.

#include <Eigen/Core>
#include <cmath>

#include "quadmc/control/geometric/lee_gains.hpp"
#include "quadmc/math/rotation.hpp"
#include "quadmc/math/scalar.hpp"
#include "quadmc/model/vehicle_params.hpp"

namespace quadmc::geometric {

/// Failure messages of the singular cases (literals: the result message of a lane).
inline constexpr const char* kLeeNoThrust = "lee: thrust direction undefined (|A| = 0)";
inline constexpr const char* kLeeParallel = "lee: b1d parallel to b3d";

/// A unit vector b = u / |u| and its first two time derivatives from those of u.
template <class S = double>
struct UnitVectorJetT {
  Vec3<S> b, db, ddb;
  S norm;  ///< |u|
};
using UnitVectorJet = UnitVectorJetT<double>;

/// b = u/|u|: b' = (u' - n' b)/n, b'' = (u'' - n'' b - 2 n' b')/n with n' = b . u',
/// n'' = b' . u' + b . u''. Precondition: |u| > 0.
template <class S>
inline UnitVectorJetT<S> normalize_jet(const Vec3<S>& u, const Vec3<S>& du,
                                       const Vec3<S>& ddu) {
  UnitVectorJetT<S> j;
  j.norm = u.norm();
  j.b = u / j.norm;
  const S dn = j.b.dot(du);
  j.db = (du - dn * j.b) / j.norm;
  const S ddn = j.db.dot(du) + j.b.dot(ddu);
  j.ddb = (ddu - ddn * j.b - S(2.0) * dn * j.db) / j.norm;
  return j;
}
inline UnitVectorJet normalize_jet(const Eigen::Vector3d& u, const Eigen::Vector3d& du,
                                   const Eigen::Vector3d& ddu) {
  return normalize_jet<double>(u, du, ddu);
}

/// Desired attitude with its angular velocity and acceleration (body frame of Rd).
template <class S = double>
struct DesiredAttitudeT {
  Mat3<S> Rd;                    ///< [b1c, b2d, b3d]
  Vec3<S> Wd;                    ///< desired angular velocity [rad/s]
  Vec3<S> dWd;                   ///< desired angular acceleration [rad/s^2]
  qm::Mask<S> no_thrust{false};  ///< |A| = 0 (kLeeNoThrust)
  qm::Mask<S> parallel{false};   ///< b1d parallel to b3d (kLeeParallel)
};
using DesiredAttitude = DesiredAttitudeT<double>;

/// The failure message of a double DesiredAttitude, nullptr when it is regular.
inline const char* singular_message(const DesiredAttitude& d) {
  return d.no_thrust ? kLeeNoThrust : d.parallel ? kLeeParallel : nullptr;
}

/// Rd, Wd, Wd' from u = -A (along b3d) and its derivatives and the heading b1d.
template <class S>
inline DesiredAttitudeT<S> desired_attitude(const Vec3<S>& u, const Vec3<S>& du,
                                            const Vec3<S>& ddu, const Vec3<S>& b1,
                                            const Vec3<S>& db1, const Vec3<S>& ddb1) {
  DesiredAttitudeT<S> d;
  d.no_thrust = !(u.norm() > 1e-9);
  if (qm::all(d.no_thrust)) return d;
  const UnitVectorJetT<S> b3 = normalize_jet<S>(u, du, ddu);
  const Vec3<S> c = b3.b.cross(b1);
  const Vec3<S> dc = b3.db.cross(b1) + b3.b.cross(db1);
  const Vec3<S> ddc = b3.ddb.cross(b1) + S(2.0) * b3.db.cross(db1) + b3.b.cross(ddb1);
  d.parallel = !d.no_thrust && !(c.norm() > 1e-9);
  if (qm::all(d.no_thrust || d.parallel)) return d;
  const UnitVectorJetT<S> b2 = normalize_jet<S>(c, dc, ddc);
  const Vec3<S> b1c = b2.b.cross(b3.b);
  const Vec3<S> db1c = b2.db.cross(b3.b) + b2.b.cross(b3.db);
  const Vec3<S> ddb1c =
      b2.ddb.cross(b3.b) + S(2.0) * b2.db.cross(b3.db) + b2.b.cross(b3.ddb);
  Mat3<S> dRd, ddRd;
  d.Rd << b1c, b2.b, b3.b;
  dRd << db1c, b2.db, b3.db;
  ddRd << ddb1c, b2.ddb, b3.ddb;
  d.Wd = vee<S>(Mat3<S>(d.Rd.transpose() * dRd));
  d.dWd = vee<S>(Mat3<S>(d.Rd.transpose() * ddRd));
  return d;
}
inline DesiredAttitude desired_attitude(
    const Eigen::Vector3d& u, const Eigen::Vector3d& du, const Eigen::Vector3d& ddu,
    const Eigen::Vector3d& b1, const Eigen::Vector3d& db1, const Eigen::Vector3d& ddb1) {
  return desired_attitude<double>(u, du, ddu, b1, db1, ddb1);
}

/// Attitude errors of the paper: eR, eW and the error function Psi = 1/2 tr(I - Rd^T R).
template <class S = double>
struct AttitudeErrorT {
  Vec3<S> eR, eW;
  S psi;
};
using AttitudeError = AttitudeErrorT<double>;

template <class S>
inline AttitudeErrorT<S> attitude_error(const Mat3<S>& R, const Vec3<S>& W,
                                        const Mat3<S>& Rd, const Vec3<S>& Wd) {
  AttitudeErrorT<S> e;
  const Mat3<S> RdtR = Rd.transpose() * R;
  e.eR = S(0.5) * vee<S>(Mat3<S>(RdtR - RdtR.transpose()));  // (Rd^T R - R^T Rd)^v / 2
  e.eW = W - RdtR.transpose() * Wd;
  e.psi = 0.5 * (3.0 - RdtR.trace());
  return e;
}
inline AttitudeError attitude_error(const Eigen::Matrix3d& R, const Eigen::Vector3d& W,
                                    const Eigen::Matrix3d& Rd,
                                    const Eigen::Vector3d& Wd) {
  return attitude_error<double>(R, W, Rd, Wd);
}

/// The paper's moment M = -kR eR - kW eW + W x J W - J (W^ R^T Rd Wd - R^T Rd Wd')
/// [N m] with the nominal diagonal inertia J.
template <class S>
inline Vec3<S> attitude_moment(const LeeGainsT<S>& g, const Vec3<S>& J, const Mat3<S>& R,
                               const Vec3<S>& W, const DesiredAttitudeT<S>& d,
                               const AttitudeErrorT<S>& e) {
  const Mat3<S> RtRd = R.transpose() * d.Rd;
  const Vec3<S> JW = J.cwiseProduct(W);
  return -g.kR * e.eR - g.kW * e.eW + W.cross(JW) -
         J.cwiseProduct(W.cross(RtRd * d.Wd) - RtRd * d.dWd);
}
inline Eigen::Vector3d attitude_moment(const LeeGains& g, const Eigen::Vector3d& J,
                                       const Eigen::Matrix3d& R, const Eigen::Vector3d& W,
                                       const DesiredAttitude& d, const AttitudeError& e) {
  return attitude_moment<double>(g, J, R, W, d, e);
}

/// Reference of the law: position and four derivatives, heading angle and two
/// derivatives (b1d = (cos psi, sin psi, 0)); shared by the lanes of a batch.
struct LeeReference {
  Eigen::Vector3d x, v, a, j, s;
  double yaw, yaw_rate, yaw_acc;
};

/// Everything the law computes at one sample.
template <class S = double>
struct LeeCommandT {
  S thrust_n;         ///< f [N] (may be negative: the paper's model has no rotor
                      ///< limit; the mixer, when on, clips it)
  Vec3<S> moment_nm;  ///< M [N m], body
  DesiredAttitudeT<S> desired;
  AttitudeErrorT<S> error;
};
using LeeCommand = LeeCommandT<double>;

/// The law. m0 and J0: nominal mass [kg] and diagonal inertia [kg m^2]; R, W: measured
/// attitude (R_IB) and body rate [rad/s]; x, v: position and velocity (NED). Singular
/// cases: c.desired.no_thrust, c.desired.parallel (moment and error unset in the double
/// form).
template <class S>
inline LeeCommandT<S> lee_command(const LeeGainsT<S>& g, const S& m0, const Vec3<S>& J0,
                                  const Vec3<S>& x, const Vec3<S>& v, const Mat3<S>& R,
                                  const Vec3<S>& W, const LeeReference& r) {
  LeeCommandT<S> c;
  const S kx = g.kx_per_kg * m0, kv = g.kv_per_kg * m0;
  const Vec3<S> e3 = Vec3<S>::UnitZ();
  const Vec3<S> ex = x - r.x.cast<S>(), ev = v - r.v.cast<S>();
  const Vec3<S> A = -kx * ex - kv * ev - m0 * kGravity * e3 + m0 * r.a.cast<S>();
  const Vec3<S> b3 = R.col(2);
  const Vec3<S> db3 = R * W.cross(e3);  // R W^ e3
  c.thrust_n = -A.dot(b3);
  // The model's acceleration and jerk give A' and A''.
  const Vec3<S> acc = S(kGravity) * e3 - c.thrust_n / m0 * b3;
  const Vec3<S> dev = acc - r.a.cast<S>();
  const Vec3<S> dA = -kx * ev - kv * dev + m0 * r.j.cast<S>();
  const S df = -dA.dot(b3) - A.dot(db3);
  const Vec3<S> jerk = -(df * b3 + c.thrust_n * db3) / m0;
  const Vec3<S> ddev = jerk - r.j.cast<S>();
  const Vec3<S> ddA = -kx * dev - kv * ddev + m0 * r.s.cast<S>();
  const double cy = std::cos(r.yaw), sy = std::sin(r.yaw);
  const Eigen::Vector3d b1(cy, sy, 0.0), t1(-sy, cy, 0.0);
  const Eigen::Vector3d db1 = r.yaw_rate * t1;
  const Eigen::Vector3d ddb1 = r.yaw_acc * t1 - r.yaw_rate * r.yaw_rate * b1;
  c.desired =
      desired_attitude<S>(-A, -dA, -ddA, b1.cast<S>(), db1.cast<S>(), ddb1.cast<S>());
  if (qm::all(c.desired.no_thrust || c.desired.parallel)) return c;
  c.error = attitude_error<S>(R, W, c.desired.Rd, c.desired.Wd);
  c.moment_nm = attitude_moment<S>(g, J0, R, W, c.desired, c.error);
  return c;
}
inline LeeCommand lee_command(const LeeGains& g, double m0, const Eigen::Vector3d& J0,
                              const Eigen::Vector3d& x, const Eigen::Vector3d& v,
                              const Eigen::Matrix3d& R, const Eigen::Vector3d& W,
                              const LeeReference& r) {
  return lee_command<double>(g, m0, J0, x, v, R, W, r);
}

}  // namespace quadmc::geometric
