// Regression tests of defects found in review: aliases of the translational gains in
// sampling and sweeps, ignored explicit values, invalid sweep points.

#include <gtest/gtest.h>

#include "quadmc/study/runner.hpp"

namespace quadmc {
namespace {

Config cfg(std::vector<ConfigEntry> extra) {
  std::vector<ConfigEntry> e = {{"study.variants", "rteel+bs", "t"},
                                {"study.samples", "3", "t"},
                                {"scenario.duration_s", "1", "t"}};
  e.insert(e.end(), extra.begin(), extra.end());
  return build_config(e);
}

std::string error_of(const std::vector<ConfigEntry>& extra) {
  try {
    make_plan(cfg(extra));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ReviewRegression, ScaleOnSharedGainKeepsAxesOrIsRefused) {
  // Equal axes: scale_fixed(1) on the shared key changes nothing.
  const StudyPlan ok =
      make_plan(cfg({{"sample.gains.translational.K", "scale_fixed(1)", "t"}}));
  const Scenario s = SampleGenerator(ok).scenario(0);
  EXPECT_DOUBLE_EQ(s.translational.axis[2].k[2], 1.5);
  // Per-axis override: one shared nominal does not exist, so it is refused.
  const std::string msg =
      error_of({{"gains.translational.K_z", "0.5, 0.3, 3", "t"},
                {"sample.gains.translational.K", "scale_fixed(1)", "t"}});
  EXPECT_NE(msg.find("per-axis"), std::string::npos) << msg;
}

TEST(ReviewRegression, SharedAndPerAxisGainsOverlap) {
  EXPECT_NE(error_of({{"sample.gains.translational.K", "uniform(1, 2)", "t"},
                      {"sample.gains.translational.K_z", "fixed(0.01)", "t"}})
                .find("also sampled"),
            std::string::npos);
  EXPECT_NE(error_of({{"sweep.gains.translational.M_x", "1.3, 6", "t"},
                      {"sample.gains.translational.M", "uniform(2.5, 3)", "t"}})
                .find("is swept"),
            std::string::npos);
  // A scale_* distribution on K_z multiplies the value the K sweep writes.
  const StudyPlan plan = make_plan(
      cfg({{"sweep.gains.translational.K", "1, 2", "t"},
           {"sample.gains.translational.K_z", "scale_uniform(0.9, 1.1)", "t"}}));
  ASSERT_TRUE(sweep_touches(plan.sweep.axes[0], plan.params[0]));
  const SampleGenerator g(plan);
  EXPECT_NEAR(g.scenario(0, 1).translational.axis[2].k[0],
              2.0 * g.scenario(0, 0).translational.axis[2].k[0], 1e-12);
  EXPECT_NEAR(g.values(0, 1)[0], 2.0 * g.values(0, 0)[0], 1e-12);  // what /samples stores
}

TEST(ReviewRegression, ExplicitValueReplacedBySampleIsWarned) {
  const StudyPlan plan =
      make_plan(cfg({{"disturbance.force.amplitude", "8", "--set"},
                     {"sample.disturbance.force.amplitude", "uniform(0, 2)", "t"}}));
  ASSERT_FALSE(plan.warnings.empty());
  EXPECT_NE(plan.warnings[0].find("has no effect"), std::string::npos)
      << plan.warnings[0];
  const StudyPlan scaled =
      make_plan(cfg({{"vehicle.mass", "0.8", "t"},
                     {"sample.vehicle.mass", "scale_uniform(0.9, 1.1)", "t"}}));
  EXPECT_TRUE(scaled.warnings.empty());
}

TEST(ReviewRegression, InvalidSweepPointIsAConfigError) {
  const std::string msg = error_of({{"sweep.vehicle.mass", "-1, 0.65", "t"}});
  EXPECT_NE(msg.find("sweep point 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("vehicle.mass"), std::string::npos) << msg;
}

}  // namespace
}  // namespace quadmc
