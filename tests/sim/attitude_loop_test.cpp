// Attitude-only plant and the five attitude laws (dissertation ch. 6-7,
// docs/design.md, "Attitude laws").

#include <gtest/gtest.h>

#include "quadmc/sim/simulate.hpp"
#include "sim/plants/attitude.hpp"

namespace quadmc {
namespace {

Scenario chapter6() {
  Scenario sc;
  sc.plant = PlantKind::kAttitude;
  sc.sim.duration_s = 10.0;
  sc.attitude_reference.amplitude_rad = {0.2, 0.2, 0.0};
  sc.attitude_reference.frequency_rad_s = {M_PI, 0.5 * M_PI, 0.0};
  sc.attitude.lambda1 = {5, 10, 4};
  sc.attitude.lambda2 = {10, 9, 8};
  sc.attitude.lambda3 = {4, 8, 4};
  sc.attitude.K = {5, 5, 5};
  return sc;
}

Scenario chapter7() {
  Scenario sc;
  sc.plant = PlantKind::kAttitude;
  sc.sim.duration_s = 10.0;
  sc.attitude_reference.amplitude_rad = {1.0, 1.0, -0.75};
  sc.attitude_reference.frequency_rad_s = {M_PI, 0.5 * M_PI, M_PI};
  sc.attitude.lambda1 = {6, 6, 6};
  sc.attitude.lambda2 = {4, 4, 4};
  sc.attitude.lambda3 = {0, 0, 0};
  sc.attitude.gamma = 5;
  sc.attitude.epsilon = 1.0;
  sc.attitude.mu = 0.01;
  sc.initial.omega_mode = OmegaInit::kReference;
  return sc;
}

struct SimRun {
  SimulationResult r;
  Trace tr;
  const std::vector<double>& col(const char* n) const { return tr.find(n)->data; }
};

SimRun run(const Scenario& sc, const char* variant) {
  SimRun out;
  sc.validate();
  out.r = simulate(sc, parse_variant(sc.plant, variant), &out.tr);
  EXPECT_EQ(out.r.status, Status::kOk) << variant << ": " << out.r.message;
  return out;
}

TEST(AttitudeReference, EtaDerivativesMatchFiniteDifferences) {
  AttitudeReferenceParams p;
  p.amplitude_rad = {1.0, 0.8, -0.75};
  p.frequency_rad_s = {M_PI, 0.5 * M_PI, 2.0};
  for (double t : {0.0, 0.37, 1.9, 4.2}) {
    const double h = 1e-5;
    const EulerReference a = evaluate_euler_reference(p, t - h),
                         b = evaluate_euler_reference(p, t + h),
                         c = evaluate_euler_reference(p, t);
    EXPECT_LT(((b.eta.eta - a.eta.eta) / (2 * h) - c.eta.eta_dot).norm(), 1e-8);
    EXPECT_LT(((b.eta.eta_dot - a.eta.eta_dot) / (2 * h) - c.eta.eta_ddot).norm(), 1e-7);
    // eta_d is the (R13, R23, psi) of R(Theta_d).
    const Eigen::Matrix3d R = euler_to_rotation(c.euler);
    EXPECT_NEAR(c.eta.eta.x(), R(0, 2), 1e-14);
    EXPECT_NEAR(c.eta.eta.y(), R(1, 2), 1e-14);
  }
}

TEST(AttitudeLoop, InitialOmegaReferenceStartsOnReferenceRate) {
  Scenario sc = chapter7();
  const EulerReference r0 = evaluate_euler_reference(sc.attitude_reference, 0.0);
  const Eigen::Vector3d w0 = attitude_initial_rate(sc, euler_to_rotation(r0.euler));
  // Body rate of the reference motion: Theta_d' = Psi(Theta_d) w.
  const Eigen::Vector3d expect = euler_rate_matrix(r0.euler).inverse() * r0.euler_rate;
  EXPECT_LT((w0 - expect).norm(), 1e-12);
  EXPECT_GT(w0.norm(), 3.0);  // pi rad/s on two axes
  SimRun out = run(sc, "bs");
  const auto& w = out.col("omega");
  EXPECT_LT((Eigen::Vector3d(w[0], w[1], w[2]) - expect).norm(), 1e-12);
}

TEST(AttitudeLoop, NominalBsLyapunovFunctionIsNonIncreasingAndErrorConverges) {
  Scenario sc = chapter6();
  sc.initial.euler_rad = {0.3, -0.25, 0.4};  // start away from the reference
  sc.sim.controller_rate_hz = 10000.0;
  SimRun out = run(sc, "bs");
  const auto &chi = out.col("chi"), &z1 = out.col("z1"), &z2 = out.col("z2");
  const std::size_t n = out.tr.rows();
  double worst_rise = 0.0, V0 = 0.0, Vend = 0.0;
  double prev = INFINITY;
  for (std::size_t k = 0; k < n; ++k) {
    double V = 0.0;
    for (int i = 0; i < 3; ++i)
      V += 0.5 * (chi[3 * k + i] * chi[3 * k + i] + z1[3 * k + i] * z1[3 * k + i] +
                  z2[3 * k + i] * z2[3 * k + i]);
    if (k == 0) V0 = V;
    if (k > 0) worst_rise = std::max(worst_rise, (V - prev) / V0);
    prev = V;
    Vend = V;
  }
  // Continuous time: V' = -chi'L1 chi - z1'L2 z1 - z2'L3 z2 <= 0. Sampled at 10 kHz with
  // a zero-order hold, any rise is a discretisation effect of order dt^2 relative to
  // V(0).
  EXPECT_LT(worst_rise, 1e-7);
  EXPECT_LT(Vend, 1e-6 * V0);
  EXPECT_LT(out.r.metrics[metric_offset(Metric::kPosTailMax)], 1e-4);
}

TEST(AttitudeLoop, PlestanGainFollowsBoundaryAndNeverDropsBelowMu) {
  Scenario sc = chapter7();
  sc.disturbance.torque.amplitude = {1.0, 1.0, 1.0};
  sc.attitude.epsilon = 0.02;  // inside the range of |z2| so both regimes occur
  sc.attitude.gamma = 20.0;
  SimRun out = run(sc, "asbs2");
  const auto &g = out.col("gain"), &z2 = out.col("z2");
  const std::size_t n = out.tr.rows();
  int up = 0, down = 0;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    for (int i = 0; i < 3; ++i) {
      const double K = g[3 * k + i], Kn = g[3 * (k + 1) + i],
                   a = std::fabs(z2[3 * k + i]);
      EXPECT_GE(Kn, sc.attitude.mu);
      if (K <= sc.attitude.mu) continue;
      if (a > sc.attitude.epsilon) {
        EXPECT_GT(Kn, K);
        ++up;
      } else if (a < sc.attitude.epsilon) {
        EXPECT_LE(Kn, K);
        ++down;
      }
    }
  }
  EXPECT_GT(up, 100);
  EXPECT_GT(down, 100);
}

TEST(AttitudeLoop, HuangGainNeverDecreases) {
  Scenario sc = chapter7();
  sc.disturbance.torque.amplitude = {1.0, 1.0, 1.0};
  SimRun out = run(sc, "asbs1");
  const auto& g = out.col("gain");
  for (std::size_t k = 3; k < g.size(); ++k) EXPECT_GE(g[k], g[k - 3]);
  EXPECT_GT(g[g.size() - 1], g[2]);
}

TEST(AttitudeLoop, SlidingGainAboveDisturbanceBoundEntersBoundaryLayer) {
  // Constant torque disturbance d = 2 rad/s^2 on the roll axis, unit inertia (no Coriolis
  // term), Lambda3 = 0 so only the switching term opposes d in the z2 dynamics.
  auto steady_z2 = [](double K) {
    Scenario sc;
    sc.plant = PlantKind::kAttitude;
    sc.vehicle = vehicle_preset("unit");
    sc.nominal.mass_kg = 1.0;
    sc.nominal.inertia_kgm2 = {1, 1, 1};
    sc.sim.duration_s = 20.0;
    sc.attitude_reference.amplitude_rad = {0, 0, 0};
    sc.attitude.lambda1 = {6, 6, 6};
    sc.attitude.lambda2 = {4, 4, 4};
    sc.attitude.lambda3 = {0, 0, 0};
    sc.attitude.K = {K, K, K};
    sc.disturbance.torque.bias = {2.0, 0.0, 0.0};
    SimRun out = run(sc, "sbs");
    const auto& z2 = out.col("z2");
    double m = 0.0;
    for (std::size_t k = out.tr.rows() / 2; k < out.tr.rows(); ++k)
      m = std::max(m, std::fabs(z2[3 * k]));
    return m;
  };
  const double w = Scenario{}.attitude.switching.width;
  EXPECT_LT(steady_z2(3.0), w);  // K = 3 > 2: inside the layer (w atanh(2/3) = 0.04)
  EXPECT_GT(steady_z2(1.0), 10.0 * w);  // K = 1 < 2: stays far outside
}

TEST(AttitudeLoop, AdaptiveBacksteppingEstimatesBoundedAndTrackingConverges) {
  // Exact structure, no disturbance: W = 1/2 (chi'chi + z1'z1 + z2'z2 + |a^ - a|^2 /
  // gamma) has W' = -chi'L1 chi - z1'L2 z1 - z2'(L3 + K) z2 <= 0, so W never rises and
  // |a^ - a| <= sqrt(2 gamma W(0)) bounds the estimates (they need not converge to a).
  Scenario sc = chapter6();
  sc.vehicle = vehicle_preset("hummingbird");  // Ixx != Iyy: all three a != 0
  sc.nominal.inertia_kgm2 = sc.vehicle.inertia_kgm2;
  sc.initial.euler_rad = {0.2, -0.2, 0.3};
  sc.sim.duration_s = 20.0;
  sc.sim.controller_rate_hz = 10000.0;
  SimRun out = run(sc, "abs");
  const Eigen::Vector3d a = coriolis_coefficients(sc.vehicle.inertia_kgm2);
  const auto &g = out.col("gain"), &chi = out.col("chi"), &z1 = out.col("z1"),
             &z2 = out.col("z2");
  double W0 = 0.0, prev = INFINITY, worst_rise = 0.0, max_dev = 0.0;
  for (std::size_t k = 0; k < out.tr.rows(); ++k) {
    double W = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double da = g[3 * k + i] - a[i];
      W += 0.5 * (chi[3 * k + i] * chi[3 * k + i] + z1[3 * k + i] * z1[3 * k + i] +
                  z2[3 * k + i] * z2[3 * k + i] + da * da / sc.attitude.gamma);
      max_dev = std::max(max_dev, std::fabs(da));
    }
    if (k == 0) W0 = W;
    if (k > 0) worst_rise = std::max(worst_rise, (W - prev) / W0);
    prev = W;
  }
  EXPECT_LT(worst_rise, 1e-7);
  EXPECT_LE(max_dev, std::sqrt(2.0 * sc.attitude.gamma * W0));
  EXPECT_GT(max_dev, 1e-3);  // the estimates did adapt
  // Tracking converges: the last quarter's error is below 1 % of the initial error.
  EXPECT_LT(out.r.metrics[metric_offset(Metric::kPosTailMax)],
            0.01 * out.r.metrics[metric_offset(Metric::kPosMax)]);
}

