// The study file: writer and reader agree on every record (rows, summaries, failures,
// comparisons, throughput), an incomplete file says so and resumes with the rows it
// holds, and a resume that does not fit the file is refused without touching it.

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "io/h5.hpp"
#include "quadmc/io/study_reader.hpp"
#include "quadmc/io/study_writer.hpp"
#include "quadmc/study/config.hpp"
#include "quadmc/study/statistics.hpp"
#include "support/h5_digest.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

constexpr std::uint64_t kN = 12;

StudyPlan plan_of(const std::string& seed = "3") {
  return make_plan(build_config({
      {"study.name", "io", "t"},
      {"study.samples", std::to_string(kN), "t"},
      {"study.seed", seed, "t"},
      {"study.variants", "rteel+sbs, teel+sbs", "t"},
      {"study.reference", "teel+sbs", "t"},
      {"scenario.duration_s", "1", "t"},
      {"sample.vehicle.mass", "scale_uniform(0.8, 1.2)", "t"},
  }));
}

// Synthetic results: variant 0 has pos_rms = 0.1 + 0.01 i (i < 9 ok, then diverged),
// variant 1 (the reference) 0.2 + 0.01 i, all ok; gains per axis.
StudyResults synthetic(const StudyPlan& plan) {
  StudyResults r;
  r.reset(plan.variants.size(), kN);
  for (std::size_t v = 0; v < 2; ++v) {
    for (std::uint64_t i = 0; i < kN; ++i) {
      const bool ok = v == 1 || i < 9;
      r.variants[v].status[i] =
          static_cast<std::uint8_t>(ok ? Status::kOk : Status::kDiverged);
      r.variants[v].messages[i] = ok ? "" : "diverged at " + std::to_string(i);
      double* m = r.variants[v].metrics.data() + i * kMetricSlots;
      m[metric_offset(Metric::kPosRms)] = (v ? 0.2 : 0.1) + 0.01 * i;
      m[metric_offset(Metric::kPosMax)] = 1.0 + i;
      for (int k = 0; k < 3; ++k) m[metric_offset(Metric::kGainFinal) + k] = 5.0 + k + i;
      m[metric_offset(Metric::kFailTime)] = ok ? NAN : 0.5;
    }
  }
  r.sim_steps = 1234;
  r.simulations = 2 * kN;
  r.simulated_s = 20.5;
  return r;
}

Provenance prov(const StudyPlan& plan) {
  return {"quadmc run io.ini", plan.config.resolved_ini()};
}

