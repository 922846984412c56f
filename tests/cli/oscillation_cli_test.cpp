// The sustained-oscillation check through the CLI (issue 36, item 4): pid hovering with
// a 20 ms motor lag and a 70 ms transport delay sits in a limit cycle (|w| ~ 9 rad/s)
// that the divergence checks let end ok; with fail.oscillation on it ends oscillating,
// at 50 ms (|w| ~ 1e-6 rad/s) still ok. Off by default for simulate; bad values are
// refused naming the key; `quadmc margin` turns it on and names the failure statuses.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "io/h5.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

// The reproducer at transport delay `delay` plus `extra` options.
std::string reproducer(const std::string& delay, const std::string& extra) {
  return exe() +
         " simulate --variant pid --set reference.climb=0 --set initial.euler=0.05,0,0 "
         "--set scenario.duration_s=30 --set actuator.motor_tau_s=0.02 "
         "--set actuator.delay_s=" +
         delay + " " + extra + " --out x.h5";
}

TEST(OscillationCli, TheLimitCycleEndsOscillatingWithTheCheckOn) {
  TempDir d;
  const auto on = run_command(reproducer("0.07", "--set fail.oscillation=true"), d.path);
  ASSERT_EQ(on.code, 0) << on.err;
  EXPECT_NE(on.out.find("status oscillating"), std::string::npos) << on.out;
  EXPECT_NE(on.out.find("fail.oscillation_rate_rad_s"), std::string::npos) << on.out;
  {
    h5::File f = h5::File::open(d.file("x.h5"), false);
    EXPECT_EQ(h5::get_attr_string(f.root(), "status_name"), "oscillating");
  }
  // Healthy at 50 ms; and the check is off by default (the limit cycle ends ok).
  const auto healthy =
      run_command(reproducer("0.05", "--set fail.oscillation=true"), d.path);
  ASSERT_EQ(healthy.code, 0) << healthy.err;
  EXPECT_NE(healthy.out.find("status ok"), std::string::npos) << healthy.out;
  const auto off = run_command(reproducer("0.07", ""), d.path);
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_NE(off.out.find("status ok"), std::string::npos) << off.out;
}

TEST(OscillationCli, BadValuesNameTheKey) {
  TempDir d;
  const struct {
    std::string sets, message;
  } cases[] = {
      {"--set fail.oscillation_window_s=-1", "fail.oscillation_window_s"},
      {"--set fail.oscillation_rate_rad_s=0", "fail.oscillation_rate_rad_s"},
      {"--set fail.oscillation_rate_rad_s=nan", "fail.oscillation_rate_rad_s"},
      {"--set fail.oscillation=maybe", "fail.oscillation"},
      {"--set fail.oscillation=true --set fail.oscillation_window_s=40",
       "oscillation_window_s <= scenario.duration_s"},
      {"--set fail.oscillation=true --set fail.oscillation_window_s=1e-5",
       "one control period"},
  };
  for (const auto& c : cases) {
    const auto r = run_command(reproducer("0.07", c.sets), d.path);
    EXPECT_EQ(r.code, 2) << c.sets << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.sets << ": " << r.err;
  }
  const auto small = run_command(exe() +
                                     " simulate --set scenario.plant=attitude --variant "
                                     "sbs --set fail.oscillation=true --out x.h5",
                                 d.path);
  EXPECT_EQ(small.code, 2) << small.err;
  EXPECT_NE(small.err.find("quadrotor only"), std::string::npos) << small.err;
}

// experiments/delay_margin.ini for lee and pid; `nominal`: without its inertia sampling
// (the vehicle's nominal inertia J0; mass and disturbances still sampled).
std::string delay_margin_ini(bool nominal) {
  std::ifstream in(std::string(QUADMC_SOURCE_DIR) + "/experiments/delay_margin.ini");
  std::ostringstream out;
  std::string line;
  while (std::getline(in, line)) {
    if (nominal && line.rfind("vehicle.inertia_", 0) == 0) continue;
    if (line.rfind("variants = ", 0) == 0) line = "variants = lee, pid";
    if (line.rfind("reference = ", 0) == 0) line = "reference = lee";
    out << line << "\n";
  }
  return out.str();
}

struct Margins {
  double lee{0.0}, pid{0.0};
};

