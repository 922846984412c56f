// CLI contract of `quadmc run` / `summarize` / `simulate --sample`: determinism across
// thread counts, replay of a sample, the bad-input corpus, interruption and resume.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/h5.hpp"
#include "support/h5_digest.hpp"
#include "support/replay.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::kSmoke;
using test::run_command;
using test::smoke;
using test::TempDir;

std::string file_bytes(const std::string& path) { return test::slurp(path); }

TEST(RunCli, CiSmokeStudyIsSane) {
  TempDir d;
  const auto r =
      run_command(exe() + " run " + smoke() + " --out s.h5 --threads 2", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("36 simulations"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("closed-loop steps per CPU-second"), std::string::npos) << r.out;
  h5::File f = h5::File::open(d.file("s.h5"), false);
  const H5::Group root = f.root();
  for (const char* a : {"quadmc_version", "git_commit", "vector_math", "created_utc",
                        "command_line", "seed", "sampler", "n_samples", "config",
                        "wall_time_s", "cpu_time_s", "sim_steps"})
    EXPECT_TRUE(h5::has_attr(root, a)) << a;
  EXPECT_EQ(h5::get_attr_uint64(root, "n_samples"), 12u);
  EXPECT_EQ(h5::get_attr_uint64(root, "sim_steps"), 36u * 5000u);
  EXPECT_EQ(h5::read_uint64(root.openGroup("samples"), "index").size(), 12u);
  const auto mass = h5::read_doubles(root.openGroup("samples"), "vehicle.mass");
  for (double m : mass) {
    EXPECT_GE(m, 0.8 * 0.65);
    EXPECT_LE(m, 1.2 * 0.65);
  }
  for (const char* v : {"rteel+asbs2", "teel+asbs2", "rteel+sbs"}) {
    const H5::Group vg = root.openGroup(std::string("variants/") + v);
    for (auto s : h5::read_uint8(vg, "status")) EXPECT_EQ(s, 0) << v;
    EXPECT_TRUE(h5::exists(vg, "summary"));
    EXPECT_TRUE(h5::has_attr(vg.openGroup("failures"), "failure_rate"));
    EXPECT_TRUE(h5::exists(root, std::string("traces/") + v + "/0/position"));
    EXPECT_TRUE(h5::exists(root, std::string("traces/") + v + "/1/position"));
    EXPECT_FALSE(h5::exists(root, std::string("traces/") + v + "/2"));
  }
  EXPECT_TRUE(h5::exists(root, "comparison/rteel+asbs2/pos_rms"));
  EXPECT_FALSE(h5::exists(root, "comparison/teel+asbs2"));  // the reference
  // The robust law tracks better than Teel's on every sample of this study.
  const auto robust =
      h5::read_doubles(root.openGroup("variants/rteel+asbs2/metrics"), "pos_rms");
  const auto teel =
      h5::read_doubles(root.openGroup("variants/teel+asbs2/metrics"), "pos_rms");
  for (std::size_t i = 0; i < robust.size(); ++i) EXPECT_LT(robust[i], teel[i]) << i;

  const auto s = run_command(exe() + " summarize s.h5", d.path);
  EXPECT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.out.find("failure rate [95% CI]"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find("(reference)"), std::string::npos) << s.out;
  const auto c = run_command(exe() + " summarize s.h5 --csv --metric gain_final", d.path);
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("rteel+sbs,0,gain_final_y,12,"), std::string::npos) << c.out;
  EXPECT_EQ(run_command(exe() + " summarize s.h5 --metric nonsense", d.path).code, 2);
}

TEST(RunCli, OneAndTwoThreadsWriteBitIdenticalDatasets) {
  TempDir d;
  ASSERT_EQ(
      run_command(exe() + " run " + smoke() + " --out a.h5 --threads 1 -q", d.path).code,
      0);
  ASSERT_EQ(
      run_command(exe() + " run " + smoke() + " --out b.h5 --threads 2 -q", d.path).code,
      0);
  const auto a = test::dataset_digest(d.file("a.h5")),
             b = test::dataset_digest(d.file("b.h5"));
  EXPECT_GT(a.size(), 50u);
  EXPECT_TRUE(test::differing(a, b).empty()) << test::differing(a, b).front();
}

