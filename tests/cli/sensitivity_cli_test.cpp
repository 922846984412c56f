// quadmc sensitivity: a Saltelli study whose indices are known exactly (a parameter the
// simulation ignores has ST = 0 and makes the other's S1 = 1 bit for bit), the same
// /sensitivity for any thread count and after an interrupted, resumed run, and clear
// errors before anything runs.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "io/h5.hpp"
#include "quadmc/io/study_reader.hpp"
#include "quadmc/model/vehicle_params.hpp"
#include "quadmc/study/statistics.hpp"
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
  // R N (k + 2) = 10 x 8 x 4 = 320 simulations per variant (R = 10 by default).
  EXPECT_NE(r.err.find("N = 8 base points x R = 10 replicates: R N (k + 2) = 320 "
                       "simulations per variant, 640 in all"),
            std::string::npos)
      << r.err;
  const StudySensitivity s = read_sensitivity(d.file("s.h5"));
  EXPECT_EQ(s.base_samples, 8u);
  EXPECT_EQ(s.replicates, 10u);
  EXPECT_EQ(s.interval, "replicates");
  ASSERT_EQ(s.parameters,
            (std::vector<std::string>{"vehicle.mass", "disturbance.torque.phase"}));
  for (const char* v : {"rteel+sbs", "teel+sbs"}) {
    for (const char* m : {"pos_rms", "pos_tail_max", "effort_l2"}) {
      const SensitivityTable& t = table(s, v, m);
      EXPECT_EQ(t.n_rows, 80u);  // R N base rows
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
  // The table says which interval it shows.
  EXPECT_NE(r.out.find("95% CI from R = 10 independently shifted Sobol replicates"),
            std::string::npos)
      << r.out;
  // The file records the method and R, the cost R N (k + 2) and the resolved R.
  {
    h5::File f = h5::File::open(d.file("s.h5"), false);
    const H5::Group sg = f.root().openGroup("sensitivity");
    EXPECT_EQ(h5::get_attr_string(sg, "interval"), "replicates");
    EXPECT_EQ(h5::get_attr_uint64(sg, "replicates"), 10u);
    EXPECT_EQ(h5::get_attr_uint64(sg, "cost"), 320u);
    EXPECT_NE(h5::get_attr_string(f.root(), "config").find("replicates = 10"),
              std::string::npos);
  }
  // The file is a complete study of the saltelli sampler: summarize reads it.
  const auto sum = run_command(exe() + " summarize s.h5", d.path);
  EXPECT_EQ(sum.code, 0) << sum.err;
  EXPECT_NE(sum.out.find("saltelli sampler"), std::string::npos) << sum.out;
}

// --interval bootstrap keeps the former method: one design (R = 1, N (k + 2) runs), the
// percentile bootstrap over its base rows, and says so in the table and the file.
TEST(SensitivityCli, BootstrapIntervalIsOneDesignAndSaysSo) {
  TempDir d;
  d.write("s.ini", kStudy);
  const auto r = run_command(exe() + " sensitivity s.ini -n 8 --interval bootstrap -j 2 "
                                     "--out b.h5",
                             d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("N (k + 2) = 32 simulations per variant, 64 in all; 95% intervals "
                       "by bootstrap"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("95% bootstrap CI over the base rows"), std::string::npos) << r.out;
  const StudySensitivity s = read_sensitivity(d.file("b.h5"));
  EXPECT_EQ(s.replicates, 1u);
  EXPECT_EQ(s.interval, "bootstrap");
  const SensitivityTable& t = table(s, "teel+sbs", "pos_rms");
  EXPECT_EQ(t.n_rows, 8u);
  EXPECT_EQ(t.index[0].s1, 1.0);  // as with replicates: the ignored phase
  EXPECT_EQ(t.index[1].st, 0.0);
  h5::File f = h5::File::open(d.file("b.h5"), false);
  const H5::Group sg = f.root().openGroup("sensitivity");
  EXPECT_EQ(h5::get_attr_uint64(sg, "cost"), 32u);
  EXPECT_NE(h5::get_attr_uint64(sg.openGroup("teel+sbs").openDataSet("pos_rms"),
                                "bootstrap_seed"),
            0u);
  EXPECT_EQ(h5::get_attr_string(f.root(), "config").find("replicates"), std::string::npos);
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
      {"s.ini --replicates 1", "--replicates 1 must be in [2, 1000]"},
      {"s.ini -r 1001", "--replicates 1001 must be in [2, 1000]"},
      {"s.ini --interval nope", "--interval 'nope' is not an interval method"},
      {"s.ini --interval bootstrap --replicates 3", "--replicates 3 with --interval "
                                                    "bootstrap"},
      {"s.ini -n 1048576 -r 1000", "more than the 100000000 of a study"},
  };
  for (const auto& c : cases) {
    const auto r = run_command(exe() + " sensitivity " + c.args + " --out x.h5", d.path);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(d.file("x.h5"))) << c.args;
    EXPECT_FALSE(std::filesystem::exists(d.file("x.h5.partial"))) << c.args;
  }
}