TEST(StudyFile, WriterAndReaderAgreeOnEveryRecord) {
  test::TempDir d;
  const StudyPlan plan = plan_of();
  const SampleGenerator gen(plan);
  const StudyResults r = synthetic(plan);
  {
    StudyWriter w = StudyWriter::create(d.file("s.h5"), plan, gen, prov(plan));
    w.write_block(r, 0, kN);
    w.finish(r, Throughput{2.0, 3.0, r.sim_steps, r.simulations, r.simulated_s}, true);
  }
  const StudyFileSummary s = read_study_summary(d.file("s.h5"));
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.name, "io");
  EXPECT_EQ(s.plant, "quadrotor");
  EXPECT_EQ(s.reference, "teel+sbs");
  EXPECT_EQ(s.variants, (std::vector<std::string>{"rteel+sbs", "teel+sbs"}));
  EXPECT_EQ(s.n_samples, kN);
  EXPECT_EQ(s.seed, 3u);
  EXPECT_EQ(s.sim_steps, 1234u);
  EXPECT_EQ(s.simulations, 2 * kN);
  EXPECT_EQ(s.wall_time_s, 2.0);
  EXPECT_EQ(s.cpu_time_s, 3.0);
  // Failures: 3 of 12 diverged for variant 0, with the Wilson interval.
  const FailureStats& f = s.v[0].failures[0];
  EXPECT_EQ(f.n_run, kN);
  EXPECT_EQ(f.counts[0], 9u);
  EXPECT_EQ(f.counts[1], 3u);
  EXPECT_DOUBLE_EQ(f.failure_rate, 0.25);
  const Interval wi = wilson_interval(3, kN);
  EXPECT_EQ(f.ci.lo, wi.lo);
  EXPECT_EQ(f.ci.hi, wi.hi);
  // Summary rows: over the successful samples only.
  std::vector<double> ok;
  for (std::uint64_t i = 0; i < 9; ++i) ok.push_back(0.1 + 0.01 * i);
  const Summary expect = summarize(ok);
  const Summary& got = s.v[0].summary.at({0, "pos_rms"});
  EXPECT_EQ(got.n, 9u);
  EXPECT_EQ(got.mean, expect.mean);
  EXPECT_EQ(got.p50, expect.p50);
  EXPECT_EQ(got.p95, expect.p95);
  EXPECT_EQ(got.mean_ci_hi, expect.mean_ci_hi);
  EXPECT_EQ(s.v[0].summary.at({0, "gain_final_z"}).max, 7.0 + 8);
  // The paired comparison on the 9 pairs where both are ok: d = -0.1 on every pair.
  const PairedComparison& c = s.v[0].comparison.at({0, "pos_rms"});
  EXPECT_EQ(c.n, 9u);
  EXPECT_NEAR(c.median_diff, -0.1, 1e-15);
  EXPECT_EQ(c.win_rate, 1.0);
  EXPECT_TRUE(s.v[1].comparison.empty());  // the reference has none
  // The headline over all 12 pairs, the 3 failures ranked worst: it equals
  // compare_worst_rank of the encoded values.
  std::vector<double> a_all, r_all;
  for (std::uint64_t i = 0; i < kN; ++i) {
    a_all.push_back(i < 9 ? 0.1 + 0.01 * i : INFINITY);
    r_all.push_back(0.2 + 0.01 * i);
  }
  const WorstRankComparison wr = compare_worst_rank(a_all, r_all);
  const WorstRankComparison& w = s.v[0].comparison_all.at({0, "pos_rms"});
  EXPECT_EQ(w.n, kN);
  EXPECT_EQ(w.shift, wr.shift);
  EXPECT_EQ(w.ci_lo, wr.ci_lo);
  EXPECT_EQ(w.ci_hi, wr.ci_hi);
  EXPECT_EQ(w.wilcoxon_p, wr.wilcoxon_p);
  EXPECT_EQ(w.win_rate, 0.75);
  ASSERT_EQ(s.v[0].failure_comparison.size(), 1u);
  EXPECT_EQ(s.v[0].failure_comparison[0].variant_only, 3u);
  EXPECT_EQ(s.v[0].failure_comparison[0].diff, 0.25);
  EXPECT_TRUE(s.v[1].failure_comparison.empty());
  // Rows read back bit for bit; the failure list names the failed samples.
  h5::File file = h5::File::open(d.file("s.h5"), false);
  const H5::Group vg = file.root().openGroup("variants/rteel+sbs");
  EXPECT_EQ(h5::read_uint8(vg, "status"), r.variants[0].status);
  EXPECT_EQ(h5::read_strings(vg, "messages"), r.variants[0].messages);
  const auto rms = h5::read_doubles(vg.openGroup("metrics"), "pos_rms");
  for (std::uint64_t i = 0; i < kN; ++i)
    EXPECT_EQ(rms[i], r.variants[0].metrics[i * kMetricSlots]);
  EXPECT_EQ(h5::read_uint64(vg.openGroup("failures"), "sample"),
            (std::vector<std::uint64_t>{9, 10, 11}));
  EXPECT_EQ(h5::read_strings(vg.openGroup("failures"), "message")[1], "diverged at 10");
}

// Threads of this process ("Threads:" of /proc/self/status), -1 if unreadable.
int process_threads() {
  std::ifstream f("/proc/self/status");
  std::string key;
  while (f >> key) {
    if (key == "Threads:") {
      int n = -1;
      f >> n;
      return n;
    }
  }
  return -1;
}

// `quadmc run --threads 1` means one thread: told 1, the writer's parallel parts (the
// samples in create, the comparisons in finish) start no OpenMP thread beside the
// caller's (a second one would spin after its region, its CPU counted as the run's), and
// they write the datasets OpenMP's default count writes.
TEST(StudyFile, OneThreadWritesWithOneThreadTheDatasetsOfTheDefaultCount) {
  omp_set_dynamic(0);  // teams of the size asked for, whatever the machine's load
  if (omp_get_max_threads() < 2) GTEST_SKIP() << "OpenMP runs one thread here";
  const int before = process_threads();
  if (before != 1) GTEST_SKIP() << "threads already run in this process: run alone";
  test::TempDir d;
  const StudyPlan plan = plan_of();
  const SampleGenerator gen(plan);
  const StudyResults r = synthetic(plan);
  auto write = [&](const std::string& path, int threads) {
    StudyWriter w = StudyWriter::create(path, plan, gen, prov(plan), Shard{}, threads);
    w.write_block(r, 0, kN);
    w.finish(r, Throughput{}, true);
  };
  write(d.file("one.h5"), 1);
  EXPECT_EQ(process_threads(), 1);
  write(d.file("default.h5"), 0);
  EXPECT_GT(process_threads(), 1);  // OpenMP's pool stays: the check above can fail
  const auto one = test::dataset_digest(d.file("one.h5"));
  auto has = [&](const std::string& part) {
    for (const auto& [k, v] : one)
      if (k.find(part) != std::string::npos && !v.empty()) return true;
    return false;
  };
  EXPECT_TRUE(has("comparison/rteel+sbs/pos_rms"));  // what the parallel parts wrote
  EXPECT_TRUE(has("samples/vehicle.mass"));
  EXPECT_EQ(test::differing(one, test::dataset_digest(d.file("default.h5"))),
            std::vector<std::string>{});
}

