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

#include <Eigen/Core>
#include <cmath>

#include "quadmc/control/geometric/lee_gains.hpp"
#include "quadmc/math/rotation.hpp"
#include "quadmc/model/vehicle_params.hpp"

namespace quadmc::geometric {

/// A unit vector b = u / |u| and its first two time derivatives from those of u.
struct UnitVectorJet {
  Eigen::Vector3d b, db, ddb;
  double norm;  ///< |u|
};

/// b = u/|u|: b' = (u' - n' b)/n, b'' = (u'' - n'' b - 2 n' b')/n with n' = b . u',
/// n'' = b' . u' + b . u''. Precondition: |u| > 0.
inline UnitVectorJet normalize_jet(const Eigen::Vector3d& u, const Eigen::Vector3d& du,
                                   const Eigen::Vector3d& ddu) {
  UnitVectorJet j;
  j.norm = u.norm();
  j.b = u / j.norm;
  const double dn = j.b.dot(du);
  j.db = (du - dn * j.b) / j.norm;
  const double ddn = j.db.dot(du) + j.b.dot(ddu);
  j.ddb = (ddu - ddn * j.b - 2.0 * dn * j.db) / j.norm;
  return j;
}

/// Desired attitude with its angular velocity and acceleration (body frame of Rd).
struct DesiredAttitude {
  Eigen::Matrix3d Rd;    ///< [b1c, b2d, b3d]
  Eigen::Vector3d Wd;    ///< desired angular velocity [rad/s]
  Eigen::Vector3d dWd;   ///< desired angular acceleration [rad/s^2]
  const char* singular;  ///< non-null: |A| = 0 or b1d parallel to b3d
};

/// Rd, Wd, Wd' from u = -A (along b3d) and its derivatives and the heading b1d.
inline DesiredAttitude desired_attitude(
    const Eigen::Vector3d& u, const Eigen::Vector3d& du, const Eigen::Vector3d& ddu,
    const Eigen::Vector3d& b1, const Eigen::Vector3d& db1, const Eigen::Vector3d& ddb1) {
  DesiredAttitude d;
  d.singular = nullptr;
  if (!(u.norm() > 1e-9)) {
    d.singular = "lee: thrust direction undefined (|A| = 0)";
    return d;
  }
  const UnitVectorJet b3 = normalize_jet(u, du, ddu);
  const Eigen::Vector3d c = b3.b.cross(b1);
  const Eigen::Vector3d dc = b3.db.cross(b1) + b3.b.cross(db1);
  const Eigen::Vector3d ddc =
      b3.ddb.cross(b1) + 2.0 * b3.db.cross(db1) + b3.b.cross(ddb1);
  if (!(c.norm() > 1e-9)) {
    d.singular = "lee: b1d parallel to b3d";
    return d;
  }
  const UnitVectorJet b2 = normalize_jet(c, dc, ddc);
  const Eigen::Vector3d b1c = b2.b.cross(b3.b);
  const Eigen::Vector3d db1c = b2.db.cross(b3.b) + b2.b.cross(b3.db);
  const Eigen::Vector3d ddb1c =
      b2.ddb.cross(b3.b) + 2.0 * b2.db.cross(b3.db) + b2.b.cross(b3.ddb);
  Eigen::Matrix3d dRd, ddRd;
  d.Rd << b1c, b2.b, b3.b;
  dRd << db1c, b2.db, b3.db;
  ddRd << ddb1c, b2.ddb, b3.ddb;
  d.Wd = vee(d.Rd.transpose() * dRd);
  d.dWd = vee(d.Rd.transpose() * ddRd);
  return d;
}

/// Attitude errors of the paper: eR, eW and the error function Psi = 1/2 tr(I - Rd^T R).
struct AttitudeError {
  Eigen::Vector3d eR, eW;
  double psi;
};

inline AttitudeError attitude_error(const Eigen::Matrix3d& R, const Eigen::Vector3d& W,
                                    const Eigen::Matrix3d& Rd,
                                    const Eigen::Vector3d& Wd) {
  AttitudeError e;
  const Eigen::Matrix3d RdtR = Rd.transpose() * R;
  e.eR = 0.5 * vee(RdtR - RdtR.transpose());  // (Rd^T R - R^T Rd)^v / 2
  e.eW = W - RdtR.transpose() * Wd;
  e.psi = 0.5 * (3.0 - RdtR.trace());
  return e;
}

/// The paper's moment M = -kR eR - kW eW + W x J W - J (W^ R^T Rd Wd - R^T Rd Wd')
/// [N m] with the nominal diagonal inertia J.
inline Eigen::Vector3d attitude_moment(const LeeGains& g, const Eigen::Vector3d& J,
                                       const Eigen::Matrix3d& R, const Eigen::Vector3d& W,
                                       const DesiredAttitude& d, const AttitudeError& e) {
  const Eigen::Matrix3d RtRd = R.transpose() * d.Rd;
  const Eigen::Vector3d JW = J.cwiseProduct(W);
  return -g.kR * e.eR - g.kW * e.eW + W.cross(JW) -
         J.cwiseProduct(W.cross(RtRd * d.Wd) - RtRd * d.dWd);
}

/// Reference of the law: position and four derivatives, heading angle and two
/// derivatives (b1d = (cos psi, sin psi, 0)).
struct LeeReference {
  Eigen::Vector3d x, v, a, j, s;
  double yaw, yaw_rate, yaw_acc;
};

/// Everything the law computes at one sample.
struct LeeCommand {
  double thrust_n;            ///< f [N] (may be negative: the paper's model has no rotor
                              ///< limit; the mixer, when on, clips it)
  Eigen::Vector3d moment_nm;  ///< M [N m], body
  DesiredAttitude desired;
  AttitudeError error;
  const char* singular;
};

/// The law. m0 and J0: nominal mass [kg] and diagonal inertia [kg m^2]; R, W: measured
/// attitude (R_IB) and body rate [rad/s]; x, v: position and velocity (NED).
inline LeeCommand lee_command(const LeeGains& g, double m0, const Eigen::Vector3d& J0,
                              const Eigen::Vector3d& x, const Eigen::Vector3d& v,
                              const Eigen::Matrix3d& R, const Eigen::Vector3d& W,
                              const LeeReference& r) {
  LeeCommand c;
  const double kx = g.kx_per_kg * m0, kv = g.kv_per_kg * m0;
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d ex = x - r.x, ev = v - r.v;
  const Eigen::Vector3d A = -kx * ex - kv * ev - m0 * kGravity * e3 + m0 * r.a;
  const Eigen::Vector3d b3 = R.col(2);
  const Eigen::Vector3d db3 = R * W.cross(e3);  // R W^ e3
  c.thrust_n = -A.dot(b3);
  // The model's acceleration and jerk give A' and A''.
  const Eigen::Vector3d acc = kGravity * e3 - c.thrust_n / m0 * b3;
  const Eigen::Vector3d dev = acc - r.a;
  const Eigen::Vector3d dA = -kx * ev - kv * dev + m0 * r.j;
  const double df = -dA.dot(b3) - A.dot(db3);
  const Eigen::Vector3d jerk = -(df * b3 + c.thrust_n * db3) / m0;
  const Eigen::Vector3d ddev = jerk - r.j;
  const Eigen::Vector3d ddA = -kx * dev - kv * ddev + m0 * r.s;
  const double cy = std::cos(r.yaw), sy = std::sin(r.yaw);
  const Eigen::Vector3d b1(cy, sy, 0.0), t1(-sy, cy, 0.0);
  const Eigen::Vector3d db1 = r.yaw_rate * t1;
  const Eigen::Vector3d ddb1 = r.yaw_acc * t1 - r.yaw_rate * r.yaw_rate * b1;
  c.desired = desired_attitude(-A, -dA, -ddA, b1, db1, ddb1);
  c.singular = c.desired.singular;
  if (c.singular) return c;
  c.error = attitude_error(R, W, c.desired.Rd, c.desired.Wd);
  c.moment_nm = attitude_moment(g, J0, R, W, c.desired, c.error);
  return c;
}

}  // namespace quadmc::geometric
