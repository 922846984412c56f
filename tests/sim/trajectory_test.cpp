#include "quadmc/sim/trajectory.hpp"

#include <gtest/gtest.h>

namespace quadmc {
namespace {

void expect_derivatives_match(const TrajectoryParams& tp, double t) {
  const double h = 1e-5;
  const ReferencePoint a = evaluate_trajectory(tp, t - h),
                       b = evaluate_trajectory(tp, t + h);
  const ReferencePoint c = evaluate_trajectory(tp, t);
  const Eigen::Vector3d v_fd = (b.p - a.p) / (2 * h), a_fd = (b.v - a.v) / (2 * h);
  EXPECT_LT((v_fd - c.v).norm(), 1e-8) << "t=" << t;
  EXPECT_LT((a_fd - c.a).norm(), 1e-8) << "t=" << t;
  // Jerk and snap (the geometric law's desired angular velocity and acceleration).
  const Eigen::Vector3d j_fd = (b.a - a.a) / (2 * h), s_fd = (b.j - a.j) / (2 * h);
  EXPECT_LT((j_fd - c.j).norm(), 1e-7 * (1 + c.j.norm())) << "t=" << t;
  EXPECT_LT((s_fd - c.s).norm(), 1e-7 * (1 + c.s.norm())) << "t=" << t;
  EXPECT_NEAR((b.yaw - a.yaw) / (2 * h), c.yaw_rate, 1e-9);
}

TEST(Trajectory, HoverClimbsToOneMetreWithDecayingExponential) {
  TrajectoryParams tp;
  EXPECT_DOUBLE_EQ(evaluate_trajectory(tp, 0.0).p.z(), 0.0);
  EXPECT_NEAR(evaluate_trajectory(tp, 10.0).p.z(), -(1.0 - std::exp(-1.0)), 1e-15);
  EXPECT_NEAR(evaluate_trajectory(tp, 200.0).p.z(), -1.0,
              1e-8);  // the corrected exp(-t/10)
  for (double t : {0.1, 1.0, 7.3, 33.0}) expect_derivatives_match(tp, t);
}

TEST(Trajectory, Figure8DerivativesAndPrintedPeriods) {
  TrajectoryParams tp;
  tp.kind = TrajectoryKind::kFigure8;
  for (double t : {10.0, 51.0, 80.0, 123.4, 300.0}) expect_derivatives_match(tp, t);
  // x = sin(pi (t-50)/150) and y = sin(pi (t-50)/37.5) as printed in 8.2.2.
  const ReferencePoint r = evaluate_trajectory(tp, 80.0);
  EXPECT_NEAR(r.p.x(), std::sin(M_PI * 30.0 / 150.0), 1e-14);
  EXPECT_NEAR(r.p.y(), std::sin(M_PI * 30.0 / 37.5), 1e-14);
  // Velocity jumps at t0 as printed (documented discontinuity).
  EXPECT_DOUBLE_EQ(evaluate_trajectory(tp, 49.999).v.x(), 0.0);
  EXPECT_GT(evaluate_trajectory(tp, 50.0).v.x(), 0.02);
}

TEST(Trajectory, CircleAndLeeDerivatives) {
  TrajectoryParams tp;
  tp.kind = TrajectoryKind::kCircle;
  tp.px_s = 20.0;
  for (double t : {55.0, 61.0}) expect_derivatives_match(tp, t);
  tp.kind = TrajectoryKind::kLee2010;
  for (double t : {0.3, 2.7}) expect_derivatives_match(tp, t);
}

TEST(Trajectory, YawRateAdvancesTheHeading) {
  TrajectoryParams tp;
  tp.kind = TrajectoryKind::kLee2010;
  tp.yaw_rad = 0.5;
  tp.yaw_rate_rad_s = M_PI;  // the paper's b1d = (cos pi t, sin pi t, 0) with yaw 0
  const ReferencePoint r = evaluate_trajectory(tp, 0.25);
  EXPECT_DOUBLE_EQ(r.yaw, 0.5 + M_PI / 4);
  EXPECT_EQ(r.yaw_rate, M_PI);
  EXPECT_EQ(r.yaw_acc, 0.0);
  for (double t : {0.1, 1.3}) expect_derivatives_match(tp, t);
  tp.yaw_rate_rad_s = 0.0;  // without a rate the yaw is the constant, exactly
  EXPECT_EQ(evaluate_trajectory(tp, 7.0).yaw, 0.5);
}

TEST(Trajectory, MaxVerticalAccelerationOfHoverIsAtStart) {
  TrajectoryParams tp;
  EXPECT_NEAR(max_vertical_acceleration(tp, 60.0), 1.0 / 100.0, 1e-12);
}

}  // namespace
}  // namespace quadmc