TEST(StudyFile, IncompleteFileResumesWithItsRowsAndAddsThroughput) {
  test::TempDir d;
  const StudyPlan plan = plan_of();
  const SampleGenerator gen(plan);
  StudyResults r = synthetic(plan);
  StudyResults half = r;
  for (auto& v : half.variants)
    for (std::uint64_t i = 6; i < kN; ++i)
      v.status[i] = static_cast<std::uint8_t>(Status::kNotRun);
  {
    StudyWriter w = StudyWriter::create(d.file("s.h5"), plan, gen, prov(plan));
    w.write_block(half, 0, 6);
    w.finish(half, Throughput{1.0, 1.5, 100, 12, 6.0}, false);
  }
  EXPECT_FALSE(read_study_summary(d.file("s.h5")).complete);
  StudyResults loaded;
  StudyWriter w = StudyWriter::resume(d.file("s.h5"), plan, loaded);
  for (std::size_t v = 0; v < 2; ++v) {
    for (std::uint64_t i = 0; i < kN; ++i) {
      EXPECT_EQ(loaded.variants[v].status[i], half.variants[v].status[i]) << v << i;
      if (i < 6) {
        EXPECT_EQ(std::memcmp(loaded.variants[v].metrics.data() + i * kMetricSlots,
                              r.variants[v].metrics.data() + i * kMetricSlots,
                              kMetricSlots * sizeof(double)),
                  0);
        EXPECT_EQ(loaded.variants[v].messages[i], r.variants[v].messages[i]);
      }
    }
  }
  w.write_block(r, 6, kN);
  w.finish(r, Throughput{1.0, 2.5, 200, 12, 6.0}, true);
  const StudyFileSummary s = read_study_summary(d.file("s.h5"));
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.wall_time_s, 2.0);  // the invocations add up
  EXPECT_EQ(s.cpu_time_s, 4.0);
  EXPECT_EQ(s.sim_steps, 300u);
  EXPECT_EQ(s.simulations, 24u);
  EXPECT_EQ(s.v[0].failures[0].counts[1], 3u);
}

TEST(StudyFile, ResumeOfAnotherConfigOrShardIsRefusedUntouched) {
  test::TempDir d;
  const StudyPlan plan = plan_of();
  const SampleGenerator gen(plan);
  const StudyResults r = synthetic(plan);
  {
    StudyWriter w = StudyWriter::create(d.file("s.h5"), plan, gen, prov(plan));
    w.write_block(r, 0, kN);
    w.finish(r, Throughput{}, false);
  }
  const std::string before = test::slurp(d.file("s.h5"));
  StudyResults loaded;
  try {
    StudyWriter::resume(d.file("s.h5"), plan_of("4"), loaded);
    FAIL() << "a different seed was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'seed = 3' vs 'seed = 4'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(StudyWriter::resume(d.file("s.h5"), plan, loaded, make_shard(1, 2, kN)),
               ConfigError);
  EXPECT_EQ(test::slurp(d.file("s.h5")), before);
}

