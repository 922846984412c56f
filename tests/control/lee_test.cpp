// The geometric SE(3) law `lee` (Lee, Leok, McClamroch, CDC 2010; docs/design.md,
// "Baseline laws"): its error functions, the exact desired angular velocity and
// acceleration, the attitude loop's Lyapunov decrease, and the paper's two examples.

#include "quadmc/control/geometric/lee.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "quadmc/math/rotation.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/sim/variant.hpp"
#include "quadmc/study/parameters.hpp"

namespace quadmc {
namespace {

using geometric::attitude_error;
using geometric::attitude_moment;
using geometric::desired_attitude;
using geometric::normalize_jet;

// A smooth u(t) and b1(t) with analytic derivatives.
struct Signals {
  Eigen::Vector3d u, du, ddu, b1, db1, ddb1;
};
Signals signals(double t) {
  Signals s;
  s.u = {0.3 * std::sin(2 * t), -0.2 * std::cos(t), 9.0 + 0.5 * std::sin(3 * t)};
  s.du = {0.6 * std::cos(2 * t), 0.2 * std::sin(t), 1.5 * std::cos(3 * t)};
  s.ddu = {-1.2 * std::sin(2 * t), 0.2 * std::cos(t), -4.5 * std::sin(3 * t)};
  const double y = 0.7 * t + 0.1 * t * t, dy = 0.7 + 0.2 * t, ddy = 0.2;
  s.b1 = {std::cos(y), std::sin(y), 0};
  s.db1 = dy * Eigen::Vector3d(-std::sin(y), std::cos(y), 0);
  s.ddb1 = ddy * Eigen::Vector3d(-std::sin(y), std::cos(y), 0) - dy * dy * s.b1;
  return s;
}

geometric::DesiredAttitude desired_at(double t) {
  const Signals s = signals(t);
  return desired_attitude(s.u, s.du, s.ddu, s.b1, s.db1, s.ddb1);
}

TEST(Lee, NormalizeJetMatchesFiniteDifferences) {
  const double t = 0.8, h = 1e-5;
  const Signals a = signals(t - h), b = signals(t + h), c = signals(t);
  const auto ja = normalize_jet(a.u, a.du, a.ddu), jb = normalize_jet(b.u, b.du, b.ddu),
             jc = normalize_jet(c.u, c.du, c.ddu);
  EXPECT_NEAR(jc.b.norm(), 1.0, 1e-15);
  EXPECT_LT(((jb.b - ja.b) / (2 * h) - jc.db).norm(), 1e-9);
  EXPECT_LT(((jb.db - ja.db) / (2 * h) - jc.ddb).norm(), 1e-8);
}

TEST(Lee, DesiredAngularVelocityAndAccelerationAreExactDerivativesOfRd) {
  const double h = 1e-5;
  for (double t : {0.0, 0.4, 1.7, 3.1}) {
    const auto a = desired_at(t - h), b = desired_at(t + h), c = desired_at(t);
    ASSERT_EQ(geometric::singular_message(c), nullptr);
    EXPECT_LT((c.Rd.transpose() * c.Rd - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    EXPECT_NEAR(c.Rd.determinant(), 1.0, 1e-14);
    const Eigen::Matrix3d dRd = (b.Rd - a.Rd) / (2 * h);
    EXPECT_LT((vee(c.Rd.transpose() * dRd) - c.Wd).norm(), 1e-8) << t;
    EXPECT_LT(((b.Wd - a.Wd) / (2 * h) - c.dWd).norm(), 1e-7) << t;
  }
}

TEST(Lee, ErrorsVanishAtTheDesiredAttitudeAndMeasureTheAngle) {
  const auto d = desired_at(1.1);
  const Eigen::Vector3d W = d.Wd;  // R = Rd: eW = W - Wd
  const auto e0 = attitude_error(d.Rd, W, d.Rd, d.Wd);
  EXPECT_LT(e0.eR.norm(), 1e-15);
  EXPECT_LT(e0.eW.norm(), 1e-15);
  EXPECT_NEAR(e0.psi, 0.0, 1e-15);
  // R = Rd exp(theta n^): Psi = 1 - cos(theta), eR = sin(theta) n.
  const Eigen::Vector3d n = Eigen::Vector3d(1, -2, 0.5).normalized();
  for (double theta : {0.1, 1.0, 2.5}) {
    const Eigen::Matrix3d R = d.Rd * Eigen::AngleAxisd(theta, n).toRotationMatrix();
    const auto e =
        attitude_error(R, Eigen::Vector3d::Zero(), d.Rd, Eigen::Vector3d::Zero());
    EXPECT_NEAR(e.psi, 1.0 - std::cos(theta), 1e-14);
    EXPECT_LT((e.eR - std::sin(theta) * n).norm(), 1e-14);
  }
}

TEST(Lee, MomentOnTheDesiredAttitudeIsTheGyroscopicTermByHand) {
  // R = Rd = I, W = Wd = (1, 2, 3) rad/s, Wd' = 0: eR = eW = 0 and the paper's moment
  // reduces to its gyroscopic term W x J W = ((Jz - Jy) Wy Wz, (Jx - Jz) Wz Wx,
  // (Jy - Jx) Wx Wy), here (0.03 * 6, -0.04 * 3, 0.01 * 2) N m for J = diag(0.1, 0.11,
  // 0.14): the sign convention M = ... + W x J W (not - W x J W).
  const LeeGains g;
  const Eigen::Vector3d J(0.10, 0.11, 0.14), W(1.0, 2.0, 3.0);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const geometric::DesiredAttitude d{I, W, Eigen::Vector3d::Zero()};
  const auto e = attitude_error(I, W, I, W);
  ASSERT_EQ(e.eR.norm(), 0.0);
  ASSERT_EQ(e.eW.norm(), 0.0);
  const Eigen::Vector3d M = attitude_moment(g, J, I, W, d, e);
  EXPECT_NEAR(M.x(), 0.18, 1e-15);
  EXPECT_NEAR(M.y(), -0.12, 1e-15);
  EXPECT_NEAR(M.z(), 0.02, 1e-15);
}

// Attitude loop alone: J W' = -W x J W + M(R, W) toward a constant Rd, RK4 at 1 ms.
struct AttitudeRun {
  double psi0, psi_end, worst_rise, psi_max;
};
AttitudeRun run_attitude_loop(const Eigen::Matrix3d& R0, double T) {
  const LeeGains g = lee_gains_for_preset(vehicle_preset("lee2010"));
  const Eigen::Vector3d J(0.0820, 0.0845, 0.1377);
  const Eigen::Matrix3d Rd = Eigen::Matrix3d::Identity();
  geometric::DesiredAttitude d{Rd, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Quaterniond q(R0);
  Eigen::Vector3d W = Eigen::Vector3d::Zero();
  auto deriv = [&](const Eigen::Quaterniond& qq, const Eigen::Vector3d& w,
                   Eigen::Vector4d& dq, Eigen::Vector3d& dw) {
    const Eigen::Matrix3d R = qq.toRotationMatrix();
    const auto e = attitude_error(R, w, Rd, d.Wd);
    const Eigen::Vector3d M = attitude_moment(g, J, R, w, d, e);
    const Eigen::Quaterniond p = qq * Eigen::Quaterniond(0, w.x(), w.y(), w.z());
    dq = 0.5 * p.coeffs();
    dw = (-w.cross(J.cwiseProduct(w)) + M).cwiseQuotient(J);
  };
  auto lyapunov = [&](const Eigen::Quaterniond& qq, const Eigen::Vector3d& w) {
    const auto e = attitude_error(qq.toRotationMatrix(), w, Rd, d.Wd);
    return 0.5 * e.eW.dot(J.cwiseProduct(e.eW)) + g.kR * e.psi;
  };
  const double h = 1e-3;
  AttitudeRun r{};
  r.psi0 = attitude_error(q.toRotationMatrix(), W, Rd, d.Wd).psi;
  r.psi_max = r.psi0;
  double V = lyapunov(q, W);
  const double V0 = V;
  for (int k = 0; k < static_cast<int>(T / h); ++k) {
    Eigen::Vector4d k1q, k2q, k3q, k4q;
    Eigen::Vector3d k1w, k2w, k3w, k4w;
    auto add = [](const Eigen::Quaterniond& a, const Eigen::Vector4d& b, double s) {
      return Eigen::Quaterniond(Eigen::Vector4d(a.coeffs() + s * b));
    };
    deriv(q, W, k1q, k1w);
    deriv(add(q, k1q, h / 2), W + h / 2 * k1w, k2q, k2w);
    deriv(add(q, k2q, h / 2), W + h / 2 * k2w, k3q, k3w);
    deriv(add(q, k3q, h), W + h * k3w, k4q, k4w);
    q = add(q, k1q + 2 * k2q + 2 * k3q + k4q, h / 6);
    q.normalize();
    W += h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
    const double Vn = lyapunov(q, W);
    r.worst_rise = std::max(r.worst_rise, (Vn - V) / V0);
    V = Vn;
    r.psi_max =
        std::max(r.psi_max, attitude_error(q.toRotationMatrix(), W, Rd, d.Wd).psi);
  }
  r.psi_end = attitude_error(q.toRotationMatrix(), W, Rd, d.Wd).psi;
  return r;
}

TEST(Lee, AttitudeErrorFunctionDecreasesFromRandomStartsBelow179Degrees) {
  // V = 1/2 eW.J eW + kR Psi has V' = -kW |eW|^2 <= 0 for a constant Rd (the PD case of
  // the paper's Proposition 1), so from rest Psi(t) <= V(t)/kR <= Psi(0).
  std::mt19937_64 rng(2010);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> angle(0.05, 179.0 * M_PI / 180.0);
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d axis =
        Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
    const double a = i == 0 ? 179.0 * M_PI / 180.0 : angle(rng);
    const AttitudeRun r =
        run_attitude_loop(Eigen::AngleAxisd(a, axis).toRotationMatrix(), 10.0);
    EXPECT_LT(r.worst_rise, 1e-9) << "angle " << a;
    EXPECT_LE(r.psi_max, r.psi0 * (1 + 1e-12)) << "angle " << a;
    EXPECT_LT(r.psi_end, 1e-6 * r.psi0) << "angle " << a;
  }
}

Scenario lee2010_scenario() {
  Scenario sc;
  set_param(sc, *find_param("vehicle.preset"), "lee2010");
  return sc;
}

struct FinalState {
  Status status;
  double psi, ex;
};
FinalState final_state(const Scenario& sc) {
  Trace tr;
  tr.stride = static_cast<int>(sc.steps());  // first and last sample only
  const SimulationResult r =
      simulate(sc, parse_variant(PlantKind::kQuadrotor, "lee"), &tr);
  const auto& psi = tr.find("attitude_error_psi")->data;
  const auto& p = tr.find("position")->data;
  const auto& pr = tr.find("position_ref")->data;
  const std::size_t n = p.size();
  const Eigen::Vector3d e(p[n - 3] - pr[n - 3], p[n - 2] - pr[n - 2],
                          p[n - 1] - pr[n - 1]);
  return {r.status, psi.back(), e.norm()};
}

// The paper's second example: from R(0) =
// [[1,0,0],[0,-0.9995,-0.0314],[0,0.0314,-0.9995]] (178.2 deg about x), at rest at the
// origin, to hover at the origin.
Scenario flip_scenario() {
  Scenario sc = lee2010_scenario();
  sc.trajectory.climb_m = 0.0;
  sc.initial.euler_rad = {std::atan2(0.0314, -0.9995), 0.0, 0.0};
  sc.fail.overturn = false;
  sc.sim.duration_s = 6.0;
  return sc;
}

TEST(Lee, FlipExampleRecoversFromUpsideDownWithinSixSeconds) {
  const Eigen::Matrix3d R0 = euler_to_rotation(flip_scenario().initial.euler_rad);
  Eigen::Matrix3d paper;
  paper << 1, 0, 0, 0, -0.9995, -0.0314, 0, 0.0314, -0.9995;
  EXPECT_LT((R0 - paper).cwiseAbs().maxCoeff(), 1e-3);  // the printed matrix, 4 digits
  const FinalState f = final_state(flip_scenario());
  ASSERT_EQ(f.status, Status::kOk);
  EXPECT_LT(f.psi, 1e-4);
  EXPECT_LT(f.ex, 0.01);
  // With the overturn check on (the default) the same start is a failure at t = 0.
  Scenario on = flip_scenario();
  on.fail.overturn = true;
  const SimulationResult r = simulate(on, parse_variant(PlantKind::kQuadrotor, "lee"));
  EXPECT_EQ(r.status, Status::kOverturned);
  EXPECT_EQ(r.fail_time_s, 0.0);
}

// Random rotations: uniform axis, angle uniform in [0, max_deg].
std::vector<Eigen::Matrix3d> random_attitudes(int n, double max_deg, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> angle(0.0, max_deg * M_PI / 180.0);
  std::vector<Eigen::Matrix3d> out;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d axis =
        Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
    out.push_back(Eigen::AngleAxisd(angle(rng), axis).toRotationMatrix());
  }
  return out;
}

// Full closed loop (position and attitude) from rest at the hover point with attitude R0.
int full_loop_failures(const std::vector<Eigen::Matrix3d>& starts) {
  int failed = 0;
  for (const Eigen::Matrix3d& R0 : starts) {
    Scenario sc = flip_scenario();
    sc.sim.duration_s = 10.0;
    sc.initial.euler_rad = rotation_to_euler(R0);
    EXPECT_LT((euler_to_rotation(sc.initial.euler_rad) - R0).norm(), 1e-9);
    const FinalState f = final_state(sc);
    failed += !(f.status == Status::kOk && f.psi < 1e-4 && f.ex < 0.01);
  }
  return failed;
}

// Under AddressSanitizer (10-30x slower) the two large-angle property tests run the same
// code on fewer starts (3 min of the sanitizer suite otherwise); the Release suite runs
// them in full and asserts the counts docs/explanation/controllers.md quotes.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kStarts = 25;
#else
constexpr int kStarts = 500;
#endif

TEST(Lee, AlmostGlobal500RandomInitialAttitudesBelow179DegreesAllConverge) {
  // The attitude loop (constant Rd): the paper's almost-global result. All 500 converge.
  int converged = 0;
  for (const Eigen::Matrix3d& R0 : random_attitudes(kStarts, 179.0, 42)) {
    const AttitudeRun r = run_attitude_loop(R0, 10.0);
    converged += r.psi_end < 1e-6 * std::max(r.psi0, 1e-12) || r.psi0 < 1e-12;
  }
  EXPECT_EQ(converged, kStarts);
}

TEST(Lee, FullLoopConvergesFromAttitudeErrorsBelow90DegreesNotAlwaysFromLarger) {
  // Complete dynamics: the paper proves exponential stability for Psi(0) < 1 (attitude
  // error below 90 deg) and attractiveness beyond. Below 90 deg all 200 random starts
  // converge. From up to 179 deg, 2 of 500 (seed 42) diverge within 1 s: the position
  // loop's large horizontal demand swings b3d close to b1d = e1, where b2d = b3d x b1d /
  // |b3d x b1d| is nearly singular and the exact desired rate Wd explodes
  // (docs/explanation/controllers.md, "Baselines"). The count is a finding, asserted so
  // that the page stays true.
  if (kStarts < 500) {
    EXPECT_EQ(full_loop_failures(random_attitudes(kStarts, 90.0, 7)), 0);
    return;
  }
  EXPECT_EQ(full_loop_failures(random_attitudes(200, 90.0, 7)), 0);
  EXPECT_EQ(full_loop_failures(random_attitudes(500, 179.0, 42)), 2);
}

TEST(Lee, HelixExampleTracksWithinOneMillimetreAfterFiveSeconds) {
  // The paper's first example: xd = (0.4 t, 0.4 sin pi t, 0.6 cos pi t),
  // b1d = (cos pi t, sin pi t, 0), from rest at the origin with R = I.
  Scenario sc = lee2010_scenario();
  sc.trajectory.kind = TrajectoryKind::kLee2010;
  sc.trajectory.yaw_rate_rad_s = M_PI;
  sc.sim.duration_s = 10.0;
  Trace tr;
  const SimulationResult r =
      simulate(sc, parse_variant(PlantKind::kQuadrotor, "lee"), &tr);
  ASSERT_EQ(r.status, Status::kOk);
  const auto& t = tr.find("t")->data;
  const auto& p = tr.find("position")->data;
  const auto& pr = tr.find("position_ref")->data;
  double worst = 0, initial = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    double e2 = 0;
    for (int i = 0; i < 3; ++i) e2 += std::pow(p[3 * k + i] - pr[3 * k + i], 2);
    if (k == 0) initial = std::sqrt(e2);
    if (t[k] >= 5.0) worst = std::max(worst, std::sqrt(e2));
  }
  EXPECT_NEAR(initial, 0.6, 1e-12);  // starts 0.6 m from the reference
  EXPECT_LT(worst, 1e-3);
}

TEST(Lee, PresetGainsAreThePapersAndScaleWithInertia) {
  const LeeGains paper = lee_gains_for_preset(vehicle_preset("lee2010"));
  EXPECT_EQ(paper.kx_per_kg, 16.0);
  EXPECT_EQ(paper.kv_per_kg, 5.6);
  EXPECT_EQ(paper.kR, 8.81);
  EXPECT_EQ(paper.kW, 2.54);
  const LeeGains os4 = lee_gains_for_preset(vehicle_preset("os4"));
  EXPECT_EQ(os4.kR, LeeGains{}.kR);  // the struct defaults are os4's
  EXPECT_EQ(os4.kW, LeeGains{}.kW);
  EXPECT_NEAR(os4.kR / 7.5e-3, 8.81 / 0.08325, 1e-9);
  Scenario sc = lee2010_scenario();
  EXPECT_EQ(sc.lee.kR, 8.81);
  EXPECT_EQ(sc.nominal.mass_kg, 4.34);
}

}  // namespace
}  // namespace quadmc