TEST(RunCli, SimulateSampleReplaysRunExactly) {
  TempDir d;
  ASSERT_EQ(run_command(exe() + " run " + smoke() + " --out s.h5 -q", d.path).code, 0);
  for (int i : {0, 5, 11}) {
    const auto r =
        run_command(exe() + " simulate " + smoke() + " --variant rteel+sbs --sample " +
                        std::to_string(i) + " --out r.h5 -q",
                    d.path);
    ASSERT_EQ(r.code, 0) << r.err;
    const int compared =
        test::expect_replay_matches_row(d.file("r.h5"), d.file("s.h5"), "rteel+sbs", i);
    EXPECT_GT(compared, 15);
  }
  EXPECT_EQ(run_command(exe() + " simulate " + smoke() +
                            " --variant rteel+sbs --sample 12 "
                            "--out r2.h5",
                        d.path)
                .code,
            2);
}

struct BadCase {
  std::string setup;   // file contents of bad.ini (empty: use the smoke study)
  std::string args;    // extra arguments
  int code;            // expected exit code
  std::string needle;  // must appear in stderr
};

TEST(RunCli, BadInputCorpusIsRefusedWithoutTouchingFiles) {
  TempDir d;
  const std::string base = test::slurp(kSmoke);
  auto with = [&](const std::string& extra) { return base + "\n" + extra + "\n"; };
  const std::vector<BadCase> cases = {
      {"", "--samples -3", 2, "--samples -3"},
      {"", "--samples abc", 2, "samples"},
      {"", "--threads 0", 2, "--threads 0"},
      {"", "--set study.samples=0", 2, "study.samples"},
      {"", "--set study.seed=-1", 2, "study.seed"},
      {"", "--set study.sampler=quasi", 2, "quasi"},
      {"", "--set study.variants=rteel+foo", 2, "rteel+foo"},
      {"", "--set study.reference=teel+bs", 2, "study.reference"},
      {"", "--set study.traces=-1", 2, "study.traces"},
      {"", "--set study.sampels=10", 2, "did you mean 'study.samples'"},
      {"", "--set 'sample.vehicle.mass=uniform(2,1)'", 2, "uniform(2,1)"},
      {"", "--set 'sample.vehicle.mass=normal(0,-1)'", 2, "normal(0,-1)"},
      {"", "--set sample.vehicle.mass=banana", 2, "banana"},
      {"", "--set 'sample.vehicle.colour=uniform(0,1)'", 2, "vehicle.colour"},
      {"", "--set 'sample.scenario.plant=uniform(0,1)'", 2, "scenario.plant"},
      {"", "--set disturbance.force.amplitude=1,,2", 2, "disturbance.force.amplitude"},
      {"", "--set scenario.plant=integrator3", 2, "rteel+asbs2"},
      {with("[vehicle]\nmas = 1"), "", 2, "vehicle.mas"},
      {"[study]\nvariants = teel+bs\n[scenario]\nduration_s = -1\n", "", 2,
       "scenario.duration_s"},
      {"", "--out /nonexistent_dir/x.h5", 3, "nonexistent_dir"},
      {"", "--resume --out missing.h5", 2, "missing.h5"},
      {"", "--resume --force", 2, "--resume"},
  };
  int i = 0;
  for (const auto& c : cases) {
    const std::string cfg = "bad" + std::to_string(i++) + ".ini";
    d.write(cfg, c.setup.empty() ? base : c.setup);
    const auto r = run_command(
        exe() + " run " + cfg + " -q " +
            (c.args.find("--out") == std::string::npos ? "--out o.h5 " : "") + c.args,
        d.path);
    EXPECT_EQ(r.code, c.code) << c.args << " | " << c.setup << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    // One line, the error: no partial output, no progress, no HDF5 error stack.
    EXPECT_EQ(r.err.rfind("quadmc run: error: ", 0), 0u) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << "\n" << r.out;
    EXPECT_FALSE(std::filesystem::exists(d.file("o.h5"))) << c.args;
    EXPECT_FALSE(std::filesystem::exists(d.file("results"))) << c.args;
  }
  EXPECT_EQ(run_command(exe() + " run missing.ini --out o.h5", d.path).code, 2);

  // An existing file is never overwritten without --resume or --force, nor touched by a
  // --resume with a different config.
  ASSERT_EQ(run_command(exe() + " run " + smoke() + " --out keep.h5 -q", d.path).code, 0);
  const std::string before = file_bytes(d.file("keep.h5"));
  auto r = run_command(exe() + " run " + smoke() + " --out keep.h5 -q", d.path);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  r = run_command(
      exe() + " run " + smoke() + " --out keep.h5 --resume --set study.seed=8 -q",
      d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("different config"), std::string::npos) << r.err;
  EXPECT_EQ(file_bytes(d.file("keep.h5")), before);
}