// The ground truth of issue 36: in hover the mean thrust is m (g + b_z) (the momentum
// balance along z, the vehicle at rest at both ends), so with m ~ U(0.52, 0.78) and
// b_z ~ U(-1.5, 1.5) independent, V_m = var(m) (g + E b)^2, V_b = E(m)^2 var(b) and
// V_mb = var(m) var(b); an inertia and a torque phase (no torque) cannot act. The
// initial transient adds m dv/T: over 4 s it moved the indices by 8e-4 (N = 2048,
// R = 10: S1 0.6288 / 0.3663, ST 0.6337 / 0.3712), over 16 s by 1e-4; 10 s keeps it at
// about a tenth of the intervals' half-width at N = 64.
const char* kGroundTruth =
    "[study]\nname = truth\nvariants = rteel+sbs\n[scenario]\nduration_s = 10\n"
    "[disturbance]\nforce.amplitude = 0\ntorque.amplitude = 0\n[sample]\n"
    "vehicle.mass = uniform(0.52, 0.78)\ndisturbance.force.bias_z = uniform(-1.5, 1.5)\n"
    "vehicle.inertia_xx = scale_uniform(0.8, 1.2)\n"
    "disturbance.torque.phase_x = uniform(0, 6)\n";

struct Truth {
  double s1[2], st[2];  // mass, b_z
};

Truth ground_truth() {
  const double vm = 0.26 * 0.26 / 12.0, em = 0.65, vb = 3.0 * 3.0 / 12.0;
  const double g = kGravity;  // E(g + b_z) = g
  const double v1 = vm * g * g, v2 = em * em * vb, v12 = vm * vb;
  const double v = v1 + v2 + v12;
  return {{v1 / v, v2 / v}, {(v1 + v12) / v, (v2 + v12) / v}};
}

// Over 20 seeds at N = 64 (R = 10 replicates each), the 95 % intervals of the acting
// parameters cover the analytic indices (>= 90 % of the 80 intervals) and their median
// width is at most 3 x the seed-to-seed central 95 % range of the point estimate (the
// bootstrap of one design was ~50 x too wide); the inert parameters keep ST = 0 and
// the interval [0, 0] exactly.
// About 60 s of CPU: run once by ctest as `sensitivity_ground_truth` (label slow,
// tests/CMakeLists.txt), which sets QUADMC_GROUND_TRUTH; skipped in the discovered set.
TEST(SensitivityCli, ReplicateIntervalsCoverTheGroundTruthAtTheSeedToSeedSpread) {
  if (!std::getenv("QUADMC_GROUND_TRUTH"))
    GTEST_SKIP() << "slow (20 sensitivity studies): ctest -R sensitivity_ground_truth, "
                    "or set QUADMC_GROUND_TRUTH=1";
  TempDir d;
  d.write("t.ini", kGroundTruth);
  const Truth truth = ground_truth();
  std::vector<double> est[4], width[4];
  int covered = 0, intervals = 0;
  for (int seed = 1; seed <= 20; ++seed) {
    const std::string out = "t" + std::to_string(seed) + ".h5";
    const auto r = run_command(exe() + " sensitivity t.ini -n 64 -r 10 -q -m thrust_mean "
                                   "--seed " + std::to_string(seed) + " --out " + out,
                               d.path);
    ASSERT_EQ(r.code, 0) << r.err;
    const StudySensitivity s = read_sensitivity(d.file(out));
    ASSERT_EQ(s.replicates, 10u);
    ASSERT_EQ(s.interval, "replicates");
    const SensitivityTable& t = table(s, "rteel+sbs", "thrust_mean");
    ASSERT_EQ(t.n_rows, 640u);
    for (int p = 0; p < 2; ++p) {
      for (int w = 0; w < 2; ++w) {
        const double x = w == 0 ? t.index[p].s1 : t.index[p].st;
        const Interval ci = w == 0 ? t.index[p].s1_ci : t.index[p].st_ci;
        const double want = w == 0 ? truth.s1[p] : truth.st[p];
        covered += ci.lo <= want && want <= ci.hi ? 1 : 0;
        ++intervals;
        est[2 * p + w].push_back(x);
        width[2 * p + w].push_back(ci.hi - ci.lo);
      }
    }
    for (int p = 2; p < 4; ++p) {  // inertia_xx, torque phase_x: cannot act
      EXPECT_EQ(t.index[p].st, 0.0) << seed << " " << s.parameters[p];
      EXPECT_EQ(t.index[p].st_ci.lo, 0.0) << seed;
      EXPECT_EQ(t.index[p].st_ci.hi, 0.0) << seed;
    }
    std::filesystem::remove(d.file(out));
  }
  EXPECT_GE(covered, 0.9 * intervals) << covered << " of " << intervals << " covered";
  const char* names[4] = {"S1 mass", "ST mass", "S1 b_z", "ST b_z"};
  for (int q = 0; q < 4; ++q) {
    std::sort(est[q].begin(), est[q].end());
    std::sort(width[q].begin(), width[q].end());
    const double range = quantile_sorted(est[q], 0.975) - quantile_sorted(est[q], 0.025);
    const double median = quantile_sorted(width[q], 0.5);
    std::printf("%-8s truth %.4f  estimates [%.4f, %.4f]  95%% range %.5f  median "
                "width %.5f  ratio %.2f\n",
                names[q], q % 2 == 0 ? truth.s1[q / 2] : truth.st[q / 2], est[q].front(),
                est[q].back(), range, median, median / range);
    EXPECT_LE(median, 3.0 * range) << names[q];
  }
  std::printf("coverage: %d of %d intervals\n", covered, intervals);
}

}  // namespace
}  // namespace quadmc
