// quadmc rare (issue 39): subset simulation on a real quadrotor case agrees with 50 000
// crude Monte Carlo samples, the same file for any thread count, and clear errors (exit 2,
// no file, no simulation) on bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "io/h5.hpp"
#include "support/h5_digest.hpp"
#include "support/refusals.hpp"
#include "support/run_command.hpp"
#include "support/test_paths.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

// experiments/rare_failure.ini (the claims rare.* and docs/howto/rare-events.md): rteel+sbs
// fails about once in 85 runs.
std::string study_text() {
  return test::slurp(std::string(test::source_dir()) + "/experiments/rare_failure.ini");
}

double attr(const std::string& file, const std::string& group, const std::string& name) {
  h5::File f = h5::File::open(file, false);
  return h5::get_attr_double(f.root().openGroup(group), name);
}

TEST(RareCli, SubsetSimulationAgreesWithFiftyThousandCrudeSamples) {
  if (test::kSanitized) GTEST_SKIP() << "50 000 simulations: too slow under sanitizers";
  TempDir d;
  d.write("s.ini", study_text());
  const std::string one = " --set study.variants=rteel+sbs --set study.reference=rteel+sbs";
  const auto crude = run_command(exe() + " run s.ini --samples 50000 -q --out crude.h5" + one,
                                 d.path);
  ASSERT_EQ(crude.code, 0) << crude.err;
  h5::File cf = h5::File::open(d.file("crude.h5"), false);
  const H5::Group fg = cf.root().openGroup("variants/rteel+sbs/failures");
  const double rate = h5::read_doubles(fg, "failure_rate").at(0);
  const double rate_lo = h5::read_doubles(fg, "failure_ci_lo").at(0);
  const double rate_hi = h5::read_doubles(fg, "failure_ci_hi").at(0);
  ASSERT_GT(rate, 0.005);  // the case is what the test says: P near 1e-2
  ASSERT_LT(rate, 0.02);
  const auto rare = run_command(
      exe() + " rare s.ini --event failure --samples-per-level 500 -q --out r.h5" + one,
      d.path);
  ASSERT_EQ(rare.code, 0) << rare.err;
  const std::string g = "rare/rteel+sbs";
  const double p = attr(d.file("r.h5"), g, "probability");
  const double lo = attr(d.file("r.h5"), g, "ci_lo"), hi = attr(d.file("r.h5"), g, "ci_hi");
  EXPECT_LT(lo, rate_hi) << "subset simulation " << p << " [" << lo << ", " << hi
                         << "], crude " << rate;
  EXPECT_GT(hi, rate_lo) << "subset simulation " << p << " [" << lo << ", " << hi
                         << "], crude " << rate;
  EXPECT_LT(lo, rate);  // here the crude estimate is inside the subset interval
  EXPECT_GT(hi, rate);
  // with far fewer simulations than the crude estimate
  EXPECT_LE(attr(d.file("r.h5"), g, "evaluations"), 2000.0);
}

TEST(RareCli, TheFileIsTheSameForAnyThreadCountAndHoldsEveryVariantsLevels) {
  TempDir d;
  d.write("s.ini", study_text());
  const std::string args = " rare s.ini --event 'pos_rms > 0.3' --samples-per-level 50 -q";
  const auto a = run_command(exe() + args + " --threads 1 --out a.h5", d.path);
  ASSERT_EQ(a.code, 0) << a.err;
  const auto b = run_command(exe() + args + " --threads 2 --out b.h5", d.path);
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(test::dataset_digest(d.file("a.h5")), test::dataset_digest(d.file("b.h5")));
  for (const char* v : {"rteel+sbs", "teel+sbs"}) {
    const std::string g = std::string("rare/") + v;
    EXPECT_EQ(attr(d.file("a.h5"), g, "probability"), attr(d.file("b.h5"), g, "probability"));
    h5::File f = h5::File::open(d.file("a.h5"), false);
    const H5::Group lv = f.root().openGroup(g + "/levels");
    const auto th = h5::read_doubles(lv, "threshold");
    const auto cp = h5::read_doubles(lv, "conditional_probability");
    ASSERT_FALSE(th.empty());
    EXPECT_EQ(th.back(), std::nextafter(0.3, 1.0));  // the event's threshold (strict >)
    // P is the product of the levels' conditional probabilities
    double prod = 1.0;
    for (double c : cp) prod *= c;
    EXPECT_DOUBLE_EQ(attr(d.file("a.h5"), g, "probability"), prod);
  }
  EXPECT_EQ(attr(d.file("a.h5"), "rare/rteel+sbs", "ratio_to_reference"), 1.0);
  EXPECT_TRUE(test::contains(a.out, "P(pos_rms > 0.3) by subset simulation")) << a.out;
  // summarize prints the same table from the file
  const auto s = run_command(exe() + " summarize a.h5", d.path);
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(s.out, "rare-event estimate of study rare_failure\n" + a.out.substr(0, a.out.find("-> ")));
  EXPECT_EQ(run_command(exe() + " summarize a.h5 --csv", d.path).code, 2);
}