TEST(QuadrotorVariants, EveryVariantFliesNominalHoverWithinOneCentimetre) {
  for (const std::string& v : variant_names(PlantKind::kQuadrotor)) {
    Scenario sc;
    sc.sim.duration_s = 60.0;
    Trace tr;
    const SimulationResult r = simulate(sc, parse_variant(PlantKind::kQuadrotor, v), &tr);
    ASSERT_EQ(r.status, Status::kOk) << v;
    const auto& p = tr.find("position")->data;
    const auto& pr = tr.find("position_ref")->data;
    const std::size_t n = p.size();
    const double e =
        std::sqrt(std::pow(p[n - 1] - pr[n - 1], 2) + std::pow(p[n - 2] - pr[n - 2], 2) +
                  std::pow(p[n - 3] - pr[n - 3], 2));
    EXPECT_LT(e, 0.01) << v;
  }
}

TEST(QuadrotorVariants, GainMetricsReportEstimates) {
  Scenario sc;
  sc.sim.duration_s = 5.0;
  sc.disturbance.torque.amplitude = {1, 1, 1};
  const SimulationResult bs =
      simulate(sc, parse_variant(PlantKind::kQuadrotor, "rteel+bs"));
  EXPECT_TRUE(std::isnan(bs.metrics[metric_offset(Metric::kGainFinal)]));
  const SimulationResult a1 =
      simulate(sc, parse_variant(PlantKind::kQuadrotor, "rteel+asbs1"));
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(a1.metrics[metric_offset(Metric::kGainFinal) + i], 5.0);
    EXPECT_GE(a1.metrics[metric_offset(Metric::kGainMax) + i],
              a1.metrics[metric_offset(Metric::kGainMean) + i]);
  }
}

}  // namespace
}  // namespace quadmc
