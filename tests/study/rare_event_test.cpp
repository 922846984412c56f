// The event of `quadmc rare` (rare_event.hpp) and the pieces of its session that map a
// point to a case (rare_session.hpp): hand-computed scores and severities, the refusals
// of bad events, the normal CDF in both tails, and the noise seed of a point.

#include "quadmc/study/rare_event.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "quadmc/study/parameters.hpp"
#include "quadmc/workflow/rare_session.hpp"

namespace quadmc {
namespace {

int slot(PlantKind p, Metric m) {
  for (const auto& c : metric_columns(p))
    if (c.metric == m) return c.slot;
  return -1;
}

SimulationResult run_with(Status s, double pos_max, double r33_min, double pos_rms = 0.1) {
  SimulationResult r;
  r.status = s;
  r.metrics.fill(NAN);
  r.metrics[slot(PlantKind::kQuadrotor, Metric::kPosMax)] = pos_max;
  r.metrics[slot(PlantKind::kQuadrotor, Metric::kR33Min)] = r33_min;
  r.metrics[slot(PlantKind::kQuadrotor, Metric::kPosRms)] = pos_rms;
  return r;
}

TEST(RareEvent, ParsesFailureAndMetricEvents) {
  const RareEvent f = parse_rare_event(" failure ", PlantKind::kQuadrotor);
  EXPECT_TRUE(f.failure);
  EXPECT_EQ(f.threshold(), 1.0);
  EXPECT_EQ(f.text, "failure");
  const RareEvent a = parse_rare_event("pos_rms>0.5", PlantKind::kQuadrotor);
  EXPECT_FALSE(a.failure);
  EXPECT_EQ(a.column.name, "pos_rms");
  EXPECT_EQ(a.threshold(), std::nextafter(0.5, 1.0));  // strict: 0.5 itself is outside
  EXPECT_EQ(a.text, "pos_rms > 0.5");
  const RareEvent b = parse_rare_event("r33_min <= 0.25", PlantKind::kQuadrotor);
  EXPECT_EQ(b.threshold(), -0.25);  // severity -r33_min >= -0.25
  // An atom at the threshold: `sat_fraction > 0` leaves the runs at exactly 0 out,
  // `>= 0` takes them in.
  const Scenario sc;
  const RareEvent gt = parse_rare_event("sat_fraction > 0", PlantKind::kQuadrotor);
  const RareEvent ge = parse_rare_event("sat_fraction >= 0", PlantKind::kQuadrotor);
  SimulationResult zero = run_with(Status::kOk, 0.1, 0.9);
  zero.metrics[slot(PlantKind::kQuadrotor, Metric::kSatFraction)] = 0.0;
  EXPECT_LT(rare_severity(gt, sc, zero), gt.threshold());
  EXPECT_GE(rare_severity(ge, sc, zero), ge.threshold());
  const RareEvent lt = parse_rare_event("r33_min < 0.5", PlantKind::kQuadrotor);
  EXPECT_LT(rare_severity(lt, sc, run_with(Status::kOk, 0.1, 0.5)), lt.threshold());
  EXPECT_EQ(b.severity_name(), "-r33_min");
}

TEST(RareEvent, RefusesBadEventsNamingWhatIsWrong) {
  auto msg = [](const std::string& t) {
    try {
      (void)parse_rare_event(t, PlantKind::kQuadrotor);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(msg("pos_rmss > 1").find("'pos_rmss' is not a metric of plant quadrotor; did you "
                                     "mean 'pos_rms'"),
            std::string::npos)
      << msg("pos_rmss > 1");
  EXPECT_NE(msg("pos_rms > inf").find("'inf' is not a finite number"), std::string::npos);
  EXPECT_NE(msg("pos_rms > nan").find("is not a finite number"), std::string::npos);
  EXPECT_NE(msg("pos_rms > 1e999").find("is not a finite number"), std::string::npos);
  EXPECT_NE(msg("pos_rms").find("no comparison operator"), std::string::npos);
  EXPECT_NE(msg("pos_rms > ").find("no threshold"), std::string::npos);
  EXPECT_NE(msg("0 < pos_rms < 1").find("more than one comparison"), std::string::npos);
}

TEST(RareEvent, TheFailureScoreReachesOneExactlyWhereACheckTrips) {
  Scenario sc;
  sc.fail.position_m = 0.8;
  sc.fail.overturn = true;
  // ok: the larger of 0.4 / 0.8 and 1 - 0.7
  EXPECT_DOUBLE_EQ(failure_score(sc, run_with(Status::kOk, 0.4, 0.7)), 0.5);
  EXPECT_DOUBLE_EQ(failure_score(sc, run_with(Status::kOk, 0.16, 0.4)), 0.6);
  // an ok run never reaches 1, a failed one always does
  EXPECT_LT(failure_score(sc, run_with(Status::kOk, 0.8, 0.9)), 1.0);
  EXPECT_DOUBLE_EQ(failure_score(sc, run_with(Status::kDiverged, 1.2, 0.9)), 1.5);
  EXPECT_EQ(failure_score(sc, run_with(Status::kOverturned, 0.1, 0.2)), 1.0);
  EXPECT_DOUBLE_EQ(failure_score(sc, run_with(Status::kOverturned, 0.1, -0.5)), 1.5);
  EXPECT_EQ(failure_score(sc, run_with(Status::kOscillating, 0.1, 0.9)), 1.0);
  EXPECT_EQ(failure_score(sc, run_with(Status::kNonfinite, NAN, NAN)), INFINITY);
  EXPECT_EQ(failure_score(sc, run_with(Status::kError, NAN, NAN)), INFINITY);
  EXPECT_TRUE(std::isnan(failure_score(sc, run_with(Status::kInvalid, NAN, NAN))));
  // without the overturn check, r33_min does not count
  sc.fail.overturn = false;
  EXPECT_DOUBLE_EQ(failure_score(sc, run_with(Status::kOk, 0.16, 0.4)), 0.2);
}

TEST(RareEvent, AFailedRunIsTheMetricsWorstValue) {
  const Scenario sc;
  const RareEvent high = parse_rare_event("pos_rms > 0.5", PlantKind::kQuadrotor);
  EXPECT_EQ(rare_severity(high, sc, run_with(Status::kOk, 0.1, 0.9, 0.3)), 0.3);
  EXPECT_EQ(rare_severity(high, sc, run_with(Status::kDiverged, 11, 0.9, 0.3)), INFINITY);
  const RareEvent good = parse_rare_event("pos_rms < 0.01", PlantKind::kQuadrotor);
  EXPECT_EQ(rare_severity(good, sc, run_with(Status::kOk, 0.1, 0.9, 0.005)), -0.005);
  EXPECT_EQ(rare_severity(good, sc, run_with(Status::kDiverged, 11, 0.9, 0.005)), -INFINITY);
  const RareEvent r33 = parse_rare_event("r33_min < 0.3", PlantKind::kQuadrotor);
  // r33_min is better higher: a failed run's worst is -infinity, in the event
  EXPECT_EQ(rare_severity(r33, sc, run_with(Status::kOverturned, 1, -0.2)), INFINITY);
  EXPECT_TRUE(std::isnan(rare_severity(high, sc, run_with(Status::kInvalid, NAN, NAN))));
}

TEST(RareEvent, TheNormalCdfIsAccurateInBothTails) {
  EXPECT_EQ(standard_normal_cdf(0.0), 0.5);
  // Phi(-4.5) = 3.3976731247300535e-06, Phi(-8) = 6.220960574271785e-16
  EXPECT_NEAR(standard_normal_cdf(-4.5) / 3.3976731247300535e-06, 1.0, 1e-14);
  EXPECT_NEAR(standard_normal_cdf(-8.0) / 6.220960574271785e-16, 1.0, 1e-13);
  EXPECT_NEAR(standard_normal_cdf(1.0), 0.8413447460685429, 1e-16);
}

TEST(RareEvent, APointsNoiseSeedChangesWithAnyBitOfItsCoordinates) {
  const double z[3] = {0.5, -1.25, 2.0};
  double w[3] = {0.5, -1.25, 2.0};
  const std::uint64_t s = rare_point_seed(7, z, 3);
  EXPECT_EQ(rare_point_seed(7, w, 3), s);  // a pure function
  EXPECT_NE(rare_point_seed(8, z, 3), s);
  for (int j = 0; j < 3; ++j) {
    w[j] = std::nextafter(z[j], 10.0);
    EXPECT_NE(rare_point_seed(7, w, 3), s) << j;
    w[j] = z[j];
  }
}

}  // namespace
}  // namespace quadmc
