// Outputs that cannot be corrupted or lost: a study is written to FILE.partial under an
// exclusive lock and renamed when complete (a second writer is refused, the previous
// FILE stays intact), I/O failures are exit 3 with the system's reason, signals are
// handled from set-up to finish, same-file aliases are refused, margins end, and bad
// input is refused with exit 2.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "quadmc/workflow/study_session.hpp"
#include "support/h5_digest.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::kSmoke;
using test::run_command;
using test::smoke;
using test::TempDir;

bool exists(const std::string& p) { return std::filesystem::exists(p); }

// A study of a few seconds on one thread.
const char* kLong =
    "[study]\nname = long\nsamples = 100\nseed = 3\nvariants = rteel+asbs2, teel+sbs\n"
    "[scenario]\nduration_s = 4\n[sample]\ndisturbance.force.amplitude = uniform(0, 2)\n";

TEST(OutputSafety, SecondWriterIsRefusedAndThePreviousFileStaysIntact) {
  TempDir d;
  d.write("long.ini", kLong);
  ASSERT_EQ(run_command(exe() + " run " + smoke() + " --out s.h5 -q", d.path).code, 0);
  const std::string prior = test::slurp(d.file("s.h5"));
  // Writer A in the background stops itself (SIGSTOP) once it holds the lock on
  // s.h5.partial, while B tries: the test does not depend on A's speed (A used to be
  // stopped from here after the file appeared, and a fast A could finish, or not yet
  // hold the lock, in between).
  const std::string a =
      "(" + exe() +
      " run long.ini --force --out s.h5 -q --threads 1 --debug-signal-at setup-stop &"
      " echo $! > a.pid; wait $!; echo $? > a.code) &";
  ASSERT_EQ(std::system(("cd '" + d.path + "' && " + a).c_str()), 0);
  for (int i = 0; i < 6000 && test::slurp(d.file("a.pid")).empty(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const std::string pid = test::slurp(d.file("a.pid"));
  ASSERT_FALSE(pid.empty());
  // Stopped: state T in /proc/PID/stat.
  const auto stopped = [&] {
    const std::string st = test::slurp("/proc/" + pid.substr(0, pid.find('\n')) + "/stat");
    const auto close = st.rfind(')');
    return close != std::string::npos && close + 2 < st.size() && st[close + 2] == 'T';
  };
  for (int i = 0; i < 6000 && !stopped(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(stopped());
  ASSERT_TRUE(exists(d.file("s.h5.partial")));
  const auto b = run_command(exe() + " run long.ini --force --out s.h5 -q", d.path);
  EXPECT_EQ(b.code, 3) << b.err;
  EXPECT_NE(b.err.find("in use by pid"), std::string::npos) << b.err;
  // Readers of the file being written are told so; the previous file is untouched.
  const auto r = run_command(exe() + " summarize s.h5.partial", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("in use by pid"), std::string::npos) << r.err;
  EXPECT_EQ(test::slurp(d.file("s.h5")), prior);
  EXPECT_EQ(run_command(exe() + " summarize s.h5 -m pos_rms", d.path).code, 0);
  ASSERT_EQ(std::system(("kill -CONT " + pid).c_str()), 0);
  for (int i = 0; i < 60000 && test::slurp(d.file("a.code")).empty(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(test::slurp(d.file("a.code")), "0\n");
  // A's study replaced the previous one, complete and readable.
  EXPECT_FALSE(exists(d.file("s.h5.partial")));
  EXPECT_NE(test::slurp(d.file("s.h5")), prior);
  const auto s = run_command(exe() + " summarize s.h5", d.path);
  EXPECT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.out.find("study long: 100 samples"), std::string::npos) << s.out;
}

TEST(OutputSafety, FullDiskAndFileSizeLimitAreExit3AndKeepThePreviousFile) {
  TempDir d;
  // EFBIG: a file size limit (no root needed); SIGXFSZ must not kill the process.
  ASSERT_EQ(run_command(exe() + " run " + smoke() +
                            " --out s.h5 -q --samples 2 --set study.traces=0",
                        d.path)
                .code,
            0);
  const std::string prior = test::slurp(d.file("s.h5"));
  auto r = run_command("(ulimit -f 400; " + exe() + " run " + smoke() +
                           " --out s.h5 -q --force --samples 400)",
                       d.path);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("H5Dclose"), std::string::npos) << r.err;  // no HDF5 noise
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(test::slurp(d.file("s.h5")), prior);
  // ENOSPC: a tiny tmpfs, where this process may mount one (root).
  const std::string tiny = d.file("tiny");
  std::filesystem::create_directory(tiny);
  if (std::system(
          ("mount -t tmpfs -o size=600k tmpfs '" + tiny + "' 2>/dev/null").c_str()) !=
      0) {
    GTEST_SKIP() << "cannot mount a tmpfs here: ENOSPC not tested";
  }
  std::filesystem::copy_file(d.file("s.h5"), tiny + "/s.h5");
  r = run_command(exe() + " run " + smoke() + " --out tiny/s.h5 -q --force --samples 400",
                  d.path);
  const std::string after = test::slurp(tiny + "/s.h5");
  std::system(("umount '" + tiny + "'").c_str());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(after, prior);
}

// Issue 38.8: a disk that fills up, or a file size limit, ends the run with exit 3
// before the flush that would not fit (a flush that ran out of space half-way left HDF5
// metadata pointing past the end of the file: an unreadable .partial). The .partial keeps
// every row flushed before; copied to a disk with room, --resume finishes the study with
// the datasets of an uninterrupted run.
TEST(OutputSafety, AFullDiskOrSizeLimitKeepsAResumableFileThatFinishesBitForBit) {
  TempDir d;
  const std::string args = " --samples 4000 --set scenario.duration_s=1 --set study.traces=0"
                           " --flush-interval 0 -q";
  ASSERT_EQ(run_command(exe() + " run " + smoke() + args + " --out ref.h5", d.path).code, 0);
  const auto ref = test::dataset_digest(d.file("ref.h5"));
  auto resumed_equals_ref = [&](const std::string& partial, const std::string& name) {
    std::filesystem::copy_file(partial, d.file(name + ".partial"));
    const auto s = run_command(exe() + " summarize " + name + ".partial", d.path);
    EXPECT_EQ(s.code, 2) << s.err;  // readable, and incomplete
    EXPECT_NE(s.err.find("incomplete study"), std::string::npos) << s.err;
    const auto r =
        run_command(exe() + " run " + smoke() + args + " --out " + name + " --resume", d.path);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(test::differing(ref, test::dataset_digest(d.file(name))).empty())
        << name << " resumed differs from the uninterrupted run";
  };
  // A file size limit (no root needed): about half the file fits.
  auto r = run_command("(ulimit -f 1400; " + exe() + " run " + smoke() + args +
                           " --out limited.h5)",
                       d.path);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  ASSERT_TRUE(std::filesystem::exists(d.file("limited.h5.partial")));
  resumed_equals_ref(d.file("limited.h5.partial"), "limited2.h5");
  // A full file system: a 2 MB tmpfs, where this process may mount one (root).
  const std::string tiny = d.file("tiny");
  std::filesystem::create_directory(tiny);
  if (std::system(("mount -t tmpfs -o size=2m tmpfs '" + tiny + "' 2>/dev/null").c_str()) !=
      0) {
    GTEST_SKIP() << "cannot mount a tmpfs here: ENOSPC not tested";
  }
  r = run_command(exe() + " run " + smoke() + args + " --out tiny/s.h5", d.path);
  const bool kept = std::filesystem::exists(tiny + "/s.h5.partial");
  if (kept) std::filesystem::copy_file(tiny + "/s.h5.partial", d.file("full.partial"));
  std::system(("umount '" + tiny + "'").c_str());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  ASSERT_TRUE(kept);
  resumed_equals_ref(d.file("full.partial"), "full.h5");
}

TEST(OutputSafety, SignalsAtSetUpAndFinishEndCleanly) {
  TempDir d;
  ASSERT_EQ(run_command(exe() + " run " + smoke() + " --out ref.h5 -q", d.path).code, 0);
  // At set-up (the file just created): exit 130, nothing left behind.
  auto r = run_command(
      exe() + " run " + smoke() + " --out s.h5 -q --debug-signal-at setup", d.path);
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_NE(r.err.find("interrupted during set-up"), std::string::npos) << r.err;
  EXPECT_FALSE(exists(d.file("s.h5")));
  EXPECT_FALSE(exists(d.file("s.h5.partial")));
  // At set-up of a resume: the unfinished study stays resumable.
  ASSERT_EQ(
      run_command(exe() + " run " + smoke() + " --out p.h5 -q --debug-stop-after 10",
                  d.path)
          .code,
      130);
  r = run_command(
      exe() + " run " + smoke() + " --out p.h5 -q --resume --debug-signal-at setup",
      d.path);
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_TRUE(exists(d.file("p.h5.partial")));
  ASSERT_EQ(
      run_command(exe() + " run " + smoke() + " --out p.h5 -q --resume", d.path).code, 0);
  EXPECT_TRUE(test::differing(test::dataset_digest(d.file("ref.h5")),
                              test::dataset_digest(d.file("p.h5")))
                  .empty());
  // While writing the summaries: they are finished first, the file is complete.
  r = run_command(exe() + " run " + smoke() + " --out f.h5 -q --debug-signal-at finish",
                  d.path);
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_NE(r.err.find("'f.h5' is complete"), std::string::npos) << r.err;
  EXPECT_TRUE(test::differing(test::dataset_digest(d.file("ref.h5")),
                              test::dataset_digest(d.file("f.h5")))
                  .empty());
  EXPECT_EQ(run_command(exe() + " summarize f.h5", d.path).code, 0);
  // A real SIGTERM in the middle of a run: exit 130, resumable (as SIGINT in
  // run_cli_test).
  // A study of minutes; the signal comes 1 s after the file appears (well past set-up).
  d.write("huge.ini",
          "[study]\nname = huge\nsamples = 3000\nseed = 3\nvariants = rteel+asbs2\n"
          "[scenario]\nduration_s = 20\n");
  r = run_command("(" + exe() +
                      " run huge.ini --out l.h5 -q --threads 2 & pid=$!; "
                      "while [ ! -e l.h5.partial ]; do sleep 0.05; done; sleep 1; "
                      "kill -TERM $pid; wait $pid)",
                  d.path);
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_TRUE(exists(d.file("l.h5.partial")));
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
}

TEST(OutputSafety, SameFileAliasesAreRefusedUntouched) {
  TempDir d;
  for (int k = 0; k < 2; ++k)
    ASSERT_EQ(run_command(exe() + " run " + smoke() + " --shard " + std::to_string(k) +
                              "/2 --out s" + std::to_string(k) + ".h5 -q",
                          d.path)
                  .code,
              0);
  const std::string before = test::slurp(d.file("s1.h5"));
  std::filesystem::create_symlink("s1.h5", d.file("link.h5"));
  for (const char* out : {"./s1.h5", "link.h5", "s1.h5"}) {
    const std::string abs_or_rel = out;
    const auto r = run_command(
        exe() + " merge s0.h5 s1.h5 --out " + abs_or_rel + " --force", d.path);
    EXPECT_EQ(r.code, 2) << out << r.err;
    EXPECT_NE(r.err.find("is also the input part"), std::string::npos) << r.err;
  }
  const auto abs = run_command(
      exe() + " merge s0.h5 s1.h5 --out " + d.file("s1.h5") + " --force", d.path);
  EXPECT_EQ(abs.code, 2) << abs.err;
  EXPECT_EQ(test::slurp(d.file("s1.h5")), before);
  // --out naming the config itself.
  d.write("c.ini", test::slurp(kSmoke));
  const std::string cfg = test::slurp(d.file("c.ini"));
  auto r = run_command(exe() + " run c.ini --out ./c.ini --force -q", d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("is the config file"), std::string::npos) << r.err;
  EXPECT_EQ(test::slurp(d.file("c.ini")), cfg);
}

TEST(OutputSafety, MarginWithATinyToleranceEnds) {
  TempDir d;
  // Teel's law fails a 3-sample study somewhere in [0, 40] m/s^2 of force bias: a real
  // bisection, which would never end at tol 1e-300 (the midpoint stops moving).
  const auto r =
      run_command(exe() + " margin " + smoke() +
                      " --parameter disturbance.force.bias --range 0,40 "
                      "--criterion 'failure_rate <= 0.2' --tol 1e-300 --samples 3 "
                      "--set scenario.duration_s=2 --set study.variants=teel+asbs2 "
                      "-q --out m.h5",
                  d.path);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("--tol 1e-300 is below 1e-06 of the range; using 4e-05"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("tol 4e-05"), std::string::npos) << r.out;
  // log2(40 / 4e-5) = 20 bisections after the two ends.
  EXPECT_NE(r.out.find(" 22\n"), std::string::npos) << r.out;
  EXPECT_TRUE(exists(d.file("m.h5")));
  EXPECT_FALSE(exists(d.file("m.h5.partial")));
}

TEST(OutputSafety, BadInputIsRefusedWithExit2) {
  TempDir d;
  struct Case {
    std::string args, needle;
  };
  std::filesystem::create_directory(d.file("dir"));
  d.write("nul.ini", std::string("[scenario]\nduration_s = 1\x00\n", 28));
  const std::string huge(5000, '7');
  const std::vector<Case> cases = {
      {"run " + smoke() +
           " --set scenario.controller_rate_hz=0.5 --set scenario.duration_s=1",
       "scenario.duration_s = 1 violates duration_s >= one control period"},
      {"run " + smoke() + " --set scenario.duration_s=1e-300", "scenario.duration_s"},
      {"run dir --out o.h5", "is a directory"},
      {"check dir", "is a directory"},
      {"run " + smoke() + " --out ''", "--out '' is empty"},
      {"simulate --out ''", "--out '' is empty"},
      {"check nul.ini", "NUL byte (\\0) at column"},
      {"run " + smoke() + " --set vehicle.mass=x" + huge, "...(5001 characters)..."},
      {"run " + smoke() + " --samples 100000000 --out o.h5", "GB of memory"},
  };
  for (const Case& c : cases) {
    const auto r = run_command(exe() + " " + c.args, d.path);
    EXPECT_EQ(r.code, 2) << c.args.substr(0, 80) << "\n" << r.err.substr(0, 300);
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err.substr(0, 400);
    EXPECT_LT(r.err.size(), 600u) << c.args.substr(0, 80);
  }
  EXPECT_FALSE(exists(d.file("o.h5")));
}

// Set-up memory is linear in the samples with a small constant: beyond the result rows
// (kStudyRowBytes each, one per sample and variant) at most 100 bytes per sample with the
// random sampler; lhs adds its permutations, 4 bytes per sampled dimension. Measured as
// the peak resident memory of runs stopped right after set-up (file created, samples
// written, rows allocated) for N0 and N samples with one variant and N with two: the
// second variant costs the rows of N samples, the rest is the per-sample cost. N0 and N
// are both above the 65536-sample block of the samples writer, so fixed buffers cancel.
TEST(OutputSafety, SetUpMemoryPerSampleBeyondTheRowsIsSmall) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory and redzones change the peak";
#else
  TempDir d;
  const auto peak_kb = [&](long samples, const char* sampler, const char* variants) {
    const auto r = run_command("/usr/bin/time -f %M -o rss.txt " + exe() + " run " +
                                   smoke() + " --samples " + std::to_string(samples) +
                                   " --set study.sampler=" + sampler +
                                   " --set study.variants=" + variants +
                                   " --set study.reference=rteel+asbs2 --set "
                                   "study.traces=0 --out m.h5 -q "
                                   "--debug-signal-at setup",
                               d.path);
    EXPECT_EQ(r.code, 130) << r.err;
    // time(1) writes "Command exited with non-zero status 130" first, the peak last.
    std::string t = test::slurp(d.file("rss.txt"));
    while (!t.empty() && t.back() == '\n') t.pop_back();
    return std::stod(t.substr(t.rfind('\n') + 1));
  };
  const long n0 = 100000, n = 400000;
  const char* v1 = "rteel+asbs2";
  const char* v2 = "rteel+asbs2,teel+asbs2";
  const double small = peak_kb(n0, "random", v1), one = peak_kb(n, "random", v1),
               two = peak_kb(n, "random", v2);
  const double row_bytes = (two - one) * 1024 / n;
  const double per_sample = (one - small) * 1024 / (n - n0) - row_bytes;
  // The rows are what kStudyRowBytes says (the memory limit relies on it) ...
  EXPECT_NEAR(row_bytes, static_cast<double>(kStudyRowBytes), 0.1 * kStudyRowBytes);
  // ... and the rest of a sample's set-up is small.
  EXPECT_LE(per_sample, 100.0) << "rows " << row_bytes << " B";
  // lhs: 4 bytes per dimension more (ci_smoke samples 16 scalar dimensions).
  const double lhs = (peak_kb(n, "lhs", v1) - peak_kb(n0, "lhs", v1)) * 1024 / (n - n0) -
                     row_bytes - per_sample;
  EXPECT_NEAR(lhs, 4.0 * 16, 8.0);
  RecordProperty("set_up_bytes_per_sample_beyond_rows", std::to_string(per_sample));
  RecordProperty("lhs_bytes_per_sample", std::to_string(lhs));
#endif
}

}  // namespace
}  // namespace quadmc
