// Controller plug-ins through the CLI (include/quadmc/plugin.h; docs/plugins.md): the C
// example examples/plugins/pd and the test plug-ins of tests/plugins/test_plugin.c
// (built into build/plugins/ by tests/CMakeLists.txt). A plug-in runs paired with the
// built-ins, bit for bit across thread counts, shards + merge and an interrupted +
// resumed run; its parameters are config keys; a bad plug-in is exit 2 naming the file
// and the problem; a failing compute is that sample's status, and the study goes on.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/h5.hpp"
#include "support/h5_digest.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::smoke;
using test::TempDir;

std::string plugin(const std::string& name) {
  return std::string(QUADMC_PLUGIN_DIR) + "/" + name + ".so";
}
std::string with(const std::string& name) { return " --plugin '" + plugin(name) + "'"; }

// The smoke study with the two example plug-ins (C pd, C++ lee_abi) paired against two
// built-ins, 2 s per run, one sample traced.
std::string paired_study() {
  return " run " + smoke() + with("pd") + with("lee_abi") +
         " --set study.variants=pd,lee_abi,lee,rteel+asbs2 --set study.reference=pd"
         " --set scenario.duration_s=2 --set study.traces=1 -q";
}

std::vector<std::uint8_t> statuses(const std::string& file, const std::string& variant) {
  h5::File f = h5::File::open(file, false);
  return h5::read_uint8(f.root().openGroup("variants/" + variant), "status");
}

