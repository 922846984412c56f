// Status invalid (6): a sampled case that violates a physical constraint is not
// simulated, is left out of failure rates, comparisons and criteria, and `run` exits 0
// with a warning naming the key; a truncated distribution never produces one.

#include <gtest/gtest.h>

#include "io/h5.hpp"
#include "quadmc/sim/status.hpp"
#include "quadmc/study/study_summary.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

constexpr auto kInvalid = static_cast<std::uint8_t>(Status::kInvalid);
constexpr auto kOk = static_cast<std::uint8_t>(Status::kOk);

std::string study(const std::string& mass) {
  return "[study]\nname = inv\nsamples = 60\nseed = 11\nvariants = rteel+asbs2, "
         "teel+sbs\n[scenario]\nduration_s = 1\n[sample]\nvehicle.mass = " +
         mass + "\ndisturbance.force.amplitude = uniform(0, 2)\n";
}

TEST(FailureStats, InvalidCasesAreNeitherFailuresNorInTheDenominator) {
  const std::vector<std::uint8_t> st = {kOk, kOk, 1, kInvalid, kInvalid, 2, kOk, 255};
  const FailureStats f = failure_stats(st.data(), st.size());
  EXPECT_EQ(f.n_run, 7u);
  EXPECT_EQ(f.n_invalid(), 2u);
  EXPECT_EQ(f.n_valid(), 5u);
  EXPECT_EQ(f.n_failed(), 2u);
  EXPECT_DOUBLE_EQ(f.failure_rate, 2.0 / 5.0);
  const Interval w = wilson_interval(2, 5);
  EXPECT_EQ(f.ci.lo, w.lo);
  EXPECT_EQ(f.ci.hi, w.hi);
}

TEST(InvalidCli, NegativeSampledMassIsInvalidNotAFailure) {
  TempDir d;
  d.write("s.ini", study("normal(0.65, 1)"));
  const auto r = run_command(exe() + " run s.ini --out s.h5 -q", d.path);
  ASSERT_EQ(r.code, 0) << r.err;  // not exit 4: invalid cases are not internal errors
  EXPECT_NE(r.err.find("warning:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sampled cases are invalid"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("vehicle.mass ("), std::string::npos) << r.err;
  h5::File f = h5::File::open(d.file("s.h5"), false);
  const auto a = h5::read_uint8(f.root().openGroup("variants/rteel+asbs2"), "status");
  const auto b = h5::read_uint8(f.root().openGroup("variants/teel+sbs"), "status");
  const auto mass = h5::read_doubles(f.root().openGroup("samples"), "vehicle.mass");
  std::uint64_t invalid = 0, failed = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    // Invalid exactly where the sampled mass is not positive, for every variant.
    EXPECT_EQ(a[i] == kInvalid, mass[i] <= 0.0) << i;
    EXPECT_EQ(b[i] == kInvalid, mass[i] <= 0.0) << i;
    invalid += a[i] == kInvalid;
    failed += a[i] != kInvalid && a[i] != kOk;
  }
  ASSERT_GT(invalid, 5u);  // P(normal(0.65, 1) <= 0) = 0.26
  EXPECT_NE(r.err.find(std::to_string(invalid) + " of 60 sampled cases"),
            std::string::npos)
      << r.err;
  const H5::Group fg = f.root().openGroup("variants/rteel+asbs2/failures");
  const auto rate = h5::read_doubles(fg, "failure_rate");
  EXPECT_DOUBLE_EQ(rate[0], double(failed) / double(60 - invalid));
  const auto counts = h5::read_uint64(fg, "counts");
  ASSERT_EQ(counts.size(), kStatusCount);
  EXPECT_EQ(counts[6], invalid);
  // The comparison pairs only valid cases.
  H5::DataSet cd = f.root().openDataSet("comparison/teel+sbs/pos_rms");
  std::uint64_t n = 0;
  H5::CompType nt(sizeof(std::uint64_t));
  nt.insertMember("n", 0, H5::PredType::NATIVE_UINT64);
  cd.read(&n, nt);
  EXPECT_LE(n, 60 - invalid);
  // The headline pairs every valid case, failures included, and nothing else.
  std::uint64_t n_all = 0;
  H5::CompType at(sizeof(std::uint64_t));
  at.insertMember("n_all", 0, H5::PredType::NATIVE_UINT64);
  cd.read(&n_all, at);
  EXPECT_EQ(n_all, 60 - invalid);
  std::uint64_t n_fail = 0;
  f.root().openDataSet("failure_comparison/teel+sbs").read(&n_fail, nt);
  EXPECT_EQ(n_fail, 60 - invalid);
  // summarize shows the invalid column and lists the cases.
  const auto s = run_command(exe() + " summarize s.h5", d.path);
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.out.find(" invalid"), std::string::npos) << s.out;
  EXPECT_NE(s.out.find(std::to_string(invalid) + " invalid sampled cases"),
            std::string::npos)
      << s.out;
  EXPECT_NE(s.out.find("violates mass > 0"), std::string::npos) << s.out;
  // Both rules are shown, the headline named, the rule stated.
  EXPECT_NE(s.out.find("headline comparison over all valid pairs, a failed run ranked "
                       "worse than any success"),
            std::string::npos)
      << s.out;
  EXPECT_NE(s.out.find("survivors only: pairs where both ended ok"), std::string::npos);
  EXPECT_NE(s.out.find("failure-rate difference"), std::string::npos);
  EXPECT_NE(s.out.find("\nRule: "), std::string::npos);
  const auto c = run_command(exe() + " summarize s.h5 --csv", d.path);
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find(",n_all,hl_shift,hl_ci_lo,hl_ci_hi,win_rate_all,worst_rank_p,"
                       "failure_diff,"),
            std::string::npos)
      << c.out;
}

TEST(InvalidCli, TruncatedNormalNeverGivesAnInvalidCase) {
  TempDir d;
  d.write("s.ini", study("truncnormal(0.65, 1, 0.3, 1.2)"));
  const auto r = run_command(exe() + " run s.ini --out s.h5 -q", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("invalid"), std::string::npos) << r.err;
  h5::File f = h5::File::open(d.file("s.h5"), false);
  for (const char* v : {"rteel+asbs2", "teel+sbs"})
    for (auto s :
         h5::read_uint8(f.root().openGroup(std::string("variants/") + v), "status"))
      EXPECT_NE(s, kInvalid);
  const auto s = run_command(exe() + " summarize s.h5", d.path);
  EXPECT_EQ(s.out.find("invalid"), std::string::npos) << s.out;  // the usual table
}

}  // namespace
}  // namespace quadmc
