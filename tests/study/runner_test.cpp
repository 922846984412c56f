// The study runner: paired execution, determinism across thread counts, failure
// accounting, resumption.

#include "quadmc/study/runner.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "quadmc/study/study_summary.hpp"

namespace quadmc {
namespace {

Config study_config(long samples, const std::string& force_amplitude = "uniform(0, 2)") {
  std::vector<ConfigEntry> e = {
      {"study.samples", std::to_string(samples), "t"},
      {"study.seed", "42", "t"},
      {"study.sampler", "random", "t"},
      {"study.variants", "rteel+asbs2, teel+sbs", "t"},
      {"scenario.duration_s", "3", "t"},
      {"sample.vehicle.mass", "scale_uniform(0.8, 1.2)", "t"},
      {"sample.vehicle.inertia_xx", "scale_uniform(0.5, 1.5)", "t"},
      {"sample.disturbance.force.amplitude", force_amplitude, "t"},
      {"sample.disturbance.torque.amplitude", "uniform(0, 2)", "t"},
      {"sample.disturbance.force.frequency", "loguniform(0.1, 10)", "t"},
  };
  return build_config(e);
}

StudyResults run(const StudyPlan& plan, int threads, std::uint64_t stop_after = 0,
                 StudyResults* start = nullptr) {
  const SampleGenerator gen(plan);
  StudyResults r;
  if (start) {
    r = *start;
  } else {
    r.reset(plan.variants.size(), plan.n_samples);
  }
  RunnerOptions opt;
  opt.threads = threads;
  opt.block_samples = 8;
  opt.stop_after = stop_after;
  run_study(plan, gen, r, opt);
  return r;
}

bool bit_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(Runner, PlanExpandsListKeysIntoElementDimensions) {
  const StudyPlan plan = make_plan(study_config(4));
  // mass, inertia_xx, 3 force amplitudes, 3 torque amplitudes, 3 frequencies.
  ASSERT_EQ(plan.params.size(), 11u);
  EXPECT_EQ(plan.params[0].name, "vehicle.mass");
  EXPECT_EQ(plan.params[2].name, "disturbance.force.amplitude_x");
  EXPECT_EQ(plan.params[4].name, "disturbance.force.amplitude_z");
  EXPECT_EQ(plan.variants.size(), 2u);
}

TEST(Runner, SampleValuesArePureFunctionsAndScaleTheNominal) {
  const StudyPlan plan = make_plan(study_config(50));
  const SampleGenerator a(plan), b(plan);
  for (std::uint64_t i : {0u, 7u, 49u}) {
    EXPECT_EQ(a.values(i), b.values(i));
    const Scenario sc = a.scenario(i);
    EXPECT_GE(sc.vehicle.mass_kg, 0.8 * 0.65);
    EXPECT_LE(sc.vehicle.mass_kg, 1.2 * 0.65);
    EXPECT_DOUBLE_EQ(sc.nominal.mass_kg, 0.65);  // the controller's model is not sampled
  }
}

TEST(Runner, OneAndTwoThreadsGiveBitIdenticalResults) {
  const StudyPlan plan = make_plan(study_config(24));
  const StudyResults r1 = run(plan, 1), r2 = run(plan, 2);
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    EXPECT_EQ(r1.variants[v].status, r2.variants[v].status);
    EXPECT_TRUE(bit_equal(r1.variants[v].metrics, r2.variants[v].metrics));
    for (auto s : r1.variants[v].status)
      EXPECT_NE(s, static_cast<std::uint8_t>(Status::kNotRun));
  }
  EXPECT_EQ(r1.sim_steps, r2.sim_steps);
}

TEST(Runner, VariantsArePairedOnTheSameSampledCase) {
  // Same sample -> same plant: both variants see the same mass, so their thrust_mean
  // (~ m g in a hover) agrees closely although their control laws differ.
  const StudyPlan plan = make_plan(study_config(6, "fixed(0)"));
  const StudyResults r = run(plan, 2);
  for (std::uint64_t i = 0; i < plan.n_samples; ++i) {
    const double a = r.variants[0].row(i)[metric_offset(Metric::kThrustMean)];
    const double b = r.variants[1].row(i)[metric_offset(Metric::kThrustMean)];
    EXPECT_NEAR(a, b, 0.05 * a) << i;
  }
}

TEST(Runner, StopAndResumeEqualsUninterruptedRun) {
  const StudyPlan plan = make_plan(study_config(20));
  const StudyResults full = run(plan, 2);
  StudyResults part = run(plan, 2, /*stop_after=*/13);
  std::uint64_t not_run = 0;
  for (const auto& v : part.variants)
    for (auto s : v.status) not_run += s == static_cast<std::uint8_t>(Status::kNotRun);
  EXPECT_GT(not_run, 0u);
  const StudyResults resumed = run(plan, 1, 0, &part);
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    EXPECT_EQ(full.variants[v].status, resumed.variants[v].status);
    EXPECT_TRUE(bit_equal(full.variants[v].metrics, resumed.variants[v].metrics));
  }
}

