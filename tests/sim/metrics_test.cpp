// Every metric of the accumulator against its definition (docs/design.md, "Metrics"),
// computed here by hand on a synthetic sequence of observations, so a change in any
// metric's arithmetic fails a test.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "quadmc/sim/metric_accumulator.hpp"

namespace quadmc {
namespace {

constexpr double kDt = 0.1, kDuration = 1.0, kHover = 6.0;  // m0 g of thrust_l2
constexpr int kSamples = 11;                                // t = 0, 0.1, ..., 1.0

double metric(const MetricValues& v, Metric m, int i = 0) {
  return v[metric_offset(m) + i];
}

// A sequence with every observed quantity varying from sample to sample.
struct Sequence {
  std::vector<double> e{0.30, 0.02, 0.20, 0.04,  0.01, 0.06,
                        0.03, 0.02, 0.01, 0.005, 0.001};
  std::vector<double> yaw{0.1, -0.2, 0.05, 0.0, 0.3, -0.1, 0.02, 0.01, -0.03, 0.0, 0.04};
  std::vector<double> att{0.2, 0.1, 0.15, 0.05, 0.0, 0.1, 0.02, 0.03, 0.01, 0.0, 0.02};
  std::vector<double> thrust{6.0, 7.5, 5.0, 6.2, 6.1, 8.0, 5.9, 6.0, 6.3, 6.0, 5.8};
  std::vector<Eigen::Vector3d> torque;
  std::vector<Eigen::Vector3d> gain;
  std::vector<bool> clipped{false, true,  false, false, true, true,
                            false, false, false, false, false};
  std::vector<bool> nu_sat{true,  true, true,  false, false, false,
                           false, true, false, false, false};
  std::vector<double> r33{1.0, 0.99, 0.95, 0.97, 0.98, 0.9, 0.99, 1.0, 1.0, 0.99, 1.0};
  Sequence() {
    for (int k = 0; k < kSamples; ++k) {
      torque.emplace_back(0.01 * std::sin(k), -0.02 * k + 0.05, 0.003 * (k % 3));
      gain.emplace_back(5.0 + 0.1 * k, 5.0 - 0.3 * k + 0.02 * k * k, 5.0);
    }
  }
  // Feeds the first n samples (the run fails after them when n < kSamples).
  MetricValues run(int n, Status status, double fail_time, bool with_thrust = true,
                   bool with_gain = true) const {
    MetricSettings s;  // tail 0.25, settle tolerance 0.05
    MetricAccumulator acc(s, kDuration, kHover);
    for (int k = 0; k < n; ++k) {
      StepObservation o;
      o.t = k * kDt;
      o.interval_s = k < kSamples - 1 ? kDt : 0.0;
      o.error = e[k];
      o.yaw_error = yaw[k];
      o.att_error = att[k];
      if (with_thrust) o.thrust = thrust[k];
      o.torque = torque[k];
      o.rotor_clipped = clipped[k];
      o.nu_saturated = nu_sat[k];
      if (with_gain) o.gain = gain[k];
      o.r33 = r33[k];
      acc.observe(o);
    }
    return acc.finish(status, fail_time);
  }
};

double rms(const std::vector<double>& v, int n) {
  double s = 0.0;
  for (int k = 0; k < n; ++k) s += v[k] * v[k];
  return std::sqrt(s / n);
}

TEST(Metrics, EveryMetricOfACompleteRunMatchesItsDefinition) {
  const Sequence q;
  const MetricValues v = q.run(kSamples, Status::kOk, NAN);
  EXPECT_NEAR(metric(v, Metric::kPosRms), rms(q.e, kSamples), 1e-15);
  EXPECT_EQ(metric(v, Metric::kPosMax), 0.30);
  // Tail window: the last quarter, t >= 0.75: samples at 0.8, 0.9, 1.0.
  EXPECT_EQ(metric(v, Metric::kPosTailMax), 0.01);
  EXPECT_NEAR(metric(v, Metric::kYawRms), rms(q.yaw, kSamples), 1e-15);
  EXPECT_NEAR(metric(v, Metric::kAttRms), rms(q.att, kSamples), 1e-15);
  // |e| >= 0.05 last at t = 0.5; below from the next sample on.
  EXPECT_DOUBLE_EQ(metric(v, Metric::kSettleTime), 0.6);
  EXPECT_EQ(metric(v, Metric::kThrustMax), 8.0);
  double tsum = 0.0, tl2 = 0.0, eff = 0.0, tmax = 0.0, tv = 0.0;
  for (int k = 0; k < kSamples; ++k) {
    const double w = k < kSamples - 1 ? kDt : 0.0;  // rectangle rule, none at the end
    tsum += q.thrust[k];
    tl2 += (q.thrust[k] - kHover) * (q.thrust[k] - kHover) * w;
    eff += q.torque[k].squaredNorm() * w;
    tmax = std::max(tmax, q.torque[k].cwiseAbs().maxCoeff());
    if (k > 0) tv += (q.torque[k] - q.torque[k - 1]).cwiseAbs().sum();
  }
  EXPECT_NEAR(metric(v, Metric::kThrustMean), tsum / kSamples, 1e-14);
  EXPECT_NEAR(metric(v, Metric::kThrustL2), tl2, 1e-14);
  EXPECT_NEAR(metric(v, Metric::kEffortL2), eff, 1e-16);
  EXPECT_EQ(metric(v, Metric::kTorqueMax), tmax);
  EXPECT_NEAR(metric(v, Metric::kTorqueTv), tv / kDuration, 1e-15);
  EXPECT_DOUBLE_EQ(metric(v, Metric::kSatFraction), 3.0 / kSamples);
  EXPECT_DOUBLE_EQ(metric(v, Metric::kNuSatFraction), 4.0 / kSamples);
  for (int i = 0; i < 3; ++i) {
    double gmax = -INFINITY, gsum = 0.0;
    for (int k = 0; k < kSamples; ++k) {
      gmax = std::max(gmax, q.gain[k][i]);
      gsum += q.gain[k][i];
    }
    EXPECT_EQ(metric(v, Metric::kGainFinal, i), q.gain[kSamples - 1][i]) << i;
    EXPECT_EQ(metric(v, Metric::kGainMax, i), gmax) << i;
    EXPECT_NEAR(metric(v, Metric::kGainMean, i), gsum / kSamples, 1e-14) << i;
  }
  // The y gain dips and comes back: its maximum is the first value, not the last.
  EXPECT_GT(metric(v, Metric::kGainMax, 1), metric(v, Metric::kGainFinal, 1));
  EXPECT_EQ(metric(v, Metric::kR33Min), 0.9);
  EXPECT_TRUE(std::isnan(metric(v, Metric::kFailTime)));
}

TEST(Metrics, FailedRunKeepsMetricsUpToTheFailure) {
  const Sequence q;
  const int n = 7;  // samples t = 0 ... 0.6, failure at 0.6
  const MetricValues v = q.run(n, Status::kDiverged, 0.6);
  EXPECT_NEAR(metric(v, Metric::kPosRms), rms(q.e, n), 1e-15);
  EXPECT_EQ(metric(v, Metric::kPosMax), 0.30);
  EXPECT_TRUE(std::isnan(metric(v, Metric::kPosTailMax)));  // never reached the tail
  EXPECT_TRUE(std::isnan(metric(v, Metric::kSettleTime)));  // not settled if failed
  double tv = 0.0;
  for (int k = 1; k < n; ++k) tv += (q.torque[k] - q.torque[k - 1]).cwiseAbs().sum();
  EXPECT_NEAR(metric(v, Metric::kTorqueTv), tv / 0.6, 1e-15);  // per second run
  EXPECT_DOUBLE_EQ(metric(v, Metric::kSatFraction), 3.0 / n);
  EXPECT_EQ(metric(v, Metric::kFailTime), 0.6);
}

TEST(Metrics, SettleTimeIsZeroWithoutViolationAndUndefinedWhenStillOutside) {
  Sequence q;
  std::fill(q.e.begin(), q.e.end(), 0.01);
  EXPECT_EQ(metric(q.run(kSamples, Status::kOk, NAN), Metric::kSettleTime), 0.0);
  q.e.back() = 0.2;  // leaves the tolerance at the last sample
  EXPECT_TRUE(std::isnan(metric(q.run(kSamples, Status::kOk, NAN), Metric::kSettleTime)));
  q.e = std::vector<double>(kSamples, 0.01);
  q.e[3] = 0.05;  // exactly the tolerance counts as outside (|e| < tol is inside)
  EXPECT_DOUBLE_EQ(metric(q.run(kSamples, Status::kOk, NAN), Metric::kSettleTime), 0.4);
}

TEST(Metrics, UnobservedQuantitiesGiveNaN) {
  const Sequence q;
  const MetricValues v = q.run(kSamples, Status::kOk, NAN, /*with_thrust=*/false,
                               /*with_gain=*/false);
  for (Metric m : {Metric::kThrustMax, Metric::kThrustMean, Metric::kThrustL2})
    EXPECT_TRUE(std::isnan(metric(v, m))) << metric_info(m).name;
  for (Metric m : {Metric::kGainFinal, Metric::kGainMax, Metric::kGainMean})
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isnan(metric(v, m, i)));
  EXPECT_FALSE(std::isnan(metric(v, Metric::kEffortL2)));
  MetricAccumulator empty(MetricSettings{}, kDuration, kHover);
  for (double x : empty.finish(Status::kOk, NAN)) EXPECT_TRUE(std::isnan(x));
}

TEST(Metrics, ValidateNamesTheKey) {
  MetricSettings s;
  s.tail_fraction = 0.0;
  try {
    s.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("metrics.tail_fraction"), std::string::npos);
  }
  s = MetricSettings{};
  s.settle_tol_m = -1;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace quadmc
