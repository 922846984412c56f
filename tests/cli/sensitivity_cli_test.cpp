// quadmc sensitivity: a Saltelli study whose indices are known exactly (a parameter the
// simulation ignores has ST = 0 and makes the other's S1 = 1 bit for bit), the same
// /sensitivity for any thread count and after an interrupted, resumed run, and clear
// errors before anything runs.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "quadmc/io/study_reader.hpp"
#include "support/h5_digest.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

// vehicle.mass matters; disturbance.torque.phase cannot (the torque amplitude is 0).
const char* kStudy =
    "[study]\nname = sens\nseed = 5\nvariants = rteel+sbs, teel+sbs\nreference = "
    "teel+sbs\n[scenario]\nduration_s = 2\n[disturbance]\nforce.amplitude = 1\n"
    "torque.amplitude = 0\n[sample]\nvehicle.mass = scale_uniform(0.7, 1.3)\n"
    "disturbance.torque.phase = uniform(0, 6)\n";

const SensitivityTable& table(const StudySensitivity& s, const std::string& v,
                              const std::string& m) {
  for (const auto& t : s.tables)
    if (t.variant == v && t.metric == m) return t;
  throw std::runtime_error("no table " + v + "/" + m);
}

TEST(SensitivityCli, AnIgnoredParameterHasZeroTotalIndexAndTheOtherFirstOrderOne) {
  TempDir d;
  d.write("s.ini", kStudy);
  const auto r = run_command(
      exe() + " sensitivity s.ini --samples 8 --threads 2 --out s.h5", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  // N (k + 2) = 8 x 4 = 32 simulations per variant.
  EXPECT_NE(r.err.find("N (k + 2) = 32 simulations per variant, 64 in all"),
            std::string::npos)
      << r.err;
  const StudySensitivity s = read_sensitivity(d.file("s.h5"));
  EXPECT_EQ(s.base_samples, 8u);
  ASSERT_EQ(s.parameters,
            (std::vector<std::string>{"vehicle.mass", "disturbance.torque.phase"}));
  for (const char* v : {"rteel+sbs", "teel+sbs"}) {
    for (const char* m : {"pos_rms", "pos_tail_max", "effort_l2"}) {
      const SensitivityTable& t = table(s, v, m);
      EXPECT_EQ(t.n_rows, 8u);
      // f(AB_mass) = f(B) and f(AB_phase) = f(A) bit for bit.
      EXPECT_EQ(t.index[0].s1, 1.0) << v << " " << m;
      EXPECT_EQ(t.index[0].s1_ci.lo, 1.0);
      EXPECT_EQ(t.index[0].s1_ci.hi, 1.0);
      EXPECT_EQ(t.index[1].st, 0.0) << v << " " << m;
      EXPECT_EQ(t.index[1].st_ci.hi, 0.0);
      // And S1_phase = 1 - ST_mass: both are 1/(2N) sum (f_A - f_B)^2 / V.
      EXPECT_NEAR(t.index[1].s1 + t.index[0].st, 1.0, 1e-12);
    }
    EXPECT_TRUE(std::isnan(table(s, v, "failure").index[0].st));  // nothing failed
  }
  // The printed table: one row per (variant, metric, parameter), the failure row said.
  EXPECT_NE(r.out.find("vehicle.mass"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1.000 [1.000, 1.000]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no run failed"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("effort_l2"), std::string::npos);  // not asked for
  // The file is a complete study of the saltelli sampler: summarize reads it.
  const auto sum = run_command(exe() + " summarize s.h5", d.path);
  EXPECT_EQ(sum.code, 0) << sum.err;
  EXPECT_NE(sum.out.find("saltelli sampler"), std::string::npos) << sum.out;
}

// With turbulence and sensor noise the rows of one base point share their realisation
// (common random numbers), so parameters that cannot act still get ST = 0 exactly and
// the noise is not attributed to anything.
TEST(SensitivityCli, NoiseIsNotAttributedToParametersThatCannotAct) {
  TempDir d;
  d.write("n.ini",
          "[study]\nname = noisy\nseed = 5\nvariants = rteel+sbs\n[scenario]\n"
          "duration_s = 2\n[wind]\nmean_m_s = 5, 0, 0\ndrag_kg_s = 0.25, 0.25, 0.1\n"
          "w20_m_s = 12\n[sensor]\nposition_std_m = 0.01, 0.01, 0.01\n[sample]\n"
          "vehicle.mass = scale_uniform(0.8, 1.2)\n"
          "disturbance.torque.phase = uniform(0, 6)\n"
          "disturbance.force.phase = uniform(0, 6)\n");
  const auto r = run_command(exe() + " sensitivity n.ini -n 8 -q --out n.h5", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  const StudySensitivity s = read_sensitivity(d.file("n.h5"));
  for (const char* m : {"pos_rms", "pos_tail_max", "effort_l2"}) {
    const SensitivityTable& t = table(s, "rteel+sbs", m);
    EXPECT_EQ(t.index[1].st, 0.0) << m;  // torque phase: no torque
    EXPECT_EQ(t.index[2].st, 0.0) << m;  // force phase: no force sinusoid
    EXPECT_GT(t.index[0].st, 0.0) << m;
  }
  // A metric constant over the design (no rotor ever clips without the mixer) has no
  // indices, not S1 = 1 of every parameter.
  const SensitivityTable& sat = table(s, "rteel+sbs", "sat_fraction");
  for (const SobolIndex& x : sat.index) EXPECT_TRUE(std::isnan(x.s1) && std::isnan(x.st));
}

TEST(SensitivityCli, SameIndicesForAnyThreadCountAndAfterAResume) {
  TempDir d;
  d.write("s.ini", kStudy);
  ASSERT_EQ(
      run_command(exe() + " sensitivity s.ini -n 8 -j 2 -q --out a.h5", d.path).code, 0);
  ASSERT_EQ(
      run_command(exe() + " sensitivity s.ini -n 8 -j 1 -q --out b.h5", d.path).code, 0);
  const auto a = test::dataset_digest(d.file("a.h5"), "/sensitivity");
  EXPECT_GT(a.size(), 10u);
  EXPECT_TRUE(
      test::differing(a, test::dataset_digest(d.file("b.h5"), "/sensitivity")).empty());
  // Interrupted: no FILE, the partial file has no indices; --resume completes it.
  const auto stop = run_command(
      exe() + " sensitivity s.ini -n 8 -j 2 -q --out c.h5 --debug-stop-after 20", d.path);
  EXPECT_EQ(stop.code, 130) << stop.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("c.h5")));
  EXPECT_NE(stop.err.find("--resume"), std::string::npos) << stop.err;
  EXPECT_TRUE(read_sensitivity(d.file("c.h5.partial")).tables.empty());
  const auto res =
      run_command(exe() + " sensitivity s.ini -n 8 -j 2 -q --out c.h5 --resume", d.path);
  ASSERT_EQ(res.code, 0) << res.err;
  EXPECT_TRUE(
      test::differing(a, test::dataset_digest(d.file("c.h5"), "/sensitivity")).empty());
}

TEST(SensitivityCli, BadInputIsRefusedBeforeAnythingRuns) {
  TempDir d;
  d.write("s.ini", kStudy);
  d.write("sweep.ini",
          std::string(kStudy) + "[sweep]\nvehicle.inertia_xx = 0.01, 0.02\n");
  d.write("none.ini", "[study]\nname = none\nvariants = rteel+sbs\n");
  const struct {
    std::string args, message;
  } cases[] = {
      {"s.ini --samples 1", "--samples 1 must be"},
      {"s.ini --metric nope", "'nope' is not a metric"},
      {"sweep.ini", "[sweep]"},
      {"none.ini", "no [sample] parameter"},
      {"s.ini --set study.variants=bogus", "bogus"},
      {"s.ini --resume --force", "exclude each other"},
  };
  for (const auto& c : cases) {
    const auto r = run_command(exe() + " sensitivity " + c.args + " --out x.h5", d.path);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(d.file("x.h5"))) << c.args;
    EXPECT_FALSE(std::filesystem::exists(d.file("x.h5.partial"))) << c.args;
  }
}

}  // namespace
}  // namespace quadmc