// The delay margin of lee and pid (failure rate <= 5 %, 1 ms bracket) of `ini` in d.
Margins delay_margins(const TempDir& d, const std::string& ini, const std::string& extra,
                      std::string* printed = nullptr) {
  const auto r = run_command(exe() + " margin " + ini +
                                 " --parameter actuator.delay_s --range 0,0.1 "
                                 "--criterion 'failure_rate <= 0.05' --tol 0.001 -q -j 2 "
                                 "--out m.h5 --force " +
                                 extra,
                             d.path);
  EXPECT_EQ(r.code, 0) << r.err;
  if (printed) *printed = r.out;
  h5::File f = h5::File::open(d.file("m.h5"), false);
  return {h5::get_attr_double(f.root().openGroup("margin/lee"), "margin"),
          h5::get_attr_double(f.root().openGroup("margin/pid"), "margin")};
}

// The linear onsets of instability (issue 36): pid's roll loop 64.4 ms (56.0 ms at
// 0.8 J0), the full Lee loop 24 ms (20 ms at 0.8 J0), with the 20 ms motor lag. The
// margin with the check on (its default in quadmc margin) lands within 10 % of them;
// without it (the divergence margin) pid's lies far beyond. The experiment's failure
// rate <= 5 % over inertia 0.8-1.2 J0 makes its margin the onset of the softest cases,
// 0.8 J0. About 10 s on 2 cores.
TEST(OscillationCli, DelayMarginIsTheOnsetOfInstability) {
  // A physics check of whole margins (12 min under ASan); the sanitizer build runs the
  // margin code with the check on in the other margin tests.
  if (test::kSanitized) GTEST_SKIP() << "whole delay margins: Release tree only";
  TempDir d;
  d.write("nominal.ini", delay_margin_ini(true));
  d.write("sampled.ini", delay_margin_ini(false));
  std::string printed;
  const Margins nominal = delay_margins(d, "nominal.ini", "", &printed);
  EXPECT_NEAR(nominal.pid, 0.0644, 0.1 * 0.0644);
  EXPECT_NEAR(nominal.lee, 0.024, 0.1 * 0.024);
  EXPECT_NE(printed.find("failure = diverged"), std::string::npos) << printed;
  EXPECT_NE(printed.find("| oscillating (RMS |w| > 1 rad/s over the last 5 s)"),
            std::string::npos)
      << printed;
  {
    h5::File f = h5::File::open(d.file("m.h5"), false);
    EXPECT_NE(h5::get_attr_string(f.root(), "failure_definition").find("oscillating"),
              std::string::npos);
    EXPECT_EQ(h5::get_attr_uint64(f.root(), "oscillation_check_defaulted"), 1u);
  }
  const Margins sampled = delay_margins(d, "sampled.ini", "");
  EXPECT_NEAR(sampled.pid, 0.056, 0.1 * 0.056);
  EXPECT_NEAR(sampled.lee, 0.020, 0.1 * 0.020);
  // The divergence margin: the config's own setting wins, and the table says so.
  const Margins off = delay_margins(d, "nominal.ini", "--set fail.oscillation=false", &printed);
  EXPECT_GT(off.pid, 1.1 * 0.0644);
  EXPECT_GT(off.lee, 1.1 * 0.024);
  EXPECT_EQ(printed.find("oscillating"), std::string::npos) << printed;
  {
    h5::File f = h5::File::open(d.file("m.h5"), false);
    EXPECT_EQ(h5::get_attr_uint64(f.root(), "oscillation_check_defaulted"), 0u);
  }
}

// Runs shorter than the window (a smoke config of 3 s): the margin leaves the check off,
// says so, and searches the divergence margin as before.
TEST(OscillationCli, MarginOfShortRunsLeavesTheCheckOffAndSaysSo) {
  TempDir d;
  d.write("s.ini", delay_margin_ini(true));
  const auto r = run_command(exe() +
                                 " margin s.ini --parameter actuator.delay_s --range 0,0.1 "
                                 "--criterion 'failure_rate <= 0.05' --tol 0.01 -q -j 2 "
                                 "--samples 4 --set scenario.duration_s=3 --out m.h5",
                             d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("the oscillation check stays off"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("oscillating"), std::string::npos) << r.out;
  h5::File f = h5::File::open(d.file("m.h5"), false);
  EXPECT_EQ(h5::get_attr_uint64(f.root(), "oscillation_check_defaulted"), 0u);
}

}  // namespace
}  // namespace quadmc
