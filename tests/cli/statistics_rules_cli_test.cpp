// Issue 36: the rules behind the printed statistics, on the reproducers.
// - A failure ranks worst in the metric's own direction (r33_min: higher is better).
// - A metric the reference does not have (gain_final of pid) is "n/a": no p, no family.
// - Holm's family is named, and `--holm study` adjusts over every printed test.
// - One win rate: the win_rate criterion equals the headline's win.
// - `diff`: an empty metric row is "n/a"; the failure-rate row is flagged either way on
//   one basis (Newcombe interval and exact McNemar p).

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

const std::string kDefault = "'" + std::string(QUADMC_SOURCE_DIR) + "/experiments/default.ini'";

// CSV of `summarize --csv` as rows of column -> value, keyed by "variant/metric".
std::map<std::string, std::map<std::string, std::string>> parse_csv(const std::string& s) {
  std::istringstream in(s);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  {
    std::stringstream h(line);
    std::string c;
    while (std::getline(h, c, ',')) head.push_back(c);
  }
  std::map<std::string, std::map<std::string, std::string>> out;
  while (std::getline(in, line)) {
    std::stringstream l(line);
    std::string c;
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; std::getline(l, c, ','); ++k)
      if (k < head.size()) row[head[k]] = c;
    out[row["variant"] + "/" + row["metric"]] = row;
  }
  return out;
}

double num(const std::string& s) { return std::stod(s); }

// The reproducer: teel+sbs fails in 46 pairs where pid survives.
class StatisticsRules : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir = new TempDir;
    // Under the sanitizers (each test its own process, each study ~10x slower) the rules
    // are checked on 20 of the 200 cases; the reproducer's numbers need all 200.
    const std::string samples = test::kSanitized ? " --set study.samples=20" : "";
    const auto r = run_command(
        exe() + " run " + kDefault +
            " -q --set study.variants=teel+sbs,pid,rteel+asbs2 --set study.reference=pid"
            " --set fail.position_m=1.4 --set study.traces=0 --out flat.h5" + samples,
        dir->path);
    ASSERT_EQ(r.code, 0) << r.err;
    if (test::kSanitized) return;
    // The same with pid's velocity-derivative filter at 30 Hz, as before issue 36.6: the
    // runs the independent computation used.
    const auto r30 = run_command(
        exe() + " run " + kDefault +
            " -q --set study.variants=teel+sbs,pid,rteel+asbs2 --set study.reference=pid"
            " --set fail.position_m=1.4 --set study.traces=0"
            " --set gains.pid.veld_lp_hz=30 --out flat30.h5",
        dir->path);
    ASSERT_EQ(r30.code, 0) << r30.err;
  }
  static void TearDownTestSuite() {
    delete dir;
    dir = nullptr;
  }
  static TempDir* dir;
};
TempDir* StatisticsRules::dir = nullptr;

TEST_F(StatisticsRules, AFailureRanksWorstOnAHigherIsBetterMetric) {
  if (test::kSanitized) GTEST_SKIP() << "the reproducer's numbers need the 200-case study";
  const auto r =
      run_command(exe() + " summarize flat30.h5 --metric r33_min --csv", dir->path);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = parse_csv(r.out);
  const auto& t = rows.at("teel+sbs/r33_min");
  // Independent computation (the issue, scipy): -0.00439 [-0.00875, -0.00252], p 8.9e-9;
  // before, +0.00228 [0.00093, 0.00568], win 0.39, p 1.4e-4 called it better.
  EXPECT_NEAR(num(t.at("hl_shift")), -0.00439, 0.000005);
  EXPECT_NEAR(num(t.at("hl_ci_lo")), -0.00875, 0.000005);
  EXPECT_NEAR(num(t.at("hl_ci_hi")), -0.00252, 0.000005);
  EXPECT_NEAR(num(t.at("worst_rank_p")), 8.9e-9, 0.05e-9);
  EXPECT_LT(num(t.at("win_rate_all")), 0.5);  // "variant better" is the minority
  // With PX4's 5 Hz filter (the default now) the verdict is the same.
  const auto now = parse_csv(
      run_command(exe() + " summarize flat.h5 --metric r33_min --csv", dir->path).out);
  EXPECT_LT(num(now.at("teel+sbs/r33_min").at("hl_ci_hi")), 0.0);
  const auto text = run_command(exe() + " summarize flat.h5 --metric r33_min", dir->path);
  EXPECT_NE(text.out.find("r33_min [1] (higher is better)"), std::string::npos) << text.out;
  // The stored declaration.
  const auto list = run_command(exe() + " list", dir->path);
  EXPECT_NE(list.out.find("r33_min          1          higher"), std::string::npos)
      << list.out;
  EXPECT_NE(list.out.find("pos_rms          m          lower"), std::string::npos);
}

