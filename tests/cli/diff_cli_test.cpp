// `quadmc diff OLD NEW`: a study against itself flags nothing (exit 0); against the same
// study with degraded gains the metrics of the laws that use them are flagged (exit 5)
// while the law that does not use them is unchanged; a different config is refused
// (exit 2) naming the line; more failures are flagged as a failure-rate change.

#include <gtest/gtest.h>

#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::smoke;
using test::TempDir;

class DiffCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(run_command(exe() + " run " + smoke() + " -q --out old.h5", d.path).code,
              0);
  }
  TempDir d;
};

TEST_F(DiffCli, AStudyAgainstItselfFlagsNothing) {
  const auto r = run_command(exe() + " diff old.h5 old.h5 --junit j.xml", d.path);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("0 of 9 compared quantities worse"), std::string::npos) << r.out;
  EXPECT_NE(test::slurp(d.file("j.xml")).find("tests=\"9\" failures=\"0\""),
            std::string::npos);
}

TEST_F(DiffCli, DegradedSlidingGainsAreFlagged) {
  // The robust law's sliding magnitudes K halved on every level.
  ASSERT_EQ(run_command(exe() + " run " + smoke() +
                            " -q --out new.h5 --set gains.translational.K=0.25,0.15,0.75",
                        d.path)
                .code,
            5);  // ci_smoke's own p95(pos_rms) <= 0.5 criterion catches it too
  auto r = run_command(exe() + " diff old.h5 new.h5", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("old vs new: 'K = 0.5, 0.3, 1.5' vs 'K = 0.25, 0.15, 0.75'"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--allow-config-change"), std::string::npos) << r.err;

  r = run_command(exe() + " diff old.h5 new.h5 --allow-config-change --junit j.xml",
                  d.path);
  EXPECT_EQ(r.code, 5) << r.err;
  // The lines docs/howto/ci.md quotes.
  EXPECT_NE(r.out.find("WORSE  rteel+asbs2  pos_rms       12  0.0267   0.07788  0.04062 "
                       "[0.01886, 0.1364]  0.0004883"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("configs differ (old vs new): 'K = 0.5, 0.3, 1.5' vs 'K = 0.25, "
                       "0.15, 0.75'"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("WORSE  rteel+sbs    pos_rms"), std::string::npos) << r.out;
  // Teel's law has no sliding terms: bit-identical, a zero change, not flagged.
  EXPECT_NE(
      r.out.find("ok     teel+asbs2   pos_rms       12  0.3208   0.3208   0 [0, 0]"),
      std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("4 of 9 compared quantities worse"), std::string::npos) << r.out;
  const std::string x = test::slurp(d.file("j.xml"));
  EXPECT_NE(x.find("tests=\"9\" failures=\"4\""), std::string::npos) << x;
  // A tolerance wider than the change: nothing flagged.
  r = run_command(exe() + " diff old.h5 new.h5 --allow-config-change --tolerance 100",
                  d.path);
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST_F(DiffCli, MoreFailuresAreAFailureRateRegression) {
  ASSERT_EQ(run_command(
                exe() + " run " + smoke() + " -q --out new.h5 --set fail.position_m=0.5",
                d.path)
                .code,
            5);  // ci_smoke's own failure_rate criterion fails too
  const auto r = run_command(exe() + " diff old.h5 new.h5 --allow-config-change", d.path);
  EXPECT_EQ(r.code, 5);
  // 6 of 12 newly failed: change 0.5, exact McNemar p = 2 / 2^6.
  EXPECT_NE(r.out.find("WORSE  teel+asbs2   failure_rate  12  0        0.5      0.5 ["),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("0.03125"), std::string::npos) << r.out;
}

TEST_F(DiffCli, OtherSamplesAreRefusedEvenWithAllowConfigChange) {
  ASSERT_EQ(
      run_command(exe() + " run " + smoke() + " -q --out new.h5 --samples 6", d.path)
          .code,
      0);
  const auto r = run_command(exe() + " diff old.h5 new.h5 --allow-config-change", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not the same sampled cases: study.samples 12 vs 6"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(run_command(exe() + " diff old.h5 missing.h5", d.path).code, 2);
  EXPECT_EQ(run_command(exe() + " diff old.h5 old.h5 --metric pos_rmss", d.path).code, 2);
}

}  // namespace
}  // namespace quadmc