TEST(PluginCli, ListShowsTheVariantAndItsKeys) {
  const auto r = run_command(exe() + " list" + with("pd"), "/tmp");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("gains.pd.kp"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("position gain (plug-in pd, range [0, 10000])"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(" pd"), std::string::npos) << r.out;
}

TEST(PluginCli, PairedStudyIsBitIdenticalAcrossThreadsShardsAndResume) {
  TempDir d;
  ASSERT_EQ(run_command(exe() + paired_study() + " --threads 1 --out a.h5", d.path).code, 0);
  const auto r2 = run_command(exe() + paired_study() + " --threads 2 --out b.h5", d.path);
  ASSERT_EQ(r2.code, 0) << r2.err;
  const auto a = test::dataset_digest(d.file("a.h5"), "/variants"),
             b = test::dataset_digest(d.file("b.h5"), "/variants");
  EXPECT_GT(a.size(), 30u);
  EXPECT_TRUE(test::differing(a, b).empty()) << test::differing(a, b).front();
  // The PD law holds the smoke study's hover: every sample ok.
  const auto st = statuses(d.file("a.h5"), "pd");
  EXPECT_EQ(std::count(st.begin(), st.end(), 0), 12) << "pd failed a hover sample";
  // Its config keys and identity are in the file's config.
  {
    h5::File f = h5::File::open(d.file("a.h5"), false);
    const std::string cfg = h5::get_attr_string(f.root(), "config");
    EXPECT_NE(cfg.find("[gains.pd]\nkp = 16\n"), std::string::npos) << cfg;
    EXPECT_NE(cfg.find("[plugins]\npaths = "), std::string::npos) << cfg;
    EXPECT_NE(cfg.find("\nsha256 = "), std::string::npos) << cfg;
    EXPECT_NE(cfg.find("\nabi = 1, 1\n"), std::string::npos) << cfg;  // pd, lee_abi
  }
  // Three shards + merge.
  std::string parts;
  for (int k = 0; k < 3; ++k) {
    const std::string part = "p" + std::to_string(k) + ".h5";
    const auto r = run_command(exe() + paired_study() + " --shard " + std::to_string(k) +
                                   "/3 --out " + part,
                               d.path);
    ASSERT_EQ(r.code, 0) << r.err;
    parts += " " + part;
  }
  const auto m = run_command(exe() + " merge" + parts + " --out m.h5", d.path);
  ASSERT_EQ(m.code, 0) << m.err;
  const auto mg = test::dataset_digest(d.file("m.h5"), "/variants");
  EXPECT_TRUE(test::differing(a, mg).empty()) << test::differing(a, mg).front();
  // Killed (SIGKILL after 20 of the 48 simulations), then resumed.
  const auto c = run_command(exe() + paired_study() +
                                 " --threads 1 --flush-interval 0 --out k.h5"
                                 " --debug-crash-after 20",
                             d.path);
  ASSERT_EQ(c.code, 137) << c.err;
  const auto res =
      run_command(exe() + paired_study() + " --threads 2 --out k.h5 --resume", d.path);
  ASSERT_EQ(res.code, 0) << res.err;
  const auto k = test::dataset_digest(d.file("k.h5"), "/variants");
  EXPECT_TRUE(test::differing(a, k).empty()) << test::differing(a, k).front();
}

TEST(PluginCli, ResumeAndMergeRefuseAChangedPlugin) {
  TempDir d;
  std::filesystem::copy_file(plugin("pd"), d.file("pd.so"));
  const std::string study = " run " + smoke() +
                            " --plugin pd.so --set study.variants=pd,lee --set study.reference=lee -q"
                            " --set scenario.duration_s=1 --set study.traces=0";
  ASSERT_EQ(run_command(exe() + study + " --shard 0/2 --out s0.h5", d.path).code, 0);
  const auto c = run_command(
      exe() + study + " --flush-interval 0 --out k.h5 --debug-crash-after 10", d.path);
  ASSERT_EQ(c.code, 137) << c.err;
  // The same code, other bytes (a trailing byte: still a loadable object).
  std::ofstream(d.file("pd.so"), std::ios::app | std::ios::binary) << '\0';
  const auto r = run_command(exe() + study + " --out k.h5 --resume", d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("sha256"), std::string::npos) << r.err;
  ASSERT_EQ(run_command(exe() + study + " --shard 1/2 --out s1.h5", d.path).code, 0);
  const auto m = run_command(exe() + " merge s0.h5 s1.h5 --out m.h5", d.path);
  EXPECT_EQ(m.code, 2) << m.err;
  EXPECT_NE(m.err.find("sha256"), std::string::npos) << m.err;
}

TEST(PluginCli, ParametersAreConfigKeys) {
  TempDir d;
  std::filesystem::create_directory(d.file("cfg"));
  std::filesystem::copy_file(plugin("pd"), d.file("cfg/pd.so"));
  // [plugins] paths relative to the config file; [sample] of a plug-in key.
  d.write("cfg/study.ini",
          "[study]\nsamples = 6\nvariants = pd, lee\ntraces = 0\n"
          "[scenario]\ntrajectory = hover\nduration_s = 1\n"
          "[plugins]\npaths = pd.so\n"
          "[gains.pd]\nkd = 4\n"
          "[sample]\ngains.pd.kp = uniform(8, 12)\n");
  const auto r = run_command(exe() + " run cfg/study.ini --out s.h5 -q", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  {
    h5::File f = h5::File::open(d.file("s.h5"), false);
    const std::string cfg = h5::get_attr_string(f.root(), "config");
    EXPECT_NE(cfg.find("[gains.pd]\nkp = 16\nkd = 4\n"), std::string::npos) << cfg;
    EXPECT_NE(cfg.find("gains.pd.kp = uniform(8, 12)"), std::string::npos) << cfg;
  }
  // --set reaches the law: kp = 0 leaves a sagging hover (different results).
  const std::string one = " simulate --plugin cfg/pd.so --variant pd"
                          " --set initial.position=0,0,0.5 --set scenario.duration_s=2 -q";
  ASSERT_EQ(run_command(exe() + one + " --out x.h5", d.path).code, 0);
  ASSERT_EQ(run_command(exe() + one + " --set gains.pd.kp=1 --out y.h5", d.path).code, 0);
  const auto x = test::dataset_digest(d.file("x.h5")), y = test::dataset_digest(d.file("y.h5"));
  EXPECT_FALSE(test::differing(x, y).empty());
  // Outside the declared range: exit 2 naming the key, nothing written.
  const auto bad = run_command(exe() + one + " --set gains.pd.kp=-1 --out z.h5", d.path);
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("gains.pd.kp = -1"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("range [0, 10000]"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("z.h5")));
  // Without the plug-in the key does not exist.
  const auto none = run_command(
      exe() + " simulate --variant lee --set gains.pd.kp=1 --out w.h5 -q", d.path);
  EXPECT_EQ(none.code, 2) << none.err;
  EXPECT_NE(none.err.find("gains.pd.kp"), std::string::npos) << none.err;
}

TEST(PluginCli, BadPluginsExitTwoNamingFileAndProblem) {
  TempDir d;
  d.write("empty.so", "");
  std::filesystem::copy_file(plugin("pd"), d.file("pd2.so"));
  struct Case {
    std::string args, file, problem;
  };
  const std::vector<Case> cases = {
      {" --plugin missing.so", "missing.so", "cannot open"},
      {" --plugin empty.so", "empty.so", "cannot load"},
      {with("qp_noentry"), "qp_noentry.so", "no symbol 'quadmc_controller_entry'"},
      {with("qp_abi"), "qp_abi.so", "ABI version 99; this quadmc loads 1"},
      {with("qp_taken"), "qp_taken.so", "'lee' is taken by a built-in variant"},
      {with("qp_default"), "qp_default.so", "gains.qp_test.k: default 11 outside its"},
      {with("pd") + " --plugin pd2.so", "pd2.so", "'pd' is taken by plug-in"},
      {" --plugin", "--plugin", "needs a FILE.so"},
      {" --plugin --threads 1", "--plugin", "needs a FILE.so"},
  };
  for (const Case& c : cases) {
    const auto r = run_command(exe() + " run " + smoke() + " --out o.h5" + c.args, d.path);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.file), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.problem), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(d.file("o.h5"))) << c.args;
    EXPECT_FALSE(std::filesystem::exists(d.file("o.h5.partial"))) << c.args;
  }
}

