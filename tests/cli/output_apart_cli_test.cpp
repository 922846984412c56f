// Outputs that would destroy an input or another output are refused before anything is
// written (issue 38.3, 38.6, 38.13): --junit onto the study, the config, OLD/NEW of diff or
// a part of merge; --out onto a directory, a symbolic link or a FIFO.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <utility>
#include <vector>

#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::slurp;
using test::TempDir;

const char* kTiny =
    "[study]\nname = tiny\nsamples = 4\nseed = 3\nvariants = rteel+asbs2\n"
    "[scenario]\nduration_s = 0.2\n";

struct Study {
  TempDir d;
  Study() {
    d.write("b.ini", kTiny);
    EXPECT_EQ(run_command(exe() + " run b.ini --out f.h5 -q", d.path).code, 0);
  }
};

TEST(OutputApart, JunitOntoAnInputIsRefusedAndTheInputKept) {
  Study s;
  const std::string study = slurp(s.d.file("f.h5")), config = slurp(s.d.file("b.ini"));
  auto r = run_command(exe() + " summarize f.h5 --junit f.h5", s.d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(test::contains(r.err, "--junit 'f.h5' is the study file 'f.h5'")) << r.err;
  r = run_command(exe() + " summarize f.h5 --junit ./f.h5", s.d.path);  // another spelling
  EXPECT_EQ(r.code, 2) << r.err;
  r = run_command(exe() + " run b.ini --out r.h5 --junit r.h5 -q", s.d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(test::contains(r.err, "is the output 'r.h5'")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(s.d.file("r.h5")));
  EXPECT_FALSE(std::filesystem::exists(s.d.file("r.h5.partial")));
  r = run_command(exe() + " run b.ini --out r.h5 --junit b.ini -q", s.d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(test::contains(r.err, "is the config file 'b.ini'")) << r.err;
  ASSERT_EQ(run_command(exe() + " run b.ini --out g.h5 -q --seed 4", s.d.path).code, 0);
  r = run_command(exe() + " diff f.h5 g.h5 --allow-config-change --junit f.h5", s.d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(test::contains(r.err, "is OLD 'f.h5'")) << r.err;
  EXPECT_EQ(slurp(s.d.file("f.h5")), study);
  EXPECT_EQ(slurp(s.d.file("b.ini")), config);
  // A JUnit file of its own is written as before.
  r = run_command(exe() + " summarize f.h5 --junit j.xml", s.d.path);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(test::contains(slurp(s.d.file("j.xml")), "<testsuites")) << slurp(s.d.file("j.xml"));
}

TEST(OutputApart, JunitOntoAMergePartIsRefused) {
  TempDir d;
  d.write("b.ini", kTiny);
  ASSERT_EQ(run_command(exe() + " run b.ini --shard 0/2 --out s0.h5 -q", d.path).code, 0);
  ASSERT_EQ(run_command(exe() + " run b.ini --shard 1/2 --out s1.h5 -q", d.path).code, 0);
  const std::string part = slurp(d.file("s0.h5"));
  const auto r =
      run_command(exe() + " merge s0.h5 s1.h5 --out m.h5 --junit s0.h5", d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(test::contains(r.err, "is the part 's0.h5'")) << r.err;
  EXPECT_EQ(slurp(d.file("s0.h5")), part);
  EXPECT_FALSE(std::filesystem::exists(d.file("m.h5")));
}

TEST(OutputApart, ADirectoryALinkOrAFifoAsOutIsRefusedBeforeTheWork) {
  Study s;
  std::filesystem::create_directory(s.d.file("od"));
  for (const std::string cmd :
       {" simulate b.ini --variant rteel+asbs2 --out od", " export f.h5 --out od"}) {
    const auto r = run_command(exe() + cmd, s.d.path);
    EXPECT_EQ(r.code, 3) << cmd << ": " << r.err;
    EXPECT_TRUE(test::contains(r.err, "cannot write 'od': it is a directory")) << r.err;
    EXPECT_FALSE(std::filesystem::exists(s.d.file("od.partial"))) << cmd;
  }
  s.d.write("victim.txt", "keep me\n");
  std::filesystem::create_symlink("victim.txt", s.d.file("t.csv"));
  auto r = run_command(exe() + " export f.h5 --out t.csv", s.d.path);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(test::contains(r.err, "is a symbolic link")) << r.err;
  EXPECT_TRUE(std::filesystem::is_symlink(s.d.file("t.csv")));
  EXPECT_EQ(slurp(s.d.file("victim.txt")), "keep me\n");
  ASSERT_EQ(::mkfifo(s.d.file("fifo").c_str(), 0600), 0);
  r = run_command(exe() + " simulate b.ini --variant rteel+asbs2 --out fifo", s.d.path);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(test::contains(r.err, "not a regular file")) << r.err;
  struct stat st {};
  ASSERT_EQ(::lstat(s.d.file("fifo").c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));  // the node is still there, not a regular file
}

// Issue 38.1, 38.2: a symbolic or hard link planted as an output's temporary is never
// written through, by any writer; the file it points to is unchanged.
TEST(OutputApart, APlantedLinkAsTheTemporaryIsRefusedByEveryWriter) {
  Study s;
  ASSERT_EQ(run_command(exe() + " run b.ini --shard 0/2 --out p0.h5 -q", s.d.path).code, 0);
  ASSERT_EQ(run_command(exe() + " run b.ini --shard 1/2 --out p1.h5 -q", s.d.path).code, 0);
  s.d.write("victim.txt", "keep me\n");
  const std::string study = slurp(s.d.file("f.h5"));
  const std::vector<std::pair<std::string, std::string>> writers = {
      {"new.h5", " run b.ini --out new.h5 --force -q"},
      {"t.csv", " export f.h5 --out t.csv"},
      {"m.h5", " margin b.ini --parameter vehicle.mass --range 0.5,0.7 --tol 0.1 "
               "--criterion 'failure_rate <= 0.5' --samples 2 --out m.h5 -q"},
      {"g.h5", " merge p0.h5 p1.h5 --out g.h5"},
      {"s.h5", " simulate b.ini --variant rteel+asbs2 --out s.h5 -q"},
      {"j.xml", " summarize f.h5 --junit j.xml"}};
  for (const auto& [out, cmd] : writers) {
    const std::string tmp = s.d.file(out + ".partial");
    std::filesystem::create_symlink("victim.txt", tmp);
    auto r = run_command(exe() + cmd, s.d.path);
    EXPECT_EQ(r.code, 3) << cmd << ": " << r.err;
    EXPECT_TRUE(test::contains(r.err, "is a symbolic link")) << cmd << ": " << r.err;
    EXPECT_TRUE(std::filesystem::is_symlink(tmp)) << cmd;
    EXPECT_FALSE(std::filesystem::exists(s.d.file(out))) << cmd;
    std::filesystem::remove(tmp);
    // A hard link to the study as the temporary: the study would be overwritten.
    std::filesystem::create_hard_link(s.d.file("f.h5"), tmp);
    r = run_command(exe() + cmd, s.d.path);
    EXPECT_NE(r.code, 0) << cmd << ": " << r.err;
    EXPECT_TRUE(test::contains(r.err, "hard links") || test::contains(r.err, "is the study"))
        << cmd << ": " << r.err;
    std::filesystem::remove(tmp);
  }
  EXPECT_EQ(slurp(s.d.file("victim.txt")), "keep me\n");
  EXPECT_EQ(slurp(s.d.file("f.h5")), study);
}

// Issue 38.4: simulate replaces an earlier simulate output, never the config or a study
// without --force.
TEST(OutputApart, SimulateReplacesOnlyItsOwnOutputsWithoutForce) {
  Study s;
  const std::string config = slurp(s.d.file("b.ini")), study = slurp(s.d.file("f.h5"));
  const std::string sim = exe() + " simulate b.ini --variant rteel+asbs2 -q --out ";
  auto r = run_command(sim + "b.ini", s.d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(test::contains(r.err, "is the config file 'b.ini'")) << r.err;
  r = run_command(sim + "f.h5", s.d.path);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(test::contains(r.err, "is not a quadmc simulate output")) << r.err;
  EXPECT_EQ(slurp(s.d.file("b.ini")), config);
  EXPECT_EQ(slurp(s.d.file("f.h5")), study);
  EXPECT_EQ(run_command(sim + "x.h5", s.d.path).code, 0);
  EXPECT_EQ(run_command(sim + "x.h5", s.d.path).code, 0);  // its own output: replaced
  EXPECT_EQ(run_command(sim + "f.h5 --force", s.d.path).code, 0);
  EXPECT_FALSE(std::filesystem::exists(s.d.file("x.h5.partial")));
}

// Issue 38.5: exporting an interrupted study onto its own target would write the CSV's
// temporary over the study.
TEST(OutputApart, ExportOfATemporaryOntoItsTargetIsRefused) {
  TempDir d;
  d.write("b.ini", kTiny);
  ASSERT_EQ(run_command(exe() + " run b.ini --samples 40 --threads 1 --out x.h5 -q "
                                "--debug-stop-after 3",
                        d.path)
                .code,
            130);
  const std::string partial = slurp(d.file("x.h5.partial"));
  const auto r = run_command(exe() + " export x.h5.partial --out x.h5", d.path);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(test::contains(r.err, "is written through its temporary 'x.h5.partial', "
                                    "which is the study file"))
      << r.err;
  EXPECT_EQ(slurp(d.file("x.h5.partial")), partial);
  EXPECT_FALSE(std::filesystem::exists(d.file("x.h5")));
  // Resumable as before.
  EXPECT_EQ(run_command(exe() + " run b.ini --samples 40 --threads 1 --out x.h5 -q --resume",
                        d.path)
                .code,
            0);
}

}  // namespace
}  // namespace quadmc
