// Criteria on a study (`[criteria]`, `--require`): a failed criterion exits 5 from `run`,
// `summarize` and `merge`; the JUnit file counts what the console shows; criteria survive
// --resume, shards + merge and MPI.

#include <gtest/gtest.h>

#include <regex>

#include "io/h5.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::smoke;
using test::TempDir;

// With fail.position_m = 0.5 Teel's law (teel+asbs2) diverges on 6 of ci_smoke's 12
// samples, the robust law on none.
const std::string kHalf = " --set fail.position_m=0.5 ";
const std::string kStrict = " --require '*: failure_rate <= 0.05' ";

// ci_smoke without its own [criteria] (the last section), as "s.ini" in `d`: the tests
// count exactly the criteria they give.
std::string plain_smoke(const TempDir& d) {
  const std::string text = test::slurp(test::kSmoke);
  d.write("s.ini", text.substr(0, text.find("[criteria]")));
  return "s.ini";
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST(CriteriaCli, ALawFailingHalfTheCasesExits5OnlyWithTheCriterion) {
  TempDir d;
  auto r =
      run_command(exe() + " run " + plain_smoke(d) + kHalf + " -q --out a.h5", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("criteria"), std::string::npos) << r.out;  // none: no table
  r = run_command(exe() + " summarize a.h5", d.path);
  ASSERT_NE(r.out.find("teel+asbs2          12      6        6"), std::string::npos)
      << r.out;

  r = run_command(
      exe() + " run " + plain_smoke(d) + kHalf + kStrict + "-q --out b.h5 --junit j.xml",
      d.path);
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_NE(r.out.find("criteria: 2 of 3 hold"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAIL teel+asbs2  failure_rate <= 0.05 0.5 [0.2538, 0.7462] n=12"),
            std::string::npos)
      << r.out;
  EXPECT_TRUE(std::filesystem::exists(d.file("b.h5")));  // the study itself is complete

  // The JUnit file: the usual elements, and the console's pass/fail counts.
  const std::string x = test::slurp(d.file("j.xml"));
  EXPECT_EQ(x.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites ", 0), 0u)
      << x;
  EXPECT_NE(x.find("<testsuite name=\"quadmc.ci_smoke\" tests=\"3\" failures=\"1\""),
            std::string::npos)
      << x;
  EXPECT_EQ(count(x, "<testcase "), 3);
  EXPECT_EQ(count(x, "</testcase>"), 3);
  EXPECT_EQ(count(x, "<failure "), count(r.out, " FAIL "));
  EXPECT_EQ(count(x, "<testcase ") - count(x, "<failure "), count(r.out, " pass "));
  EXPECT_NE(x.find("classname=\"quadmc.ci_smoke.teel+asbs2\" name=\"failure_rate &lt;= "
                   "0.05\">\n      <failure message=\"value 0.5 [0.2538, 0.7462], n=12"),
            std::string::npos)
      << x;
  EXPECT_EQ(x.substr(x.size() - 14), "</testsuites>\n");

  // The criteria are stored in the file and evaluated again by summarize (exit 5 too).
  {
    h5::File f = h5::File::open(d.file("b.h5"), false);
    const H5::DataSet c = f.root().openDataSet("criteria");
    EXPECT_EQ(h5::get_attr_uint64(c, "n_criteria"), 3u);
    EXPECT_EQ(h5::get_attr_uint64(c, "n_failed"), 1u);
  }
  r = run_command(exe() + " summarize b.h5", d.path);
  EXPECT_EQ(r.code, 5);
  EXPECT_NE(r.out.find("criteria: 2 of 3 hold"), std::string::npos) << r.out;
  // summarize --require on the file without criteria.
  r = run_command(exe() + " summarize a.h5" + kStrict, d.path);
  EXPECT_EQ(r.code, 5);
  r = run_command(exe() + " summarize a.h5 --require 'rteel+asbs2: failure_rate <= 0.05'",
                  d.path);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("criteria: 1 of 1 hold"), std::string::npos) << r.out;
}

TEST(CriteriaCli, CriteriaFromTheIniFileAndPairedForms) {
  TempDir d;
  plain_smoke(d);
  d.write("c.ini",
          test::slurp(d.file("s.ini")) +
              "\n[criteria]\nrteel+asbs2 = median_diff(pos_rms, teel+asbs2) < 0, "
              "win_rate(pos_rms, teel+asbs2) >= 0.9\n* = failure_rate <= 0.6\n");
  const auto r = run_command(exe() + " run c.ini" + kHalf + "-q --out c.h5", d.path);
  EXPECT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("criteria: 5 of 5 hold"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pass rteel+asbs2 win_rate(pos_rms, teel+asbs2) >= 0.9"),
            std::string::npos)
      << r.out;
  // A bad criterion is refused before anything runs, naming file and line.
  d.write("bad.ini",
          test::slurp(d.file("s.ini")) + "\n[criteria]\nteel+asbs3 = failure_rate < 1\n");
  const auto b = run_command(exe() + " run bad.ini -q --out bad.h5", d.path);
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("'teel+asbs3' is not a study variant; did you mean 'teel+asbs2'?"),
            std::string::npos)
      << b.err;
  EXPECT_NE(b.err.find("bad.ini:"), std::string::npos) << b.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("bad.h5")));
  const auto q =
      run_command(exe() + " run " + test::smoke() + " --require 'failure_rate'", d.path);
  EXPECT_EQ(q.code, 2);
  EXPECT_NE(q.err.find("expected 'VARIANT: EXPR'"), std::string::npos) << q.err;
}

