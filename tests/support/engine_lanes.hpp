#pragma once
// Lane inputs and comparisons for the engine-identity tests (tests/sim/batched_engine_test,
// test_law_variant_test): n valid scenarios of a plant for any n from 1 to 16, the
// quadrotor's features, and a batch's results and traces against the scalar engine's,
// bit for bit.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "quadmc/sim/batched.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/sim/trajectory.hpp"

namespace quadmc::test {

inline bool same(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

inline void expect_same(const SimulationResult& a, const SimulationResult& b,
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

inline void expect_same_trace(const Trace& a, const Trace& b, const std::string& w) {
  ASSERT_EQ(a.columns().size(), b.columns().size()) << w;
  EXPECT_EQ(a.rows(), b.rows()) << w;
  for (std::size_t c = 0; c < a.columns().size(); ++c) {
    const TraceColumn& x = a.columns()[c];
    const TraceColumn& y = b.columns()[c];
    EXPECT_EQ(x.name, y.name) << w;
    EXPECT_EQ(x.width, y.width) << w;
    EXPECT_EQ(x.unit, y.unit) << w;
    ASSERT_EQ(x.data.size(), y.data.size()) << w << " column " << x.name;
    for (std::size_t k = 0; k < x.data.size(); ++k)
      if (!same(x.data[k], y.data[k])) {
        ADD_FAILURE() << w << " column " << x.name << " value " << k << ": " << x.data[k]
                      << " vs " << y.data[k];
        break;
      }
  }
}

// A feature of the quadrotor plant, set on lane i (of u = i / 16 in [0, 1)).
struct Feature {
  const char* name;
  std::function<void(Scenario&, double u)> set;
};
inline const std::vector<Feature>& quadrotor_features() {
  static const std::vector<Feature> f = {
      {"plain", [](Scenario&, double) {}},
      {"mixer",
       [](Scenario& s, double u) {
         s.vehicle.mixer = true;
         s.vehicle.thrust_to_weight = 1.6 + u;  // some lanes clip
       }},
      {"lag", [](Scenario& s, double u) { s.actuator.motor_tau_s = 0.02 + 0.01 * u; }},
      {"delay", [](Scenario& s, double) { s.actuator.delay_s = 2.4 / 1000.0; }},
      {"sensor",
       [](Scenario& s, double u) {
         s.sensor.position_std_m = Eigen::Vector3d::Constant(0.01 + 0.02 * u);
         s.sensor.velocity_std_m_s = {0.01, 0.02 * u, 0.01};
         s.sensor.attitude_std_rad = {0.002, 0.001 + 0.003 * u, 0.002};
         s.sensor.rate_std_rad_s = Eigen::Vector3d::Constant(0.01 + 0.01 * u);
         s.sensor.gyro_bias_rad_s = {0.002 * u, -0.001, 0.0};
       }},
      {"drag",
       [](Scenario& s, double u) {
         s.wind.mean_m_s = {3.0 + u, -1.0, 0.0};
         s.wind.drag_kg_s = Eigen::Vector3d(0.25, 0.25, 0.1) * (1.0 + u);
       }},
      {"turbulence",
       [](Scenario& s, double u) {
         s.wind.mean_m_s = {5.0, 0.0, 0.0};
         s.wind.drag_kg_s = {0.25, 0.25, 0.1};
         s.wind.w20_m_s = 8.0 + 4.0 * u;
       }},
      {"oscillation",
       [](Scenario& s, double u) {  // the limit spans the lanes' tail RMS |w|
         s.fail.oscillation = true;
         s.fail.oscillation_window_s = 1.0;
         s.fail.oscillation_rate_rad_s = 1e-3 * std::pow(10.0, 3.0 * u);
       }},
      {"everything", [](Scenario& s, double u) {
         for (const char* n : {"mixer", "lag", "delay", "sensor", "turbulence", "oscillation"})
           for (const Feature& f : quadrotor_features())
             if (std::string(f.name) == n) f.set(s, u);
       }}};
  return f;
}

// n lanes of plant p (any n from 1 to 16), each valid: lane i varies with u = i / 16;
// lane 1 diverges within the first samples, lane 2 starts where the cascades' attitude
// map (the attitude plant's too) is singular and where Lee's thrust direction is
// undefined.
inline std::vector<Scenario> lanes(PlantKind p, int n, const Feature* feature = nullptr) {
  std::vector<Scenario> s(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double u = i / 16.0;
    Scenario& sc = s[static_cast<std::size_t>(i)];
    sc.plant = p;
    sc.sim.duration_s = 2.0;
    sc.noise_seed = 100 + static_cast<std::uint64_t>(i);
    sc.vehicle.inertia_kgm2.x() *= 1.0 + 0.3 * u;
    sc.nominal.mass_kg *= 1.0 + 0.05 * u;
    sc.disturbance.force.amplitude = {0.3 + u, 0.5, 0.2};
    sc.disturbance.force.frequency_rad_s = {1.0 + 3.0 * u, 2.0, 0.5};
    sc.disturbance.torque.amplitude = {0.2, 0.5 * u, 0.0};
    sc.translational.axis[0].k[2] = 1.0 + u;
    sc.translational.switching.width = 0.001 * (1.0 + 3.0 * u);
    sc.attitude.K = Eigen::Vector3d::Constant(4.0 + 2.0 * u);
    sc.attitude.gamma = 3.0 + 2.0 * u;
    sc.filter.wn_rad_s *= 1.0 + 0.2 * u;
    switch (p) {
      case PlantKind::kQuadrotor:
        sc.sim.substeps = 2;
        sc.vehicle.mass_kg = 0.55 + 0.2 * u;
        sc.lee.kx_per_kg *= 1.0 + 0.1 * u;
        sc.lee.kR *= 1.0 + 0.05 * u;
        sc.pid.for_each_field(PidGains{}, [u](auto& g, const auto& def) {
          g = def * (1.0 + 0.1 * u);
        });
        sc.pid.thrust_max = 1.0 - 0.05 * u;
        sc.pid.yaw_weight = 0.4 + 0.4 * u;
        sc.initial.euler_rad = {0.05 * u, -0.03 * u, 0.1};
        sc.initial.position_m = {0.2, -0.1 * u, 0.0};
        if (feature) feature->set(sc, u);
        break;
      case PlantKind::kAttitude:
        sc.initial.euler_rad = {0.1 * u, -0.1, 0.2 * u};
        break;
      case PlantKind::kIntegrator3:
        sc.sim.duration_s = 5.0;
        sc.initial.x = {0.5 * u, -0.2, 0.1 * u};
        break;
      case PlantKind::kSmc2:
        sc.initial.x = {0.5 + u, 0.0, 0.0};
        break;
    }
  }
  if (n > 1) {  // diverges within the first samples
    Scenario& sc = s[1];
    sc.initial.position_m = {0.2, -0.1, 0.0};
    sc.fail.position_m = p == PlantKind::kQuadrotor ? 0.21 : 0.3;
    sc.fail.rate_rad_s = p == PlantKind::kAttitude ? 0.5 : sc.fail.rate_rad_s;
    if (p == PlantKind::kIntegrator3) sc.initial.x = {0.29, 0.5, 0.5};
  }
  if (n > 2 && (p == PlantKind::kQuadrotor || p == PlantKind::kAttitude)) {
    // Cascades: det G = cos^2 phi ~ 0. Lee: on the reference's velocity, offset so that
    // A = -kx ex - kv ev - m0 g e3 + m0 a_d ~ 0 (no thrust direction).
    Scenario& sc = s[2];
    sc.initial.euler_rad = {1.5707963, 0.0, 0.0};
    if (p == PlantKind::kQuadrotor) {
      const ReferencePoint r = evaluate_trajectory(sc.trajectory, 0.0);
      sc.initial.velocity_m_s = r.v;
      sc.initial.position_m =
          r.p + Eigen::Vector3d(r.a.x() / sc.lee.kx_per_kg, r.a.y() / sc.lee.kx_per_kg,
                                (r.a.z() - kGravity) / sc.lee.kx_per_kg);
    }
  }
  for (auto& sc : s) sc.validate();
  return s;
}

// Runs lanes s of variant v as one batch (traced every 7th sample when `traced`) and one
// by one on the scalar engine, and compares every result and trace.
inline void expect_batch_equals_scalar(const std::vector<Scenario>& s, const Variant& v,
                                bool traced, const std::string& what) {
  const int n = static_cast<int>(s.size());
  std::vector<const Scenario*> ps;
  for (const Scenario& sc : s) ps.push_back(&sc);
  std::vector<Trace> bt(s.size()), st(s.size());
  std::vector<Trace*> tp;
  for (std::size_t i = 0; i < s.size(); ++i) {
    bt[i].stride = st[i].stride = 7;
    tp.push_back(traced && i != 1 ? &bt[i] : nullptr);  // lane 1 untraced: mixed lanes
  }
  std::vector<SimulationResult> out(s.size());
  simulate_batch(ps.data(), n, v, out.data(), tp.data());
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const std::string w = what + " " + v.name + " lane " + std::to_string(i) + "/" +
                          std::to_string(n);
    expect_same(out[k], simulate(s[k], v, tp[k] ? &st[k] : nullptr), w);
    if (tp[k]) expect_same_trace(bt[k], st[k], w);
  }
}

}  // namespace quadmc::test