// A file written before the headline fields existed: /comparison records of six
// members and no /failure_comparison. The reader keeps the survivors-only fields and
// leaves the headline empty (summarize prints '-').
TEST(StudyFile, FailureCountsOfFilesBeforeOscillatingRead) {
  // Files written before status oscillating have 8 counts per point (ok ... invalid,
  // not_run); the reader maps them onto today's 9 (oscillating 0, not_run last).
  test::TempDir d;
  const StudyPlan plan = plan_of();
  const SampleGenerator gen(plan);
  StudyResults r = synthetic(plan);
  r.variants[0].status[9] = static_cast<std::uint8_t>(Status::kOscillating);
  {
    StudyWriter w = StudyWriter::create(d.file("s.h5"), plan, gen, prov(plan));
    w.write_block(r, 0, kN);
    w.finish(r, Throughput{2.0, 3.0, r.sim_steps, r.simulations, r.simulated_s}, true);
  }
  const FailureStats now = read_study_summary(d.file("s.h5")).v[0].failures[0];
  constexpr std::size_t kOsc = status_index(Status::kOscillating);
  constexpr std::size_t kNot = status_index(Status::kNotRun);
  ASSERT_EQ(kNot, kStatusCount - 1);
  EXPECT_EQ(now.counts[kOsc], 1u);
  EXPECT_EQ(now.counts[kNot], 0u);
  EXPECT_EQ(now.counts[1], 2u);  // diverged: 10, 11
  EXPECT_EQ(now.n_invalid(), 0u);
  EXPECT_EQ(now.n_failed(), 3u);  // oscillating counts as failed
  {
    h5::File file = h5::File::open(d.file("s.h5"), true);
    H5::Group fg = file.root().openGroup("variants/rteel+sbs/failures");
    std::vector<std::uint64_t> old;
    for (std::size_t k = 0; k < kStatusCount; ++k)
      if (k != kOsc) old.push_back(k == 1 ? 5 : k == kNot ? 3 : now.counts[k]);
    fg.unlink("counts");
    const hsize_t dims[2] = {1, old.size()};
    fg.createDataSet("counts", H5::PredType::NATIVE_UINT64, H5::DataSpace(2, dims))
        .write(old.data(), H5::PredType::NATIVE_UINT64);
  }
  const FailureStats was = read_study_summary(d.file("s.h5")).v[0].failures[0];
  EXPECT_EQ(was.counts[1], 5u);
  EXPECT_EQ(was.counts[kOsc], 0u);
  EXPECT_EQ(was.counts[kNot], 3u);
  EXPECT_EQ(was.counts[0], now.counts[0]);
}

TEST(StudyFile, ComparisonsOfOlderFilesReadWithoutTheHeadline) {
  test::TempDir d;
  const StudyPlan plan = plan_of();
  const SampleGenerator gen(plan);
  const StudyResults r = synthetic(plan);
  {
    StudyWriter w = StudyWriter::create(d.file("s.h5"), plan, gen, prov(plan));
    w.write_block(r, 0, kN);
    w.finish(r, Throughput{2.0, 3.0, r.sim_steps, r.simulations, r.simulated_s}, true);
  }
  const PairedComparison before =
      read_study_summary(d.file("s.h5")).v[0].comparison.at({0, "pos_rms"});
  {
    h5::File file = h5::File::open(d.file("s.h5"), true);
    H5::Group cg = file.root().openGroup("comparison/rteel+sbs");
    struct Old {
      std::uint64_t n;
      double median_diff, ci_lo, ci_hi, win_rate, wilcoxon_p;
    } old{before.n,     before.median_diff, before.ci_lo,
          before.ci_hi, before.win_rate,    before.wilcoxon_p};
    H5::CompType t(sizeof(Old));
    t.insertMember("n", HOFFSET(Old, n), H5::PredType::NATIVE_UINT64);
    t.insertMember("median_diff", HOFFSET(Old, median_diff), H5::PredType::NATIVE_DOUBLE);
    t.insertMember("ci_lo", HOFFSET(Old, ci_lo), H5::PredType::NATIVE_DOUBLE);
    t.insertMember("ci_hi", HOFFSET(Old, ci_hi), H5::PredType::NATIVE_DOUBLE);
    t.insertMember("win_rate", HOFFSET(Old, win_rate), H5::PredType::NATIVE_DOUBLE);
    t.insertMember("wilcoxon_p", HOFFSET(Old, wilcoxon_p), H5::PredType::NATIVE_DOUBLE);
    cg.unlink("pos_rms");
    cg.createDataSet("pos_rms", t, H5::DataSpace(H5S_SCALAR)).write(&old, t);
    file.root().unlink("failure_comparison");
  }
  const StudyFileSummary s = read_study_summary(d.file("s.h5"));
  const PairedComparison& c = s.v[0].comparison.at({0, "pos_rms"});
  EXPECT_EQ(c.n, before.n);
  EXPECT_EQ(c.median_diff, before.median_diff);
  EXPECT_EQ(c.wilcoxon_p, before.wilcoxon_p);
  EXPECT_EQ(s.v[0].comparison_all.count({0, "pos_rms"}), 0u);
  EXPECT_EQ(s.v[0].comparison_all.count({0, "pos_max"}), 1u);  // not rewritten
  EXPECT_TRUE(s.v[0].failure_comparison.empty());
  const auto out = test::run_command(test::exe() + " summarize s.h5", d.path);
  EXPECT_EQ(out.code, 0) << out.err;
  EXPECT_EQ(out.out.find("failure-rate difference"), std::string::npos) << out.out;
}

}  // namespace
}  // namespace quadmc