TEST_F(StatisticsRules, AMetricThePidReferenceDoesNotHaveIsNotApplicable) {
  auto r = run_command(exe() + " summarize flat.h5 --metric gain_final_x --csv", dir->path);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = parse_csv(r.out);
  const auto& a = rows.at("rteel+asbs2/gain_final_x");
  EXPECT_EQ(a.at("n_all"), "0");
  EXPECT_EQ(a.at("worst_rank_p"), "nan");  // before: -inf [-inf, -inf], p 0.020 on 6 pairs
  r = run_command(exe() + " summarize flat.h5 --metric gain_final_x", dir->path);
  ASSERT_EQ(r.code, 0) << r.err;
  // Both rows n/a, and the headline family has no test in it.
  EXPECT_NE(r.out.find("Holm over the 0 tests of this table"), std::string::npos) << r.out;
  std::size_t na = 0;
  for (std::size_t at = r.out.find(" n/a "); at != std::string::npos;
       at = r.out.find(" n/a ", at + 1))
    ++na;
  EXPECT_GE(na, 2u) << r.out;
}

TEST_F(StatisticsRules, HolmNamesItsFamilyAndCanCoverTheStudy) {
  const auto table = run_command(exe() + " summarize flat.h5 --csv", dir->path);
  auto r = run_command(exe() + " summarize flat.h5", dir->path);
  ASSERT_EQ(r.code, 0);
  // Two variants against pid: two tests in each table.
  EXPECT_NE(r.out.find("Holm over the 2 tests of this table"), std::string::npos) << r.out;
  r = run_command(exe() + " summarize flat.h5 --holm study", dir->path);
  ASSERT_EQ(r.code, 0) << r.err;
  // The failure table and 2 metrics x 2 rules, 2 variants each: 10 tests.
  EXPECT_NE(r.out.find("Holm over all 10 tests of the study (--holm study)"),
            std::string::npos)
      << r.out;
  r = run_command(exe() + " summarize flat.h5 --holm family", dir->path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--holm 'family' must be 'table' or 'study'"), std::string::npos)
      << r.err;
}

TEST_F(StatisticsRules, TheWinRateCriterionIsTheHeadlinesWin) {
  const auto csv = run_command(exe() + " summarize flat.h5 --csv", dir->path);
  const auto rows = parse_csv(csv.out);
  const double win = num(rows.at("teel+sbs/pos_rms").at("win_rate_all"));
  char want[64];
  std::snprintf(want, sizeof want, "%.4g", win);
  const auto r = run_command(
      exe() + " summarize flat.h5 --require 'teel+sbs: win_rate(pos_rms, pid) >= 0.99'",
      dir->path);
  EXPECT_EQ(r.code, 5) << r.out;
  // The criterion's value is the same number (both-failed pairs counted 1/2 in both).
  const auto at = r.out.find("win_rate(pos_rms, pid) >= 0.99");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
  EXPECT_NE(line.find(want), std::string::npos) << line << " vs " << want;
}

TEST(DiffRules, AnEmptyMetricIsNaAndTheFailureRowIsFlaggedEitherWay) {
  TempDir d;
  const std::string base = exe() + " run " + test::smoke() + " -q --set study.traces=0";
  ASSERT_EQ(run_command(base + " --out old.h5", d.path).code, 0);
  // Every run of the new study fails: no metric pair, the failure rate up to 1.
  const auto n = run_command(base + " --set fail.position_m=1e-6 --out new.h5", d.path);
  ASSERT_NE(n.code, 2) << n.err;
  auto r = run_command(exe() + " diff old.h5 new.h5 --allow-config-change", d.path);
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_NE(r.out.find("n/a"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("WORSE"), std::string::npos) << r.out;
  // The other way round the failure rate falls with the same confidence: "better", and
  // nothing is worse (exit 0).
  r = run_command(exe() + " diff new.h5 old.h5 --allow-config-change", d.path);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("better"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("WORSE"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace quadmc