// An estimate stopped after 300 simulations keeps its journal in r.h5.partial; the same
// command with --resume replays it and gives the file of an uninterrupted estimate, bit
// for bit. Without --resume the interrupted file is refused, a different definition
// refused with --resume (and the file kept), --force starts over.
TEST(RareCli, AnInterruptedEstimateResumesBitForBit) {
  TempDir d;
  d.write("s.ini", study_text());
  const std::string args = " rare s.ini --event failure --samples-per-level 100 -q";
  ASSERT_EQ(run_command(exe() + args + " --out full.h5", d.path).code, 0);
  const auto stop = run_command(exe() + args + " --out r.h5 --debug-stop-after 150", d.path);
  EXPECT_EQ(stop.code, 130) << stop.err;
  EXPECT_TRUE(test::contains(stop.err, "'r.h5.partial' keeps them")) << stop.err;
  ASSERT_TRUE(std::filesystem::exists(d.file("r.h5.partial")));
  const auto again = run_command(exe() + args + " --out r.h5", d.path);
  EXPECT_EQ(again.code, 3) << again.err;
  EXPECT_TRUE(test::contains(again.err, "holds an interrupted search")) << again.err;
  const auto other = run_command(
      exe() + " rare s.ini --event failure --samples-per-level 200 -q --out r.h5 --resume",
      d.path);
  EXPECT_EQ(other.code, 2) << other.err;
  EXPECT_TRUE(test::contains(other.err, "another definition")) << other.err;
  ASSERT_TRUE(std::filesystem::exists(d.file("r.h5.partial")));
  const auto resumed = run_command(exe() + args + " --out r.h5 --resume", d.path);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("r.h5.partial")));
  EXPECT_EQ(test::dataset_digest(d.file("full.h5")), test::dataset_digest(d.file("r.h5")));
  for (const char* v : {"rteel+sbs", "teel+sbs"})
    EXPECT_EQ(attr(d.file("full.h5"), std::string("rare/") + v, "probability"),
              attr(d.file("r.h5"), std::string("rare/") + v, "probability"));
  EXPECT_EQ(run_command(exe() + args + " --out r.h5 --resume", d.path).code, 2);  // nothing
  // --force over an interrupted one starts over
  ASSERT_EQ(run_command(exe() + args + " --out f.h5 --debug-stop-after 150", d.path).code, 130);
  ASSERT_EQ(run_command(exe() + args + " --out f.h5 --force", d.path).code, 0);
  EXPECT_EQ(test::dataset_digest(d.file("full.h5")), test::dataset_digest(d.file("f.h5")));
}

TEST(RareCli, BadInputIsExitTwoBeforeAnySimulationAndLeavesNoFile) {
  TempDir d;
  d.write("s.ini", study_text());
  d.write("nosample.ini", "[study]\nname = x\nvariants = rteel+sbs\n");
  d.write("sweep.ini", study_text() + "[sweep]\nvehicle.mass = 0.5, 0.6\n");
  test::expect_refused_before_any_work("rare", {
      {"s.ini --event 'pos_rmss > 1'", "'pos_rmss' is not a metric of plant quadrotor"},
      {"s.ini --event 'pos_rms > inf'", "'inf' is not a finite number"},
      {"s.ini --event 'pos_rms > nan'", "'nan' is not a finite number"},
      {"s.ini --event 'pos_rms'", "no comparison operator"},
      {"s.ini", "--event EXPR is required"},
      {"nosample.ini --event failure", "quadmc rare needs a [sample] section"},
      {"sweep.ini --event failure", "remove the [sweep] section"},
      {"s.ini --event failure --samples-per-level 100 --budget 99", "--budget 99 is below one level"},
      {"s.ini --event failure --samples-per-level 105", "must be a whole number of chains"},
      {"s.ini --event failure --level-probability 0.7", "--level-probability 0.7 must be in (0, 0.5]"},
  }, d);
}

}  // namespace
}  // namespace quadmc