TEST(CriteriaCli, CriteriaSurviveResumeShardsAndMerge) {
  TempDir d;
  // Interrupted, then resumed with the criterion given only on the resume.
  auto r = run_command(exe() + " run " + plain_smoke(d) + kHalf +
                           "-q --out r.h5 --threads 1 --debug-stop-after 5",
                       d.path);
  ASSERT_EQ(r.code, 130) << r.err;
  r = run_command(
      exe() + " run " + plain_smoke(d) + kHalf + kStrict + "-q --out r.h5 --resume",
      d.path);
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_NE(r.out.find("criteria: 2 of 3 hold"), std::string::npos) << r.out;
  EXPECT_EQ(run_command(exe() + " summarize r.h5", d.path).code, 5);

  // Shards do not evaluate (they hold part of the samples); merge does.
  for (int k = 0; k < 2; ++k) {
    r = run_command(exe() + " run " + plain_smoke(d) + kHalf + kStrict + "-q --shard " +
                        std::to_string(k) + "/2 --out s" + std::to_string(k) + ".h5",
                    d.path);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out.find("criteria:"), std::string::npos) << r.out;
  }
  r = run_command(exe() + " merge s0.h5 s1.h5 --out m.h5 --junit m.xml", d.path);
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_NE(r.out.find("criteria: 2 of 3 hold"), std::string::npos) << r.out;
  EXPECT_NE(test::slurp(d.file("m.xml")).find("failures=\"1\""), std::string::npos);
  r = run_command(exe() + " merge s0.h5 s1.h5 --out m2.h5", d.path);
  EXPECT_EQ(r.code, 5);
}

// docs/howto/ci.md: ci_smoke's own criteria hold on main.
TEST(CriteriaCli, CiSmokeCriteriaHoldAsTheReadmeSays) {
  TempDir d;
  const auto r =
      run_command(exe() + " run " + smoke() + " -q --out r.h5 --junit r.xml", d.path);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("criteria: 5 of 5 hold"), std::string::npos) << r.out;
  EXPECT_NE(test::slurp(d.file("r.xml")).find("tests=\"5\" failures=\"0\""),
            std::string::npos);
  EXPECT_EQ(
      run_command(exe() + " summarize r.h5 --require 'teel+asbs2: failure_rate <= 0'",
                  d.path)
          .code,
      0);
}

TEST(CriteriaCli, MpiRunEvaluatesTheCriteria) {
#ifndef QUADMC_MPIEXEC
  GTEST_SKIP() << "quadmc was built without MPI";
#else
  TempDir d;
  const std::string mpirun =
      std::string("'") + QUADMC_MPIEXEC + "' --allow-run-as-root --oversubscribe -np 2 ";
  const auto r = run_command(
      mpirun + exe() + " run " + plain_smoke(d) + kHalf + kStrict + "--out p.h5", d.path);
  EXPECT_EQ(r.code, 5) << r.out << r.err;
  EXPECT_EQ(count(r.out, "criteria: 2 of 3 hold"), 1) << r.out;  // rank 0 only
#endif
}

}  // namespace
}  // namespace quadmc
