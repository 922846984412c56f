// The batched engine against the scalar one (docs/design.md, "Batched engine"), one batch
// at a time on the active path: every cascade variant, lee and pid, lanes that differ in
// mass, inertia, gains (pid: every one), disturbances and initial attitude, one lane that
// diverges early, one that goes singular (pid: has no singularity), a partial batch, and
// a pid batch with a lane upside down at rest on the reference (Eigen's opposite-vector
// case of FromTwoVectors on the path's batch type); every field of every lane's result
// equal bit for bit to simulate()'s. And which cases are batchable.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <vector>

#include "quadmc/sim/batched.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/sim/trajectory.hpp"
// The scalar pid's first step (after the batch type: the kernels' qm:: calls).
#include "quadmc/control/px4/px4_cascade.hpp"
#include "sim/controllers/pid.hpp"

namespace quadmc {
namespace {

bool same(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void expect_same(const SimulationResult& a, const SimulationResult& b,
                 const std::string& w) {
  EXPECT_EQ(a.status, b.status) << w;
  EXPECT_EQ(a.message, b.message) << w;
  EXPECT_EQ(a.steps, b.steps) << w;
  EXPECT_TRUE(same(a.simulated_s, b.simulated_s)) << w;
  EXPECT_TRUE(same(a.fail_time_s, b.fail_time_s)) << w;
  for (std::size_t m = 0; m < a.metrics.size(); ++m)
    EXPECT_TRUE(same(a.metrics[m], b.metrics[m]) ||
                (std::isnan(a.metrics[m]) && std::isnan(b.metrics[m])))
        << w << " metric " << m << ": " << a.metrics[m] << " vs " << b.metrics[m];
}

std::vector<Scenario> lanes(int n) {
  std::vector<Scenario> s(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Scenario& sc = s[static_cast<std::size_t>(i)];
    sc.sim.duration_s = 3.0;
    sc.sim.substeps = 2;  // the lanes share the time grid
    sc.vehicle.mass_kg = 0.55 + 0.05 * i;
    sc.vehicle.inertia_kgm2.x() *= 1.0 + 0.1 * i;
    sc.disturbance.force.amplitude = {0.3 * i, 0.5, 0.2};
    sc.disturbance.force.frequency_rad_s = {1.0 + i, 2.0, 0.5};
    sc.disturbance.torque.amplitude = {0.2, 0.1 * i, 0.0};
    sc.translational.axis[0].k[2] = 1.0 + 0.2 * i;
    sc.translational.switching.width = 0.001 * (1 + i);
    sc.attitude.K = Eigen::Vector3d::Constant(4.0 + i);
    sc.attitude.gamma = 3.0 + i;
    sc.lee.kx_per_kg *= 1.0 + 0.1 * i;
    sc.lee.kR *= 1.0 + 0.05 * i;
    sc.pid.for_each_field(PidGains{},
                          [i](auto& g, const auto& def) { g = def * (1.0 + 0.03 * i); });
    sc.pid.thrust_max = 1.0 - 0.02 * i;
    sc.pid.yaw_weight = 0.4 + 0.1 * i;
    sc.filter.wn_rad_s *= 1.0 + 0.05 * i;
    sc.initial.euler_rad = {0.05 * i, -0.03 * i, 0.1};
    sc.initial.position_m = {0.2, -0.1 * i, 0.0};
  }
  if (n > 1) s[1].fail.position_m = 0.21;  // diverges within the first samples
  if (n > 2) {
    // Cascades: det G = cos^2 phi ~ 0. Lee: on the reference's velocity, offset so that
    // A = -kx ex - kv ev - m0 g e3 + m0 a_d ~ 0 (no thrust direction).
    Scenario& sc = s[2];
    const ReferencePoint r = evaluate_trajectory(sc.trajectory, 0.0);
    sc.initial.euler_rad = {1.5707963, 0.0, 0.0};
    sc.initial.velocity_m_s = r.v;
    sc.initial.position_m =
        r.p + Eigen::Vector3d(r.a.x() / sc.lee.kx_per_kg, r.a.y() / sc.lee.kx_per_kg,
                              (r.a.z() - kGravity) / sc.lee.kx_per_kg);
  }
  for (auto& sc : s) sc.validate();
  return s;
}

TEST(BatchedEngine, EveryBatchedVariantGivesTheScalarResultsBitForBit) {
  const int w = batch_width();
  for (int n : {w, w - 1}) {
    if (n < 1) continue;
    const std::vector<Scenario> s = lanes(n);
    std::vector<const Scenario*> ps;
    for (const Scenario& sc : s) ps.push_back(&sc);
    int batched = 0;
    for (const auto& name : variant_names(PlantKind::kQuadrotor)) {
      const Variant v = parse_variant(PlantKind::kQuadrotor, name);
      if (!batchable(s[0], v)) continue;
      ++batched;
      std::vector<SimulationResult> out(static_cast<std::size_t>(n));
      simulate_batch(ps.data(), n, v, out.data());
      for (int i = 0; i < n; ++i)
        expect_same(out[static_cast<std::size_t>(i)],
                    simulate(s[static_cast<std::size_t>(i)], v),
                    name + " lane " + std::to_string(i));
      if (n > 1) EXPECT_EQ(out[1].status, Status::kDiverged) << name;
      if (n > 2 && name != "pid") EXPECT_EQ(out[2].status, Status::kSingular) << name;
      if (n > 0) EXPECT_EQ(out[0].status, Status::kOk) << name;
    }
    EXPECT_EQ(batched, 12);  // the ten cascades, lee and pid
  }
}

TEST(BatchedEngine, PidUpsideDownOnTheReferenceTakesTheOppositeVectorCase) {
  // The last lane (not lane 0: a lane mix-up would go unseen) at rest upside down exactly
  // on the reference: the commanded thrust is vertical and the body's z axis exactly
  // opposite it, so the reduced attitude is Eigen's SVD construction (lane by lane in
  // double inside the batch). The overturn check is off in every lane (a batch shares
  // it); the other lanes vary as in lanes().
  const int w = batch_width();
  std::vector<Scenario> s = lanes(w);
  const ReferencePoint r = evaluate_trajectory(s[0].trajectory, 0.0);
  ASSERT_EQ(r.a.x(), 0.0);
  ASSERT_EQ(r.a.y(), 0.0);
  const std::size_t u = static_cast<std::size_t>(w - 1);
  for (Scenario& sc : s) sc.fail.overturn = false;
  s[u].initial.position_m = r.p;
  s[u].initial.velocity_m_s = r.v;
  s[u].initial.euler_rad = {3.141592653589793, 0.0, 0.0};
  s[u].initial.omega_rad_s.setZero();
  for (auto& sc : s) sc.validate();
  // The case is taken: the first command's desired z axis against the body's.
  {
    const Pid::Params p(s[u]);
    const auto x = QuadrotorPlant::body_initial_state(s[u]);
    const Eigen::Vector3d p0 = x.segment<3>(0), v0 = x.segment<3>(3),
                          w0 = x.segment<3>(10);
    const Eigen::Matrix3d R0 =
        Eigen::Map<const Eigen::Quaterniond>(x.data() + 6).toRotationMatrix();
    px4::PidStateT<double> st;
    st.v_prev = v0;
    st.w_prev = w0;
    const px4::PidStepT<double> o = px4::pid_step<double>(
        p.gains, p.c, st, p.dt, p0, v0, w0, R0, r.p, r.v, r.a, r.yaw, r.yaw_rate);
    EXPECT_LT(R0.col(2).dot(o.Rd.col(2)), -1.0 + 1e-12);
  }
  std::vector<const Scenario*> ps;
  for (const Scenario& sc : s) ps.push_back(&sc);
  const Variant v = parse_variant(PlantKind::kQuadrotor, "pid");
  ASSERT_TRUE(batchable(s[0], v));
  std::vector<SimulationResult> out(static_cast<std::size_t>(w));
  simulate_batch(ps.data(), w, v, out.data());
  for (int i = 0; i < w; ++i)
    expect_same(out[static_cast<std::size_t>(i)],
                simulate(s[static_cast<std::size_t>(i)], v),
                "pid lane " + std::to_string(i));
  EXPECT_GT(out[u].steps, 10) << out[u].message;  // it flies on past the first samples
}

TEST(BatchedEngine, BatchableCases) {
  Scenario sc;
  const Variant cas = parse_variant(PlantKind::kQuadrotor, "rteel+asbs2");
  EXPECT_TRUE(batchable(sc, cas));
  EXPECT_TRUE(batchable(sc, parse_variant(PlantKind::kQuadrotor, "lee")));
  EXPECT_TRUE(batchable(sc, parse_variant(PlantKind::kQuadrotor, "pid")));
  Scenario m = sc;
  m.vehicle.mixer = true;
  EXPECT_FALSE(batchable(m, cas));
  Scenario l = sc;
  l.actuator.motor_tau_s = 0.02;
  EXPECT_FALSE(batchable(l, cas));
  Scenario d = sc;
  d.actuator.delay_s = 0.01;
  EXPECT_FALSE(batchable(d, cas));
  Scenario n = sc;
  n.sensor.rate_std_rad_s = {0.01, 0.01, 0.01};
  EXPECT_FALSE(batchable(n, cas));
  Scenario r = sc;
  r.wind.drag_kg_s = {0.1, 0.1, 0.1};
  EXPECT_FALSE(batchable(r, cas));
  // Lanes share the time grid, the reference and the code-selecting settings.
  Scenario t = sc;
  t.sim.duration_s = 2.0;
  EXPECT_FALSE(same_batch(sc, t));
  Scenario k = sc;
  k.attitude.switching.kind = SwitchingKind::kSign;
  EXPECT_FALSE(same_batch(sc, k));
  Scenario g = sc;
  g.attitude.gamma = 9.0;  // a gain: per lane
  EXPECT_TRUE(same_batch(sc, g));
}

}  // namespace
}  // namespace quadmc