TEST(RunCli, InterruptedRunResumesToIdenticalDatasets) {
  TempDir d;
  ASSERT_EQ(run_command(exe() + " run " + smoke() + " --out full.h5 -q", d.path).code, 0);
  const auto r = run_command(
      exe() + " run " + smoke() + " --out part.h5 -q --threads 2 --debug-stop-after 10",
      d.path);
  ASSERT_EQ(r.code, 130) << r.err;
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  // The unfinished study is part.h5.partial; part.h5 exists only once complete, and
  // summarize points at the resume for either name.
  EXPECT_FALSE(std::filesystem::exists(d.file("part.h5")));
  auto s = run_command(exe() + " summarize part.h5", d.path);
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("holds an interrupted study"), std::string::npos) << s.err;
  EXPECT_NE(s.err.find("--resume --out part.h5"), std::string::npos) << s.err;
  s = run_command(exe() + " summarize part.h5.partial", d.path);
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("incomplete"), std::string::npos) << s.err;
  {
    h5::File f = h5::File::open(d.file("part.h5.partial"), false);
    const auto st = h5::read_uint8(f.root().openGroup("variants/rteel+asbs2"), "status");
    EXPECT_NE(std::count(st.begin(), st.end(), 255), 0);
  }
  const auto res = run_command(
      exe() + " run " + smoke() + " --out part.h5 -q --threads 1 --resume", d.path);
  ASSERT_EQ(res.code, 0) << res.err;
  // Only the missing work is done: fewer than the study's 36 simulations.
  EXPECT_EQ(res.out.find("36 simulations"), std::string::npos) << res.out;
  EXPECT_NE(res.out.find(" simulations,"), std::string::npos) << res.out;
  const auto a = test::dataset_digest(d.file("full.h5")),
             b = test::dataset_digest(d.file("part.h5"));
  EXPECT_TRUE(test::differing(a, b).empty()) << test::differing(a, b).front();
}

// A crash loses at most the rows since the last flush: with a long flush interval
// nothing reaches the file, with 0 every finished block does; --resume completes both to
// the datasets of an uninterrupted run.
TEST(RunCli, CrashLosesOnlyUnflushedRowsAndResumes) {
  TempDir d;
  for (const char* interval : {"1000", "0"}) {
    const std::string out = std::string("crash") + interval + ".h5";
    // One thread, blocks of 64 samples: 200 samples give several blocks before the
    // crash after 400 of the 600 simulations.
    const std::string args = " run " + smoke() +
                             " --samples 200 --set scenario.duration_s=0.2 "
                             "--set study.traces=0 --threads 1 -q --out " +
                             out + " --flush-interval " + interval;
    const auto c = run_command(exe() + args + " --debug-crash-after 400", d.path);
    ASSERT_EQ(c.code, 137) << c.err;
    std::size_t not_run = 0, rows = 0;
    {
      h5::File f = h5::File::open(d.file(out + ".partial"), false);
      const auto st =
          h5::read_uint8(f.root().openGroup("variants/rteel+asbs2"), "status");
      rows = st.size();
      not_run = static_cast<std::size_t>(std::count(st.begin(), st.end(), 255));
    }
    if (std::string(interval) == "0") {
      EXPECT_LT(not_run, rows);  // the finished blocks were flushed
      EXPECT_GT(not_run, 0u);
    } else {
      EXPECT_EQ(not_run, rows);  // nothing was flushed yet
    }
    const auto r = run_command(exe() + args + " --resume", d.path);
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_EQ(run_command(exe() + " run " + smoke() +
                              " --samples 200 --set scenario.duration_s=0.2 "
                              "--set study.traces=0 --threads 2 -q --out ref.h5 --force",
                          d.path)
                  .code,
              0);
    const auto a = test::dataset_digest(d.file("ref.h5")),
               b = test::dataset_digest(d.file(out));
    // The work counters count the crashed invocation's rows too (recomputed from rows).
    {
      h5::File fa = h5::File::open(d.file("ref.h5"), false),
               fb = h5::File::open(d.file(out), false);
      for (const char* attr : {"simulations", "sim_steps"})
        EXPECT_EQ(h5::get_attr_uint64(fb.root(), attr),
                  h5::get_attr_uint64(fa.root(), attr))
            << attr;
      EXPECT_EQ(h5::get_attr_uint64(fb.root(), "simulations"), 600u);
    }
    EXPECT_GT(a.size(), 50u);
    EXPECT_TRUE(test::differing(a, b).empty())
        << interval << ": " << test::differing(a, b).front();
  }
}