TEST(Runner, FailuresAreCountedAndKeptOutOfSummaries) {
  // A huge force disturbance on some samples makes the vehicle diverge.
  const StudyPlan plan = make_plan(study_config(30, "uniform(0, 40)"));
  const StudyResults r = run(plan, 2);
  const VariantResults& v = r.variants[1];
  const FailureStats f = failure_stats(v.status.data(), plan.n_samples);
  ASSERT_GT(f.counts[0], 1u);
  ASSERT_GT(f.n_run - f.counts[0], 0u) << "expected some failures";
  EXPECT_EQ(f.n_run, plan.n_samples);
  EXPECT_GE(f.ci.lo, 0.0);
  EXPECT_LE(f.ci.lo, f.failure_rate);
  EXPECT_GE(f.ci.hi, f.failure_rate);
  std::vector<std::string> omitted;
  const auto rows = summary_rows(PlantKind::kQuadrotor, v.status.data(), v.metrics.data(),
                                 plan.n_samples, &omitted);
  ASSERT_FALSE(rows.empty());
  for (const auto& row : rows) {
    EXPECT_LE(row.s.n, f.counts[0]) << row.metric;
    for (double x : {row.s.mean, row.s.std, row.s.min, row.s.p05, row.s.p50, row.s.p95,
                     row.s.max, row.s.mean_ci_lo, row.s.mean_ci_hi})
      EXPECT_TRUE(std::isfinite(x)) << row.metric;
    if (row.metric == "pos_rms") {
      EXPECT_EQ(row.s.n, f.counts[0]);
    }
  }
  // The failed samples' pos_max exceeds the failure threshold; none of them is in the
  // row.
  double worst_ok = 0.0;
  for (std::uint64_t i = 0; i < plan.n_samples; ++i)
    if (v.status[i] == 0)
      worst_ok = std::max(worst_ok, v.row(i)[metric_offset(Metric::kPosMax)]);
  for (const auto& row : rows)
    if (row.metric == "pos_max") {
      EXPECT_DOUBLE_EQ(row.s.max, worst_ok);
    }
}

TEST(Runner, PlanRefusesBadStudies) {
  auto fails = [](std::vector<ConfigEntry> e, const std::string& needle) {
    try {
      make_plan(build_config(e));
    } catch (const ConfigError& err) {
      EXPECT_NE(std::string(err.what()).find(needle), std::string::npos) << err.what();
      return;
    }
    ADD_FAILURE() << "no error for " << needle;
  };
  fails({{"study.variants", "rteel+zz", "t"}}, "rteel+zz");
  fails({{"study.variants", "teel+bs", "t"}, {"study.reference", "rteel+bs", "t"}},
        "study.reference");
  fails(
      {{"study.variants", "teel+bs", "t"}, {"sample.vehicle.mass", "uniform(2,1)", "t"}},
      "sample.vehicle.mass");
  fails({{"study.variants", "teel+bs", "t"},
         {"sample.disturbance.force.amplitude", "uniform(0,1)", "t"},
         {"sample.disturbance.force.amplitude_x", "uniform(0,1)", "t"}},
        "also sampled");
  fails({}, "study.variants");
}

}  // namespace
}  // namespace quadmc
