// Command-line hygiene (issue 37.5): no abbreviated options, exit code 5 in the help, a
// resume error names the file the user gave, suggestions for unit suffixes, bare keys,
// `--set KEY VALUE` and metric typos in --require, one warning per replaced key.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

const char* kTiny =
    "[study]\nname = tiny\nsamples = 2\nseed = 3\nvariants = rteel+asbs2\n"
    "[scenario]\nduration_s = 0.2\n";

TEST(CliHygiene, AnAbbreviatedOptionIsRefusedNamingTheOptionMeant) {
  TempDir d;
  d.write("s.ini", kTiny);
  auto r = run_command(exe() + " run s.ini --sample 10 --out y.h5", d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(test::contains(r.err, "unknown option '--sample'")) << r.err;
  EXPECT_TRUE(test::contains(r.err, "did you mean '--samples'?")) << r.err;
  EXPECT_TRUE(test::contains(r.err, "not abbreviated")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("y.h5")));
  EXPECT_FALSE(std::filesystem::exists(d.file("y.h5.partial")));
  // Every one of these used to be accepted as a prefix.
  for (const char* opt : {"--thr 1", "--ou x.h5", "--qui", "--samp=2"}) {
    r = run_command(exe() + " run s.ini --out z.h5 " + opt, d.path);
    EXPECT_EQ(r.code, 2) << opt << ": " << r.err;
    EXPECT_TRUE(test::contains(r.err, "not abbreviated")) << opt << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(d.file("x.h5")));
  // A typo that is no prefix gets the nearest name.
  r = run_command(exe() + " summarize x.h5 --metrik pos_rms", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(test::contains(r.err, "did you mean '--metric'?")) << r.err;
  // The whole names still work.
  r = run_command(exe() + " run s.ini --samples 2 --threads 1 --out w.h5 --quiet", d.path);
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(CliHygiene, TheHelpListsExitCodeFive) {
  TempDir d;
  const auto r = run_command(exe() + " --help", d.path);
  EXPECT_EQ(r.code, 0);
  const std::string all = r.out + r.err;
  EXPECT_TRUE(test::contains(all, "5 a robustness criterion failed")) << all;
  EXPECT_TRUE(test::contains(all, "130 interrupted")) << all;
}

TEST(CliHygiene, AResumeOfAnotherStudysFileNamesThatFileNotItsTemporary) {
  TempDir d;
  d.write("a.ini", kTiny);
  d.write("b.ini", std::string(kTiny) + "[vehicle]\nmass = 0.7\n");
  ASSERT_EQ(run_command(exe() + " run a.ini --out my.h5 -q", d.path).code, 0);
  std::filesystem::copy_file(d.file("my.h5"), d.file("m2.h5"));
  const std::string before = test::slurp(d.file("m2.h5"));
  const auto r = run_command(exe() + " run b.ini --out m2.h5 --resume -q", d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(test::contains(r.err, "--resume: 'm2.h5' was written by a different config")) << r.err;
  EXPECT_FALSE(test::contains(r.err, ".partial")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("m2.h5.partial")));
  EXPECT_EQ(test::slurp(d.file("m2.h5")), before);  // untouched
}

TEST(CliHygiene, SetSuggestsTheUnitSuffixTheSectionAndTheEqualsSign) {
  TempDir d;
  d.write("s.ini", kTiny);
  auto r = run_command(exe() + " check s.ini --set wind.w20=8", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(test::contains(r.err, "did you mean 'wind.w20_m_s'?")) << r.err;
  r = run_command(exe() + " check s.ini --set w20_m_s=8", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(test::contains(r.err, "must be section.key; did you mean 'wind.w20_m_s'?")) << r.err;
  r = run_command(exe() + " check s.ini --set wind.w20_m_s 8", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(test::contains(r.err, "write --set wind.w20_m_s=8")) << r.err;
  // The form suggested is accepted (with the wind turbulence needs).
  d.write("w.ini", std::string(kTiny) + "[wind]\nmean_m_s = 5, 0, 0\ndrag_kg_s = 0.25, 0.25, 0.1\n");
  r = run_command(exe() + " check w.ini --set wind.w20_m_s=8", d.path);
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(CliHygiene, AMetricTypoInRequireGetsASuggestion) {
  TempDir d;
  d.write("s.ini", kTiny);
  const auto r = run_command(
      exe() + " run s.ini --out r.h5 -q --require 'rteel+asbs2: p95(pos_rm) <= 1'", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(test::contains(r.err, "did you mean 'pos_rms'?")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("r.h5")));
}

TEST(CliHygiene, AKeyReplacedByASampledVectorIsWarnedOnce) {
  TempDir d;
  d.write("s.ini", std::string(kTiny) + "[sample]\ndisturbance.force.amplitude = uniform(0, 2)\n");
  const auto r = run_command(
      exe() + " run s.ini --out r.h5 --set disturbance.force.amplitude=8", d.path);
  EXPECT_EQ(r.code, 0) << r.err;
  std::size_t n = 0;
  for (std::size_t at = r.err.find("has no effect"); at != std::string::npos;
       at = r.err.find("has no effect", at + 1))
    ++n;
  EXPECT_EQ(n, 1u) << r.err;
  EXPECT_TRUE(test::contains(r.err, "'disturbance.force.amplitude' (--set) has no effect")) << r.err;
}

TEST(CliHygiene, CheckSaysWhatItCannotBoundUnderTurbulence) {
  TempDir d;
  d.write("w.ini", std::string(kTiny) +
                       "[wind]\nmean_m_s = 5, 0, 0\ndrag_kg_s = 0.25, 0.25, 0.1\n"
                       "w20_m_s = 8\n");
  auto r = run_command(exe() + " check w.ini", d.path);
  EXPECT_TRUE(test::contains(r.out, "from [disturbance] only; not covered: the rotor drag in the wind "
                         "(Dryden turbulence"))
      << r.out << r.err;
  // Without wind and drag the bound is the whole story: no caveat.
  d.write("c.ini", kTiny);
  r = run_command(exe() + " check c.ini", d.path);
  EXPECT_TRUE(test::contains(r.out, "(disturbance bound D = ")) << r.out;
  EXPECT_FALSE(test::contains(r.out, "not covered")) << r.out;
}

// Issue 38.17: numbers in messages do not overflow, and the keys blamed are the ones at
// fault.
TEST(CliHygiene, MessagesNameHugeCountsAndTinyNumbersAsTheyAre) {
  TempDir d;
  std::string grid = std::string(kTiny) + "[sweep]\n";
  for (const char* k : {"vehicle.mass", "vehicle.inertia_xx", "vehicle.inertia_yy",
                        "vehicle.inertia_zz", "disturbance.force.amplitude_x",
                        "disturbance.force.amplitude_y"})
    grid += std::string(k) + " = linspace(0.5, 1, 10000)\n";
  d.write("g.ini", grid);
  auto r = run_command(exe() + " check g.ini", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(test::contains(r.err, "the [sweep] grid has 1e+24 points (more than 100000)")) << r.err;
  d.write("s.ini", kTiny);
  r = run_command(exe() + " check s.ini --set vehicle.mass=1e-320", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(test::contains(r.err, "'1e-320' is below the smallest normal double")) << r.err;
  r = run_command(exe() + " check s.ini --set vehicle.mass=1e999", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(test::contains(r.err, "'1e999' is beyond the largest double")) << r.err;
  r = run_command(exe() + " check s.ini --set scenario.controller_rate_hz=1e308", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(test::contains(r.err, "with scenario.controller_rate_hz = 1e+308 is ")) << r.err;
}

// Issue 38.19: a repeated key is refused at its second line, naming both lines.
TEST(CliHygiene, AKeyGivenTwiceIsRefusedAtItsSecondLine) {
  TempDir d;
  std::string text = "[study]\nname = a\nsamples = 2\nname = b\n";
  for (int i = 0; i < 100000; ++i) text += "name = c\n";
  d.write("dup.ini", text);
  const auto r = run_command(exe() + " check dup.ini", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(test::contains(r.err, "key 'study.name' is given twice (lines 2 and 4)")) << r.err;
}

// Issue 38.15: the printed resume command is one a shell runs as printed (`*`, `<` and
// quotes in a --require are quoted).
TEST(CliHygiene, ThePrintedResumeCommandIsSafeToPaste) {
  TempDir d;
  d.write("s.ini", kTiny);
  const auto r = run_command(exe() + " run s.ini --samples 40 --threads 1 --out \"it's.h5\" -q "
                             "--require '*:failure_rate<=0.5' --debug-stop-after 3",
                             d.path);
  ASSERT_EQ(r.code, 130) << r.err;
  const std::string cmd = test::printed_resume_command(r.err);
  ASSERT_FALSE(cmd.empty()) << r.err;
  EXPECT_TRUE(test::contains(cmd, "'*:failure_rate<=0.5'")) << cmd;
  const auto again = run_command(cmd, d.path);
  EXPECT_EQ(again.code, 0) << cmd << "\n" << again.err;
  EXPECT_TRUE(std::filesystem::exists(d.file("it's.h5"))) << cmd;
  EXPECT_FALSE(std::filesystem::exists(d.file("=0.5"))) << "a redirection ran: " << cmd;
}

// Issue 38.16: summarize of the temporary suggests resuming the real target.
TEST(CliHygiene, SummarizeOfATemporarySuggestsTheRealTarget) {
  TempDir d;
  d.write("s.ini", kTiny);
  ASSERT_EQ(run_command(exe() + " run s.ini --samples 40 --threads 1 --out x.h5 -q --debug-stop-after 3",
                        d.path)
                .code,
            130);
  const auto r = run_command(exe() + " summarize x.h5.partial", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(test::contains(r.err, "--resume --out x.h5")) << r.err;
  EXPECT_FALSE(test::contains(r.err, "--out x.h5.partial")) << r.err;
}

// Issue 38.12: a [sample] distribution whose every draw is invalid is refused before the
// run (exit 2, nothing written); one with some valid draws runs and warns as before.
TEST(CliHygiene, ADistributionWithNoValidDrawIsRefusedBeforeTheRun) {
  TempDir d;
  for (const char* dist : {"fixed(-1)", "lognormal(0, 1e308)", "truncnormal(0, 1e-300, 1, 2)"}) {
    d.write("s.ini", std::string(kTiny) + "[sample]\nvehicle.mass = " + dist + "\n");
    const auto r = run_command(exe() + " run s.ini --out r.h5 -q", d.path);
    EXPECT_EQ(r.code, 2) << dist << ": " << r.err;
    EXPECT_TRUE(test::contains(r.err, "sampled cases is invalid")) << dist << ": " << r.err;
    EXPECT_TRUE(test::contains(r.err, std::string("vehicle.mass = ") + dist)) << r.err;
    EXPECT_FALSE(std::filesystem::exists(d.file("r.h5"))) << dist;
    EXPECT_FALSE(std::filesystem::exists(d.file("r.h5.partial"))) << dist;
  }
  d.write("s.ini", std::string(kTiny) + "[sample]\nvehicle.mass = uniform(-1, 1)\n");
  const auto r = run_command(exe() + " run s.ini --samples 20 --out r.h5 -q", d.path);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(test::contains(r.err, "sampled cases are invalid")) << r.err;
}

// Issue 38.10: one rule for the text inputs: at most a limit read, from a file or a
// stream; /dev/zero is refused at once instead of read without bound.
TEST(CliHygiene, AnUnboundedOrHugeConfigIsRefusedAtItsLimit) {
  TempDir d;
  auto r = run_command(exe() + " run /dev/zero --out z.h5", d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(test::contains(r.err, "config file '/dev/zero' is larger than 16 MiB")) << r.err;
  d.write("big.ini", std::string(kTiny) + std::string(17u << 20, ';') + "\n");
  r = run_command(exe() + " check big.ini", d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(test::contains(r.err, "is larger than 16 MiB")) << r.err;
  // A stream within the limit is read as before (process substitution, a pipe).
  d.write("s.ini", kTiny);
  r = run_command("cat s.ini | " + exe() + " check /dev/stdin", d.path);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("z.h5")));
}

// Issue 38.18: a file that is not HDF5 is bad input (exit 2) for every reader.
TEST(CliHygiene, ANonHdf5InputIsExitTwoForEveryReader) {
  TempDir d;
  d.write("bad.h5", "garbage\n");
  d.write("s.ini", kTiny);
  ASSERT_EQ(run_command(exe() + " run s.ini --out ok.h5 -q", d.path).code, 0);
  for (const std::string cmd : {" diff bad.h5 ok.h5", " diff ok.h5 bad.h5", " summarize bad.h5",
                                " export bad.h5", " merge bad.h5 ok.h5 --out m.h5"}) {
    const auto r = run_command(exe() + cmd, d.path);
    EXPECT_EQ(r.code, 2) << cmd << ": " << r.err;
    EXPECT_TRUE(test::contains(r.err, "bad.h5")) << cmd << ": " << r.err;
  }
}

// Issue 38.11: the traces count in the up-front memory estimate, against the machine's
// memory or the address-space limit: refused with the number before any simulation,
// instead of rows ending status error std::bad_alloc.
TEST(CliHygiene, TracesThatCannotFitAreRefusedUpFront) {
  if (test::kSanitized) GTEST_SKIP() << "AddressSanitizer needs an unlimited address space";
  TempDir d;
  d.write("s.ini", kTiny);
  const auto r = run_command(
      "(ulimit -v 6000000; " + exe() +
          " run s.ini --samples 64 --set study.traces=64 --set scenario.duration_s=5 "
          "--set scenario.controller_rate_hz=1e5 --out t.h5 -q)",
      d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(test::contains(r.err, "study.traces = 64 traced samples")) << r.err;
  EXPECT_TRUE(test::contains(r.err, "this process may use")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("t.h5.partial")));
  // Traces that fit run as before.
  EXPECT_EQ(run_command("(ulimit -v 6000000; " + exe() +
                            " run s.ini --samples 4 --set study.traces=2 --out u.h5 -q)",
                        d.path)
                .code,
            0);
}

// Issue 38.9: a damaged study file gives exit 2 naming it in every reader, never a crash
// (HDF5 itself crashes on some damage: every object is read in a forked probe first).
// The damage: 16 bytes flipped at offsets through the file; every reader must end with 0,
// 2 or 5 (a damage the readers do not see), never by a signal.
TEST(CliHygiene, ADamagedStudyFileNeverCrashesAReader) {
  TempDir d;
  d.write("s.ini", "[study]\nname = dmg\nsamples = 6\nseed = 3\nvariants = rteel+asbs2, pid\n"
                   "[scenario]\nduration_s = 0.2\n[sample]\nvehicle.mass = uniform(-1, 1)\n");
  ASSERT_EQ(run_command(exe() + " run s.ini --out ok.h5 -q", d.path).code, 0);
  const std::string good = test::slurp(d.file("ok.h5"));
  int damaged_refused = 0;
  // Densely where this file keeps its global heap (the message strings: HDF5's crashes
  // cluster there), sparsely elsewhere; fewer offsets under AddressSanitizer.
  std::vector<std::size_t> offsets;
  for (std::size_t off = 5000; off < 7000 && off < good.size(); off += 97) offsets.push_back(off);
  for (std::size_t off = 0; off < good.size(); off += 9973) offsets.push_back(off);
  if (test::kSanitized) offsets.resize(std::min<std::size_t>(offsets.size(), 8));
  for (const std::size_t off : offsets) {
    std::string bad = good;
    for (std::size_t k = off; k < std::min(bad.size(), off + 16); ++k) bad[k] ^= '\xa5';
    d.write("bad.h5", bad);
    for (const std::string cmd : {" summarize bad.h5", " export bad.h5 --out b.csv",
                                  " merge bad.h5 --out m.h5", " diff ok.h5 bad.h5"}) {
      const auto r = run_command(exe() + cmd, d.path);
      EXPECT_TRUE(r.code == 0 || r.code == 2 || r.code == 5)
          << cmd << " at offset " << off << ": exit " << r.code << "\n" << r.err;
      if (test::contains(r.err, "'bad.h5' is damaged")) ++damaged_refused;
      std::filesystem::remove(d.file("m.h5"));
      std::filesystem::remove(d.file("b.csv"));
    }
  }
  // At this spacing some damage crashes HDF5 (found at 5820 and 29682 of such a file).
  if (!test::kSanitized) EXPECT_GT(damaged_refused, 0);
}

}  // namespace
}  // namespace quadmc