TEST(RunCli, SigintFlushesExits130AndResumes) {
  TempDir d;
  // About two seconds of work in a Release build at 15 M steps per CPU-second on two
  // threads (a tenth of the samples under ASan); the signal comes 0.3 s after the output
  // file appears (set-up is done by then), so it lands mid-run on any build.
  d.write("long.ini", "[study]\nname = long\nsamples = " +
                          std::string(test::kSanitized ? "240" : "2400") +
                          "\nseed = 3\nvariants = rteel+asbs2, teel+sbs\n"
                          "[scenario]\nduration_s = 10\n"
                          "[sample]\ndisturbance.force.amplitude = uniform(0, 2)\n");
  const auto r = run_command(
      "(" + exe() +
          " run long.ini --out p.h5 -q --threads 2 --flush-interval 0.1 & pid=$!; "
          "while [ ! -e p.h5.partial ]; do sleep 0.02; done; sleep 0.3; "
          "kill -INT $pid; wait $pid)",
      d.path);
  ASSERT_EQ(r.code, 130) << r.out << r.err;
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  ASSERT_EQ(run_command(exe() + " run long.ini --out p.h5 -q --resume", d.path).code, 0);
  ASSERT_EQ(run_command(exe() + " run long.ini --out f.h5 -q", d.path).code, 0);
  const auto a = test::dataset_digest(d.file("f.h5")),
             b = test::dataset_digest(d.file("p.h5"));
  EXPECT_TRUE(test::differing(a, b).empty()) << test::differing(a, b).front();
}

}  // namespace
}  // namespace quadmc

namespace quadmc {
namespace {

TEST(RunCliRegression, PrintedResumeCommandFinishesTheStudy) {
  TempDir d;
  const auto r =
      run_command(exe() + " run " + smoke() +
                      " --samples 5 --set gains.attitude.gamma=3 --out i.h5 -q "
                      "--debug-stop-after 3",
                  d.path);
  ASSERT_EQ(r.code, 130) << r.err;
  const std::string cmd = test::printed_resume_command(r.err);
  ASSERT_FALSE(cmd.empty()) << r.err;
  EXPECT_NE(cmd.find("--samples 5"), std::string::npos) << cmd;
  EXPECT_EQ(cmd.find("--debug-stop-after"), std::string::npos) << cmd;
  const auto again = run_command(cmd, d.path);
  EXPECT_EQ(again.code, 0) << cmd << "\n" << again.err;
}

TEST(RunCliRegression, ResumeRefusesNonStudyFileWithoutTouchingIt) {
  TempDir d;
  ASSERT_EQ(
      run_command(exe() + " simulate " + smoke() + " --variant teel+sbs --out sim.h5 -q",
                  d.path)
          .code,
      0);
  const std::string before = test::slurp(d.file("sim.h5"));
  const auto r =
      run_command(exe() + " run " + smoke() + " --resume --out sim.h5 -q", d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("not a quadmc study file"), std::string::npos) << r.err;
  EXPECT_EQ(test::slurp(d.file("sim.h5")), before);
  const auto s = run_command(exe() + " summarize sim.h5", d.path);
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("not a quadmc run file"), std::string::npos) << s.err;
}

TEST(RunCliRegression, CheckRefusesWhatRunRefusesAndWarnsLikeRun) {
  TempDir d;
  d.write("bad.ini",
          "[study]\nvariants = rteel+bs\nreference = zzz\n[sample]\nvehicle.mass = "
          "uniform(2,1)\n");
  EXPECT_EQ(run_command(exe() + " check bad.ini", d.path).code, 2);
  d.write("sw.ini", "[study]\nvariants = rteel+bs\n[sweep]\nvehicle.mass = -1, 0.65\n");
  const auto c = run_command(exe() + " check sw.ini", d.path);
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find("sweep point 0"), std::string::npos) << c.err;
  const auto r = run_command(exe() + " run sw.ini --out o.h5 -q", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(std::filesystem::exists(d.file("o.h5")));
  const auto w =
      run_command(exe() + " run " + smoke() +
                      " --samples 2 --set disturbance.force.amplitude=8 --out w.h5 -q",
                  d.path);
  EXPECT_EQ(w.code, 0);
  EXPECT_NE(w.err.find("warning: 'disturbance.force.amplitude"), std::string::npos)
      << w.err;
}

}  // namespace
}  // namespace quadmc