TEST(PluginCli, AFailingComputeIsThatSamplesStatus) {
  TempDir d;
  // qp_test returns an error from t = fail_at on; qp_nan a NaN thrust. The samples with
  // fail_at within the run fail with status error / nonfinite; the others, and every
  // built-in's, run on.
  const std::string study = " run " + smoke() + with("qp_ok") + with("qp_nan") +
                            " --set study.variants=qp_test,qp_nan,lee --set study.reference=lee -q"
                            " --set scenario.duration_s=1 --set study.traces=0"
                            " --set gains.qp_test.fail_at=0.5 --set gains.qp_nan.fail_at=0.25";
  // Exit 4 (samples with status error), as for any simulation error; the file is complete.
  const auto r = run_command(exe() + study + " --out s.h5", d.path);
  ASSERT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("12 simulations raised an internal error"), std::string::npos) << r.err;
  ASSERT_FALSE(std::filesystem::exists(d.file("s.h5.partial")));
  h5::File f = h5::File::open(d.file("s.h5"), false);
  const auto g = f.root().openGroup("variants/qp_test");
  const auto st = h5::read_uint8(g, "status");
  const auto msg = h5::read_strings(g, "messages");
  const auto ft = h5::read_doubles(g.openGroup("metrics"), "fail_time_s");
  ASSERT_EQ(st.size(), 12u);
  for (std::size_t i = 0; i < st.size(); ++i) {
    EXPECT_EQ(st[i], 5) << i;  // error
    EXPECT_NE(msg[i].find("injected failure at call 501"), std::string::npos) << msg[i];
    EXPECT_EQ(ft[i], 0.5) << i;
  }
  const auto sn = h5::read_uint8(f.root().openGroup("variants/qp_nan"), "status");
  for (auto s : sn) EXPECT_EQ(s, 4);  // nonfinite
  const auto sl = h5::read_uint8(f.root().openGroup("variants/lee"), "status");
  EXPECT_EQ(std::count(sl.begin(), sl.end(), 0), 12);
}

TEST(PluginCli, MarginAndSensitivityRunThePlugin) {
  TempDir d;
  const std::string base = smoke() + with("pd") +
                           " --set study.variants=pd,lee --set study.reference=lee"
                           " --set scenario.duration_s=1 --set study.traces=0";
  const auto m = run_command(exe() + " margin " + base +
                                 " --parameter gains.pd.kp --range 1,40"
                                 " --criterion 'failure_rate <= 0.05' --tol 5",
                             d.path);
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_NE(m.out.find("pd"), std::string::npos) << m.out;
  const auto s = run_command(
      exe() + " sensitivity " + base + " --samples 8 --metric pos_rms --out s.h5 -q",
      d.path);
  ASSERT_EQ(s.code, 0) << s.err;
  h5::File f = h5::File::open(d.file("s.h5"), false);
  EXPECT_NE(h5::get_attr_string(f.root(), "config").find("[plugins]"), std::string::npos);
}

// The C++ example examples/plugins/lee (the built-in's law header behind the ABI) with
// the built-in's gains: the built-in lee's trajectories, metrics and status bit for bit
// (the plant's trace columns; the built-in also traces its own internals).
TEST(PluginCli, LeeThroughTheAbiIsTheBuiltInBitForBit) {
  TempDir d;
  for (const char* fig : {"lee2010_helix", "lee2010_flip"}) {
    const std::string ini =
        std::string(" '") + QUADMC_SOURCE_DIR + "/experiments/figures/" + fig + ".ini'";
    const std::string a = std::string(fig) + "_builtin.h5", b = std::string(fig) + "_abi.h5";
    ASSERT_EQ(run_command(exe() + " simulate" + ini + " --variant lee -q --out " + a, d.path)
                  .code,
              0);
    std::string sets;
    {
      h5::File f = h5::File::open(d.file(a), false);
      const std::string cfg = h5::get_attr_string(f.root(), "config");
      const auto at = cfg.find("[gains.lee]\n");
      ASSERT_NE(at, std::string::npos) << cfg;
      std::istringstream in(cfg.substr(at + 12));
      std::string line;
      while (std::getline(in, line) && !line.empty() && line[0] != '[') {
        const auto eq = line.find(" = ");
        sets += " --set gains.lee_abi." + line.substr(0, eq) + "=" + line.substr(eq + 3);
      }
    }
    EXPECT_NE(sets.find("gains.lee_abi.kR="), std::string::npos) << sets;
    const auto r = run_command(exe() + " simulate" + ini + with("lee_abi") +
                                   " --variant lee_abi -q" + sets + " --out " + b,
                               d.path);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto da = test::dataset_digest(d.file(a)), db = test::dataset_digest(d.file(b));
    int compared = 0;
    for (const auto& [name, bytes] : db) {
      ASSERT_TRUE(da.count(name)) << fig << ": " << name;
      EXPECT_EQ(bytes, da.at(name)) << fig << ": " << name << " differs";
      ++compared;
    }
    EXPECT_GE(compared, 10) << fig;
    for (const char* must : {"/trace/position", "/trace/euler", "/trace/torque",
                             "/metrics/pos_rms", "/status"})
      EXPECT_TRUE(db.count(must)) << fig << ": " << must;
  }
}

