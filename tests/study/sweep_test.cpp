// Sweeps: value lists, grid and zip expansion, and paired points.

#include "quadmc/study/sweep.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "quadmc/study/runner.hpp"

namespace quadmc {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Sweep, ListsLinspaceAndLogspaceHitTheirEndpoints) {
  EXPECT_EQ(parse_sweep_values("k", "0, 0.5, 1"), (std::vector<double>{0, 0.5, 1}));
  const auto lin = parse_sweep_values("k", "linspace(0, 2, 5)");
  EXPECT_EQ(lin, (std::vector<double>{0, 0.5, 1, 1.5, 2}));
  const auto lg = parse_sweep_values("k", "logspace(0.25, 4, 3)");
  ASSERT_EQ(lg.size(), 3u);
  EXPECT_DOUBLE_EQ(lg[0], 0.25);
  EXPECT_NEAR(lg[1], 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(lg[2], 4.0);
  const auto l11 = parse_sweep_values("k", "linspace(0.1, 0.7, 11)");
  EXPECT_DOUBLE_EQ(l11.front(), 0.1);
  EXPECT_DOUBLE_EQ(l11.back(), 0.7);  // exact endpoint, no rounding drift
}

TEST(Sweep, MalformedListsAreRefusedNamingTheKey) {
  for (const char* bad :
       {"", "1,,2", "linspace(0, 1)", "linspace(0, 1, 1)", "logspace(0, 1, 3)",
        "linspace(0, 1, 2.5)", "abc", "linspace(0, 1, 3", "1; 2"}) {
    const std::string msg =
        error_of([&] { parse_sweep_values("sweep.vehicle.mass", bad); });
    EXPECT_NE(msg.find("sweep.vehicle.mass"), std::string::npos) << bad << ": " << msg;
  }
}

Config cfg(std::vector<ConfigEntry> extra) {
  std::vector<ConfigEntry> e = {{"study.variants", "rteel+bs, teel+bs", "t"},
                                {"study.samples", "6", "t"},
                                {"scenario.duration_s", "2", "t"}};
  e.insert(e.end(), extra.begin(), extra.end());
  return build_config(e);
}

TEST(Sweep, GridIsCartesianProductWithFirstKeySlowest) {
  const SweepPlan sp = make_sweep(cfg({{"sweep.disturbance.force.amplitude", "0, 1", "t"},
                                       {"sweep.vehicle.mass", "0.5, 0.6, 0.7", "t"}}));
  ASSERT_EQ(sp.size(), 6u);
  EXPECT_EQ(sp.points[0], (std::vector<double>{0, 0.5}));
  EXPECT_EQ(sp.points[1], (std::vector<double>{0, 0.6}));
  EXPECT_EQ(sp.points[3], (std::vector<double>{1, 0.5}));
  EXPECT_EQ(sp.points[5], (std::vector<double>{1, 0.7}));
}

TEST(Sweep, ZipPairsElementsAndNeedsEqualLengths) {
  const SweepPlan sp =
      make_sweep(cfg({{"sweep.mode", "zip", "t"},
                      {"sweep.disturbance.force.amplitude", "0, 1, 2", "t"},
                      {"sweep.disturbance.torque.amplitude", "linspace(0, 4, 3)", "t"}}));
  ASSERT_EQ(sp.size(), 3u);
  EXPECT_EQ(sp.points[2], (std::vector<double>{2, 4}));
  const std::string msg = error_of([] {
    make_sweep(cfg({{"sweep.mode", "zip", "t"},
                    {"sweep.disturbance.force.amplitude", "0, 1, 2", "t"},
                    {"sweep.disturbance.torque.amplitude", "0, 1", "t"}}));
  });
  EXPECT_NE(msg.find("equally long"), std::string::npos) << msg;
  EXPECT_NE(error_of([] {
              cfg({{"sweep.mode", "diagonal", "t"}});
            }).find("diagonal"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              make_sweep(cfg({{"sweep.vehicle.colour", "1, 2", "t"}}));
            }).find("vehicle.colour"),
            std::string::npos);
}

TEST(Sweep, ScaleDistributionMultipliesTheSweptValueOthersAreRefused) {
  const StudyPlan plan =
      make_plan(cfg({{"sweep.vehicle.mass", "0.5, 1.0", "t"},
                     {"sample.vehicle.mass", "scale_uniform(0.9, 1.1)", "t"}}));
  const SampleGenerator gen(plan);
  for (std::uint64_t i = 0; i < plan.n_samples; ++i) {
    const double m0 = gen.scenario(i, 0).vehicle.mass_kg,
                 m1 = gen.scenario(i, 1).vehicle.mass_kg;
    EXPECT_NEAR(m1, 2.0 * m0, 1e-12);  // same draw, scaled by the point's value
    EXPECT_GE(m0, 0.45);
    EXPECT_LE(m0, 0.55);
  }
  const std::string msg = error_of([] {
    make_plan(cfg({{"sweep.vehicle.mass", "0.5, 1.0", "t"},
                   {"sample.vehicle.mass", "uniform(0.4, 0.6)", "t"}}));
  });
  EXPECT_NE(msg.find("scale_"), std::string::npos) << msg;
}

TEST(Sweep, PointsArePairedOnTheSameSamplesAndEqualSeparateRuns) {
  // The sweep result at a point equals a plain study with the parameter fixed there.
  const std::vector<ConfigEntry> sample = {
      {"sample.disturbance.torque.amplitude", "uniform(0, 1)", "t"},
      {"sample.vehicle.inertia_xx", "scale_uniform(0.7, 1.3)", "t"}};
  std::vector<ConfigEntry> sw = sample;
  sw.push_back({"sweep.disturbance.force.amplitude", "0, 1.5", "t"});
  const StudyPlan plan = make_plan(cfg(sw));
  const SampleGenerator gen(plan);
  StudyResults r;
  r.reset(plan.variants.size(), plan.n_points() * plan.n_samples);
  RunnerOptions opt;
  opt.threads = 2;
  ASSERT_TRUE(run_study(plan, gen, r, opt));
  for (std::uint64_t p = 0; p < 2; ++p) {
    std::vector<ConfigEntry> fixed = sample;
    fixed.push_back({"disturbance.force.amplitude", p == 0 ? "0" : "1.5", "t"});
    const StudyPlan single = make_plan(cfg(fixed));
    const SampleGenerator g1(single);
    StudyResults r1;
    r1.reset(single.variants.size(), single.n_samples);
    ASSERT_TRUE(run_study(single, g1, r1, opt));
    for (std::size_t v = 0; v < 2; ++v) {
      const auto& a = r.variants[v];
      const auto& b = r1.variants[v];
      for (std::uint64_t i = 0; i < plan.n_samples; ++i) {
        EXPECT_EQ(a.status[p * plan.n_samples + i], b.status[i]);
        EXPECT_EQ(std::memcmp(a.row(p * plan.n_samples + i), b.row(i),
                              kMetricSlots * sizeof(double)),
                  0)
            << "point " << p << " sample " << i;
      }
    }
  }
}

}  // namespace
}  // namespace quadmc
