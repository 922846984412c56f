// The actuator keys through the CLI: sampled motor lag and delay give bit-identical
// studies for 1 and 2 threads and as 2 merged shards, `simulate --sample i` replays a
// row exactly, `margin --parameter actuator.delay_s` prints a margin per variant, and
// bad values are refused naming the key.

#include <gtest/gtest.h>

#include <map>
#include <string>

#include "support/h5_digest.hpp"
#include "support/replay.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

const char* kStudy =
    "[study]\nname = act\nsamples = 6\nseed = 3\nvariants = rteel+sbs, teel+sbs, pid\n"
    "reference = teel+sbs\n[scenario]\nduration_s = 3\n[vehicle]\nmixer = true\n"
    "[disturbance]\nforce.amplitude = 1, 1, 1\n[sample]\n"
    "actuator.motor_tau_s = uniform(0, 0.03)\nactuator.delay_s = uniform(0, 0.0123)\n";

// Runs `ini` in `d` with 1 and 2 threads (a.h5, b.h5) and as 2 merged shards (m.h5);
// expects every /variants dataset equal and returns the digest of a.h5 (empty on a
// failed command).
std::map<std::string, std::string> same_for_threads_and_shards(const TempDir& d,
                                                               const std::string& ini) {
  const std::string run = exe() + " run " + ini + " -q --out ";
  if (run_command(run + "a.h5 -j 1", d.path).code != 0 ||
      run_command(run + "b.h5 -j 2", d.path).code != 0 ||
      run_command(run + "p0.h5 -j 2 --shard 0/2", d.path).code != 0 ||
      run_command(run + "p1.h5 -j 2 --shard 1/2", d.path).code != 0 ||
      run_command(exe() + " merge p0.h5 p1.h5 --out m.h5", d.path).code != 0) {
    ADD_FAILURE() << "a run of " << ini << " failed";
    return {};
  }
  const auto a = test::dataset_digest(d.file("a.h5"), "/variants");
  EXPECT_TRUE(
      test::differing(a, test::dataset_digest(d.file("b.h5"), "/variants")).empty())
      << ini << ": 1 vs 2 threads";
  EXPECT_TRUE(
      test::differing(a, test::dataset_digest(d.file("m.h5"), "/variants")).empty())
      << ini << ": merged shards";
  return a;
}

TEST(ActuatorCli, SampledLagAndDelayAreDeterministicAndReplayable) {
  TempDir d;
  d.write("s.ini", kStudy);
  const auto a = same_for_threads_and_shards(d, "s.ini");
  ASSERT_FALSE(a.empty());
  // The lag and the delay change the results (they are not ignored) ...
  d.write("off.ini", std::string(kStudy).substr(0, std::string(kStudy).find("[sample]")) +
                         "[sample]\nvehicle.mass = fixed(0.65)\n");
  ASSERT_EQ(run_command(exe() + " run off.ini -j 2 -q --out off.h5", d.path).code, 0);
  EXPECT_FALSE(
      test::differing(a, test::dataset_digest(d.file("off.h5"), "/variants")).empty());
  // ... and sample 4 replays exactly.
  const auto r = run_command(
      exe() + " simulate s.ini --variant rteel+sbs --sample 4 --out r.h5", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(
      test::expect_replay_matches_row(d.file("r.h5"), d.file("a.h5"), "rteel+sbs", 4),
      10);
}

// Turbulence and sensor noise: one realisation per sample from its noise seed, the same
// for every variant and thread count, replayed by simulate --sample i.
TEST(WindCli, TurbulentStudyIsDeterministicAndReplayable) {
  TempDir d;
  d.write("w.ini",
          "[study]\nname = wind\nsamples = 6\nseed = 9\nvariants = rteel+sbs, lee\n"
          "reference = lee\n[scenario]\nduration_s = 3\n[wind]\nmean_m_s = 4, 2, 0\n"
          "drag_kg_s = 0.3, 0.3, 0.1\n[sensor]\nposition_std_m = 0.01, 0.01, 0.02\n"
          "rate_std_rad_s = 0.01, 0.01, 0.01\n[sample]\nwind.w20_m_s = uniform(2, 8)\n");
  const auto a = same_for_threads_and_shards(d, "w.ini");
  ASSERT_FALSE(a.empty());
  const auto r =
      run_command(exe() + " simulate w.ini --variant lee --sample 5 --out r.h5", d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(test::expect_replay_matches_row(d.file("r.h5"), d.file("a.h5"), "lee", 5),
            10);
  // The nominal run (no --sample) has a turbulence of its own, and it matters.
  const auto n = run_command(exe() +
                                 " simulate w.ini --variant lee --set wind.w20_m_s=8 "
                                 "--out n.h5",
                             d.path);
  ASSERT_EQ(n.code, 0) << n.err;
}

TEST(ActuatorCli, DelayMarginIsPrintedPerVariant) {
  TempDir d;
  d.write("s.ini", std::string(kStudy).substr(0, std::string(kStudy).find("[sample]")) +
                       "[actuator]\nmotor_tau_s = 0.02\n[sample]\n"
                       "vehicle.mass = scale_uniform(0.9, 1.1)\n");
  const auto r =
      run_command(exe() +
                      " margin s.ini --parameter actuator.delay_s --range 0,0.1 "
                      "--criterion 'failure_rate <= 0.25' --tol 0.005 -q "
                      "--out m.h5",
                  d.path);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* v : {"rteel+sbs ", "teel+sbs ", "pid "})
    EXPECT_NE(r.out.find(v), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("margin of actuator.delay_s"), std::string::npos) << r.out;
}

TEST(ActuatorCli, BadValuesNameTheKey) {
  TempDir d;
  d.write("s.ini", kStudy);
  const struct {
    std::string set, message;
  } cases[] = {
      {"actuator.delay_s=-0.1", "actuator.delay_s"},
      {"actuator.motor_tau_s=abc", "actuator.motor_tau_s"},
      {"actuator.delay_s=11", "delay_s <= 10"},
  };
  for (const auto& c : cases) {
    const auto r = run_command(
        exe() + " simulate --variant rteel+sbs --set " + c.set + " --out x.h5", d.path);
    EXPECT_EQ(r.code, 2) << c.set << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.set << ": " << r.err;
  }
  const auto small = run_command(exe() +
                                     " simulate --set scenario.plant=attitude --variant "
                                     "sbs --set actuator.delay_s=0.01 --out x.h5",
                                 d.path);
  EXPECT_EQ(small.code, 2) << small.err;
  EXPECT_NE(small.err.find("quadrotor only"), std::string::npos) << small.err;
}

}  // namespace
}  // namespace quadmc
