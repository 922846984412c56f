// `run --engine scalar|batched` (docs/design.md, "Batched engine"): every quadrotor
// variant gives the same datasets bit for bit with either engine, for 1 and 2 threads and
// on every vector-math path the CPU supports, with per-sample gains, vehicles,
// disturbances, initial attitudes and failure limits, lanes failing at different samples,
// invalid samples and a last partial batch; unsupported cases fall back to the scalar
// engine; a bad engine name is refused.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <string>

#include "quadmc/math/simd.hpp"
#include "support/h5_digest.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

// 13 samples (not a multiple of any lane count), all twelve quadrotor variants, every
// kind of per-sample parameter the cascade reads; failure limits drawn so that some
// lanes diverge at different samples; a mass range with invalid (negative) samples.
const char* kStudy =
    "[study]\nname = eng\nsamples = 13\nseed = 5\nsampler = random\n"
    "variants = teel+bs, teel+abs, teel+sbs, teel+asbs1, teel+asbs2, rteel+bs, "
    "rteel+abs, "
    "rteel+sbs, rteel+asbs1, rteel+asbs2, lee, pid\nreference = teel+sbs\n"
    "[scenario]\nduration_s = 4\ncontroller_rate_hz = 500\nsubsteps = 2\n"
    "[initial]\nposition = 0.1, -0.05, 0.05\n"
    "[sample]\nvehicle.mass = uniform(-0.6, 1.3)\n"
    "vehicle.inertia_xx = scale_uniform(0.5, 1.5)\nvehicle.inertia_zz = "
    "scale_uniform(0.5, 1.5)\n"
    "disturbance.force.amplitude = uniform(0, 2)\ndisturbance.torque.amplitude = "
    "uniform(0, 2)\n"
    "disturbance.force.frequency = loguniform(0.1, 10)\n"
    "disturbance.torque.phase = uniform(0, 6.28)\n"
    "gains.translational.K = scale_uniform(0.25, 2)\ngains.translational.M = "
    "scale_uniform(0.6, 1.4)\ngains.translational.width = loguniform(0.0005, 0.05)\n"
    "gains.attitude.lambda1 = scale_lognormal(0, 0.3)\ngains.attitude.K = "
    "scale_uniform(0.5, 2)\n"
    "gains.attitude.gamma = scale_loguniform(0.2, 5)\ngains.attitude.filter_wn = "
    "scale_uniform(0.7, 1.3)\ninitial.euler = uniform(-0.4, 0.4)\n"
    "fail.position_m = uniform(0.2, 1.5)\n";

std::map<std::string, std::string> run_digest(const TempDir& d, const std::string& ini,
                                              const std::string& args,
                                              const std::string& env = "") {
  const auto r = run_command(env + exe() + " run " + ini + " -q " + args, d.path);
  EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
  return test::dataset_digest(d.file(args.substr(args.find("--out ") + 6)), "/variants");
}

TEST(EngineCli, BatchedEqualsScalarBitForBitOnEveryVariantAndPath) {
  TempDir d;
  d.write("s.ini", kStudy);
  const auto scalar = run_digest(d, "s.ini", "--engine scalar -j 1 --out s.h5");
  ASSERT_FALSE(scalar.empty());
  // The study exercises what it should: failures and invalid samples.
  const auto sum = run_command(exe() + " summarize s.h5", d.path);
  EXPECT_NE(sum.out.find("invalid"), std::string::npos) << sum.out;
  EXPECT_NE(sum.out.find("diverged"), std::string::npos) << sum.out;
  for (const char* j : {"1", "2"}) {
    const auto b = run_digest(
        d, "s.ini", std::string("--engine batched -j ") + j + " --out b" + j + ".h5");
    const auto diff = test::differing(scalar, b);
    EXPECT_TRUE(diff.empty()) << "batched, " << j << " threads: " << diff.size()
                              << " datasets differ, e.g. "
                              << (diff.empty() ? "" : diff[0]);
  }
  // Every path the CPU supports (its own lane width), both engines: the FMA paths give
  // the committed bits, the baseline path its own, each engine the same.
  for (simd::Path p : {simd::Path::kBaseline, simd::Path::kAvx2, simd::Path::kAvx512}) {
    if (!simd::supported(p)) continue;
    const std::string env = std::string("QUADMC_SIMD=") + simd::path_name(p) + " ";
    const std::string n = simd::path_name(p);
    const auto ps =
        run_digest(d, "s.ini", "--engine scalar -j 2 --out s_" + n + ".h5", env);
    const auto pb =
        run_digest(d, "s.ini", "--engine batched -j 2 --out b_" + n + ".h5", env);
    EXPECT_TRUE(test::differing(ps, pb).empty()) << simd::path_name(p);
    if (p != simd::Path::kBaseline) {
      EXPECT_TRUE(test::differing(scalar, pb).empty()) << simd::path_name(p);
    }
  }
}

TEST(EngineCli, UnsupportedCasesFallBackToTheScalarEngine) {
  // Mixer, motor lag, sensor noise: the scalar engine runs them inside batched studies.
  TempDir d;
  d.write("m.ini",
          "[study]\nname = m\nsamples = 6\nseed = 2\nvariants = rteel+asbs2, teel+sbs\n"
          "reference = teel+sbs\n[scenario]\nduration_s = 2\n[vehicle]\nmixer = true\n"
          "[actuator]\nmotor_tau_s = 0.01\n[sensor]\nrate_std_rad_s = 0.01\n"
          "[sample]\nvehicle.mass = scale_uniform(0.9, 1.1)\n");
  const auto s = run_digest(d, "m.ini", "--engine scalar --out s.h5");
  const auto b = run_digest(d, "m.ini", "--engine batched --out b.h5");
  ASSERT_FALSE(s.empty());
  EXPECT_TRUE(test::differing(s, b).empty());
}

TEST(EngineCli, BadEngineIsRefused) {
  TempDir d;
  d.write("s.ini", kStudy);
  const auto r = run_command(exe() + " run s.ini --engine simd --out x.h5", d.path);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--engine = 'simd'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream(d.file("x.h5")).good());
}

}  // namespace
}  // namespace quadmc
