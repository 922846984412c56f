#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "quadmc/sim/simulate.hpp"

namespace quadmc {
namespace {

double final_error(const Trace& tr) {
  const auto* p = tr.find("position");
  const auto* r = tr.find("position_ref");
  const std::size_t n = p->data.size();
  return (Eigen::Vector3d(p->data[n - 3], p->data[n - 2], p->data[n - 1]) -
          Eigen::Vector3d(r->data[n - 3], r->data[n - 2], r->data[n - 1]))
      .norm();
}

TEST(QuadrotorLoop, NominalTeelBsHoverReachesReference) {
  Scenario sc;
  sc.sim.duration_s = 60.0;
  Trace tr;
  const SimulationResult r =
      simulate(sc, parse_variant(PlantKind::kQuadrotor, "teel+bs"), &tr);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_EQ(r.steps, 60000u);
  EXPECT_EQ(tr.rows(), 60001u);
  EXPECT_LT(final_error(tr), 0.01);
  const auto* t = tr.find("t");
  EXPECT_DOUBLE_EQ(t->data.back(), 60.0);
  // The reference was actually followed: it climbed ~1 m.
  EXPECT_LT(tr.find("position")->data.back(), -0.99);
}

TEST(QuadrotorLoop, TraceStrideDecimatesRows) {
  Scenario sc;
  sc.sim.duration_s = 1.0;
  Trace tr;
  tr.stride = 10;
  const SimulationResult r =
      simulate(sc, parse_variant(PlantKind::kQuadrotor, "teel+bs"), &tr);
  ASSERT_EQ(r.status, Status::kOk);
  EXPECT_EQ(tr.rows(), 101u);
}

TEST(QuadrotorLoop, HugeDisturbanceIsRecordedAsFailureNotCrash) {
  Scenario sc;
  sc.sim.duration_s = 30.0;
  sc.disturbance.force.amplitude = {200.0, 200.0, 200.0};
  sc.disturbance.force.frequency_rad_s = {0.5, 0.3, 0.2};
  const SimulationResult r =
      simulate(sc, parse_variant(PlantKind::kQuadrotor, "teel+bs"));
  EXPECT_NE(r.status, Status::kOk);
  EXPECT_NE(r.status, Status::kError);
  const double ft = r.metrics[metric_offset(Metric::kFailTime)];
  EXPECT_GT(ft, 0.0);
  EXPECT_LT(ft, 30.0);
  EXPECT_NEAR(r.simulated_s, ft, 1e-9);
}

TEST(QuadrotorLoop, MetricsAreConsistentWithTrace) {
  Scenario sc;
  sc.sim.duration_s = 20.0;
  sc.disturbance.force.amplitude = {0.5, 0.5, 0.5};
  Trace tr;
  const SimulationResult r =
      simulate(sc, parse_variant(PlantKind::kQuadrotor, "teel+bs"), &tr);
  ASSERT_EQ(r.status, Status::kOk);
  const auto& p = tr.find("position")->data;
  const auto& pr = tr.find("position_ref")->data;
  double mx = 0.0, s2 = 0.0;
  const std::size_t n = tr.rows();
  for (std::size_t i = 0; i < n; ++i) {
    double e2 = 0;
    for (int k = 0; k < 3; ++k) e2 += std::pow(p[3 * i + k] - pr[3 * i + k], 2);
    mx = std::max(mx, std::sqrt(e2));
    s2 += e2;
  }
  EXPECT_NEAR(r.metrics[metric_offset(Metric::kPosMax)], mx, 1e-12);
  EXPECT_NEAR(r.metrics[metric_offset(Metric::kPosRms)], std::sqrt(s2 / n), 1e-12);
  const auto& T = tr.find("thrust")->data;
  EXPECT_NEAR(r.metrics[metric_offset(Metric::kThrustMax)],
              *std::max_element(T.begin(), T.end()), 1e-12);
}

}  // namespace
}  // namespace quadmc
