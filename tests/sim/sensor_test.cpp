// The sensor stage (docs/design.md, "Sensors"): measured position, velocity, attitude
// and rate have the configured noise std (within 3 %) and gyro bias, are a pure function
// of (case seed, sample), and the metrics stay on the true state.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "quadmc/math/lane_normal.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulate.hpp"
#include "sim/plants/quadrotor.hpp"

namespace quadmc {
namespace {

using Plant = QuadrotorPlant::On<double>;

// The plant of scenario sc (one lane) and its output at t = 0.
struct OneModel {
  SimulationResult unused;
  Lanes<double> in;
  Plant::Model m;
  explicit OneModel(const Scenario& sc) : in(sc, nullptr, unused), m(in, sc.dt()) {}
  Plant::Output y0() const { return Plant::output(m, Plant::initial_state(m, in), 0.0); }
};

Scenario noisy() {
  Scenario sc;
  sc.sensor.position_std_m = {0.1, 0.2, 0.3};
  sc.sensor.velocity_std_m_s = {0.05, 0.02, 0.01};
  sc.sensor.attitude_std_rad = {0.01, 0.02, 0.03};
  sc.sensor.rate_std_rad_s = {0.1, 0.05, 0.2};
  sc.sensor.gyro_bias_rad_s = {0.01, -0.02, 0.03};
  sc.initial.euler_rad = {0.1, -0.2, 0.3};
  sc.noise_seed = 77;
  sc.validate();
  return sc;
}

TEST(Sensors, NoiseStdAndBiasAreTheConfiguredOnes) {
  const Scenario sc = noisy();
  const OneModel one(sc);
  const Plant::Model& m = one.m;
  const auto y = one.y0();
  const int n = 40000;
  Eigen::Array<double, 12, 1> sum = Eigen::Array<double, 12, 1>::Zero(), sq = sum;
  for (int k = 0; k < n; ++k) {
    const auto z = Plant::measure(m, y, k);
    const Eigen::AngleAxisd aa(y.R.transpose() * z.R);
    Eigen::Array<double, 12, 1> e;
    e << z.p - y.p, z.v - y.v, aa.angle() * aa.axis(), z.w - y.w;
    sum += e;
    sq += e * e;
    ASSERT_NEAR(z.error, (z.p - y.ref.p).norm(), 1e-15);  // errors of the measurement
    // The attitude noise is the rotation exp([theta]x) of its own deviates: orthonormal,
    // and its rotation vector is theta (deviates 12 k + 6 .. 8 of the lane's stream).
    const Eigen::Matrix3d rn = y.R.transpose() * z.R;
    ASSERT_LT((rn.transpose() * rn - Eigen::Matrix3d::Identity()).norm(), 1e-14) << k;
    ASSERT_GT(rn.determinant(), 0.0);
    Eigen::Vector3d theta;
    for (int i = 0; i < 3; ++i)
      theta[i] = sc.sensor.attitude_std_rad[i] *
                 qm::lane_normal<double>(m.sensor_seed.data(),
                                         12 * static_cast<std::uint64_t>(k) + 6 + i);
    ASSERT_LT((aa.angle() * aa.axis() - theta).norm(), 1e-13) << k;
  }
  const Eigen::Array<double, 12, 1> mean = sum / n;
  const Eigen::Array<double, 12, 1> sd = (sq / n - mean * mean).sqrt();
  Eigen::Array<double, 12, 1> want;
  want << sc.sensor.position_std_m, sc.sensor.velocity_std_m_s,
      sc.sensor.attitude_std_rad, sc.sensor.rate_std_rad_s;
  for (int i = 0; i < 12; ++i) {
    EXPECT_NEAR(sd[i] / want[i], 1.0, 0.03) << "channel " << i;
    const double bias = i >= 9 ? sc.sensor.gyro_bias_rad_s[i - 9] : 0.0;
    EXPECT_NEAR(mean[i], bias, 4.0 * want[i] / std::sqrt(n)) << "channel " << i;
  }
}

TEST(Sensors, SameSampleSameNoiseOtherSeedOtherNoise) {
  Scenario sc = noisy();
  const OneModel one(sc);
  const Plant::Model& m = one.m;
  const auto y = one.y0();
  EXPECT_EQ(Plant::measure(m, y, 5).p, Plant::measure(m, y, 5).p);
  EXPECT_NE(Plant::measure(m, y, 5).p, Plant::measure(m, y, 6).p);
  sc.noise_seed = 78;
  const OneModel two(sc);
  EXPECT_NE(Plant::measure(two.m, y, 5).p, Plant::measure(m, y, 5).p);
}

TEST(Sensors, MetricsStayOnTheTrueState) {
  Scenario sc;
  sc.sim.duration_s = 5.0;
  sc.disturbance.force.amplitude = {0.5, 0.5, 0.5};
  sc.sensor.position_std_m = {0.05, 0.05, 0.05};
  sc.sensor.rate_std_rad_s = {0.02, 0.02, 0.02};
  sc.noise_seed = 3;
  sc.validate();
  Trace tr;
  const SimulationResult r = simulate(sc, parse_variant(sc.plant, "rteel+sbs"), &tr);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  // pos_rms from the (true) trace, stride 1: sqrt(mean over the n + 1 samples of |e|^2).
  const auto& p = tr.find("position")->data;
  const auto& pr = tr.find("position_ref")->data;
  double s = 0.0;
  const std::size_t rows = p.size() / 3;
  for (std::size_t k = 0; k < rows; ++k) {
    double e2 = 0.0;
    for (int i = 0; i < 3; ++i)
      e2 += (p[3 * k + i] - pr[3 * k + i]) * (p[3 * k + i] - pr[3 * k + i]);
    s += e2;
  }
  const double rms = std::sqrt(s / static_cast<double>(rows));
  const double metric = r.metrics[metric_offset(Metric::kPosRms)];
  EXPECT_NEAR(metric, rms, 1e-9 * rms);
  // The controller did see the noise: the run differs from the noise-free one.
  Scenario clean = sc;
  clean.sensor = SensorParams{};
  const SimulationResult c =
      simulate(clean, parse_variant(sc.plant, "rteel+sbs"), nullptr);
  EXPECT_GT(std::fabs(metric - c.metrics[metric_offset(Metric::kPosRms)]), 1e-4);
}

}  // namespace
}  // namespace quadmc
