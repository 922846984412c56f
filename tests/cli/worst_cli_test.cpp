// quadmc worst (issue 39): on a case whose random-sampling failure rate is well below 1 %,
// CMA-ES finds a failure in at most a tenth of the simulations random sampling needs on
// average (1/p), over seeds; the printed replay command reproduces the worst case bit for
// bit; the file is the same for any thread count; bad input is exit 2 before any
// simulation.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <vector>
#include <string>

#include "io/h5.hpp"
#include "quadmc/sim/status.hpp"
#include "support/h5_digest.hpp"
#include "support/refusals.hpp"
#include "support/run_command.hpp"
#include "support/test_paths.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

// experiments/rare_failure.ini with the divergence limit at 1 m: rteel+sbs fails about
// 3 times in 1000.
std::string study_text() {
  return test::slurp(std::string(test::source_dir()) + "/experiments/rare_failure.ini");
}
const std::string kLimit = " --set fail.position_m=1.0";
const std::string kOne =
    kLimit + " --set study.variants=rteel+sbs --set study.reference=rteel+sbs";

TEST(WorstCli, FindsAFailureInATenthOfTheSimulationsRandomSamplingNeeds) {
  if (test::kSanitized) GTEST_SKIP() << "50 000 simulations: too slow under sanitizers";
  TempDir d;
  d.write("s.ini", study_text());
  ASSERT_EQ(run_command(exe() + " run s.ini -q --out crude.h5" + kOne, d.path).code, 0);
  h5::File cf = h5::File::open(d.file("crude.h5"), false);
  const double p = h5::read_doubles(cf.root().openGroup("variants/rteel+sbs/failures"),
                                    "failure_rate")
                       .at(0);
  ASSERT_GT(p, 0.0);
  ASSERT_LT(p, 0.01);  // the case the acceptance asks for: below 1 %
  double sum = 0.0;
  const int seeds = 10;
  for (int s = 1; s <= seeds; ++s) {
    const auto r = run_command(exe() + " worst s.ini --metric failure -q --seed " +
                                   std::to_string(s) + " --out w.h5 --force" + kOne,
                               d.path);
    ASSERT_EQ(r.code, 0) << r.err;
    h5::File f = h5::File::open(d.file("w.h5"), false);
    const H5::Group g = f.root().openGroup("worst/rteel+sbs");
    EXPECT_EQ(h5::get_attr_string(g, "stop"), "target") << "seed " << s;
    EXPECT_EQ(h5::get_attr_string(g, "status"), "diverged") << "seed " << s;
    sum += static_cast<double>(h5::get_attr_uint64(g, "found_at"));
  }
  const double mean = sum / seeds;
  EXPECT_LE(mean, 0.1 / p) << "CMA-ES needs " << mean << " simulations on average, random "
                           << "sampling 1/p = " << 1.0 / p;
}

TEST(WorstCli, TheReplayCommandReproducesTheWorstCaseBitForBit) {
  TempDir d;
  d.write("s.ini", study_text());
  const auto r = run_command(exe() + " worst s.ini --metric pos_rms --budget 40 -q --out w.h5" + kLimit,
                             d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  h5::File f = h5::File::open(d.file("w.h5"), false);
  for (const char* v : {"rteel+sbs", "teel+sbs"}) {
    const H5::Group g = f.root().openGroup(std::string("worst/") + v);
    const std::string replay = h5::get_attr_string(g, "replay");
    ASSERT_EQ(replay.rfind("quadmc simulate ", 0), 0u) << replay;
    EXPECT_TRUE(test::contains(r.out, "replay: " + replay)) << r.out;
    const auto s = run_command(exe() + replay.substr(6) + " -q", d.path);
    ASSERT_EQ(s.code, 0) << replay << "\n" << s.err;
    const std::string out = replay.substr(replay.rfind(' ') + 1);
    h5::File sf = h5::File::open(d.file(out), false);
    const std::string status = h5::get_attr_string(g, "status");
    const auto code = h5::read_uint8(sf.root(), "status");
    ASSERT_EQ(code.size(), 1u);
    EXPECT_EQ(status_name(static_cast<Status>(code[0])), status) << v;
    if (status == "ok") {
      const double pos_rms = h5::read_doubles(sf.root().openGroup("metrics"), "pos_rms").at(0);
      EXPECT_EQ(pos_rms, h5::get_attr_double(g, "metric_value")) << v;
      EXPECT_EQ(pos_rms, h5::get_attr_double(g, "objective_value")) << v;
    }
    // the history: E values (the budget, or fewer when a failure, the worst value of
    // any metric, ended the search), their running maximum ending at the worst
    const auto obj = h5::read_doubles(g, "objective");
    const auto best = h5::read_doubles(g, "best_so_far");
    const std::uint64_t e = h5::get_attr_uint64(g, "evaluations");
    EXPECT_TRUE(e == 40 || (status != "ok" && h5::get_attr_string(g, "stop") == "target"))
        << v << ": " << e << " evaluations, " << status;
    ASSERT_EQ(obj.size(), e);
    ASSERT_EQ(best.size(), e);
    EXPECT_EQ(best.back(), h5::get_attr_double(g, "objective_value"));
    std::vector<hsize_t> dims;
    (void)h5::read_doubles(g, "points", &dims);
    EXPECT_EQ(dims, (std::vector<hsize_t>{e, 7}));  // 3 + 3 amplitudes and the mass
  }
}

TEST(WorstCli, TheFileIsTheSameForAnyThreadCount) {
  TempDir d;
  d.write("s.ini", study_text());
  const std::string args = " worst s.ini --metric r33_min --budget 30 -q" + kLimit;
  ASSERT_EQ(run_command(exe() + args + " --threads 1 --out a.h5", d.path).code, 0);
  ASSERT_EQ(run_command(exe() + args + " --threads 2 --out b.h5", d.path).code, 0);
  EXPECT_EQ(test::dataset_digest(d.file("a.h5")), test::dataset_digest(d.file("b.h5")));
}

TEST(WorstCli, AnInterruptedSearchResumesBitForBit) {
  TempDir d;
  d.write("s.ini", study_text());
  const std::string args = " worst s.ini --metric r33_min --budget 40 -q" + kLimit;
  ASSERT_EQ(run_command(exe() + args + " --out full.h5", d.path).code, 0);
  const auto stop = run_command(exe() + args + " --out w.h5 --debug-stop-after 20", d.path);
  EXPECT_EQ(stop.code, 130) << stop.err;
  ASSERT_TRUE(std::filesystem::exists(d.file("w.h5.partial")));
  const auto resumed = run_command(exe() + args + " --out w.h5 --resume", d.path);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(test::dataset_digest(d.file("full.h5")), test::dataset_digest(d.file("w.h5")));
}

TEST(WorstCli, BadInputIsExitTwoBeforeAnySimulationAndLeavesNoFile) {
  TempDir d;
  d.write("s.ini", study_text());
  d.write("nosample.ini", "[study]\nname = x\nvariants = rteel+sbs\n");
  test::expect_refused_before_any_work("worst", {
      {"s.ini --metric pos_rmss", "'pos_rmss' is neither 'failure' nor a metric"},
      {"s.ini", "--metric M is required"},
      {"nosample.ini --metric failure", "quadmc worst needs a [sample] section"},
      {"s.ini --metric failure --budget 1", "--budget 1 must be in [2, 100000000]"},
      {"s.ini --metric failure --budget 10 --population 20", "--population 20 must be in"},
  }, d);
}

}  // namespace
}  // namespace quadmc