// A crash inside native plug-in code kills the process (it cannot be contained); the
// blocks flushed before it survive, and --resume completes the study to the datasets of
// an uninterrupted run.
TEST(PluginCli, ResumeAfterACrashInsideThePluginLosesNothing) {
  TempDir d;
  const std::string study = " run " + smoke() + with("qp_ok") +
                            " --samples 200 --set study.variants=qp_test,lee"
                            " --set study.reference=lee --set scenario.duration_s=0.05"
                            " --set study.traces=0 --threads 1 -q --flush-interval 0";
  const auto c =
      run_command("QP_CRASH_AFTER=7000 " + exe() + study + " --out c.h5", d.path);
  ASSERT_NE(c.code, 0) << c.err;
  ASSERT_FALSE(std::filesystem::exists(d.file("c.h5")));
  {
    const auto st = statuses(d.file("c.h5.partial"), "qp_test");
    const auto not_run = std::count(st.begin(), st.end(), 255);
    EXPECT_GT(not_run, 0);
    EXPECT_LT(not_run, 200);  // blocks flushed before the crash
  }
  const auto r = run_command(exe() + study + " --out c.h5 --resume", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run_command(exe() + study + " --out ref.h5", d.path).code, 0);
  const auto a = test::dataset_digest(d.file("ref.h5"), "/variants"),
             b = test::dataset_digest(d.file("c.h5"), "/variants");
  EXPECT_TRUE(test::differing(a, b).empty()) << test::differing(a, b).front();
}

TEST(PluginCli, TwoMpiRanksWriteTheSingleProcessDatasets) {
#ifndef QUADMC_MPIEXEC
  GTEST_SKIP() << "quadmc was built without MPI (QUADMC_MPI=OFF or no MPI found)";
#else
  TempDir d;
  ASSERT_EQ(run_command(exe() + paired_study() + " --threads 1 --out single.h5", d.path).code,
            0);
  const auto r = run_command(std::string("'") + QUADMC_MPIEXEC +
                                 "' --allow-run-as-root --oversubscribe -np 2 " + exe() +
                                 paired_study() + " --out mpi.h5",
                             d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const auto a = test::dataset_digest(d.file("single.h5"), "/variants"),
             b = test::dataset_digest(d.file("mpi.h5"), "/variants");
  EXPECT_GT(a.size(), 30u);
  EXPECT_TRUE(test::differing(a, b).empty()) << test::differing(a, b).front();
#endif
}

TEST(PluginCli, CriteriaAndDiffTakeThePluginVariant) {
  TempDir d;
  const std::string base = " run " + smoke() + with("pd") +
                           " --set study.variants=pd,lee --set study.reference=lee"
                           " --set scenario.duration_s=1 --set study.traces=0 -q";
  const auto a = run_command(exe() + base + " --out a.h5 --require 'pd: failure_rate <= 0.5'",
                             d.path);
  ASSERT_EQ(a.code, 0) << a.err;
  // A criterion the plug-in fails: exit 5, the study complete.
  const auto f = run_command(
      exe() + base + " --out b.h5 --require 'pd: p95(pos_rms) <= 0'", d.path);
  EXPECT_EQ(f.code, 5) << f.err;
  EXPECT_TRUE(std::filesystem::exists(d.file("b.h5")));
  const auto df = run_command(exe() + " diff a.h5 b.h5", d.path);
  EXPECT_EQ(df.code, 0) << df.err;
  EXPECT_NE(df.out.find("pd"), std::string::npos) << df.out;
}

}  // namespace
}  // namespace quadmc
