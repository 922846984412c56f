// `run --engine scalar|batched` (docs/design.md, "Batched engine"): every quadrotor
// variant gives the same datasets bit for bit with either engine, for 1 and 2 threads and
// on every vector-math path the CPU supports, with per-sample gains, vehicles,
// disturbances, initial attitudes and failure limits, lanes failing at different samples,
// invalid samples and a last partial batch; unsupported cases fall back to the scalar
// engine; a bad engine name is refused.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include "io/h5.hpp"
#include "quadmc/math/simd.hpp"
#include "quadmc/sim/status.hpp"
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
    "fail.position_m = uniform(0.2, 1.5)\nfail.rate_rad_s = uniform(3, 60)\n"
    "nominal.mass = scale_uniform(0.9, 1.1)\n";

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
  // The study exercises what it should: lanes that finish, lanes that diverge at
  // different samples, invalid samples.
  {
    h5::File f = h5::File::open(d.file("s.h5"), false);
    const H5::Group g = f.root().openGroup("variants/rteel+asbs2");
    const auto st = h5::read_uint8(g, "status");
    const auto count = [&](Status s) {
      return std::count(st.begin(), st.end(), static_cast<std::uint8_t>(s));
    };
    EXPECT_GT(count(Status::kOk), 0);
    EXPECT_GT(count(Status::kDiverged), 1);
    EXPECT_GT(count(Status::kInvalid), 0);
    // Failure messages end "at t = T s": distinct ones fail at different samples.
    std::set<std::string> times;
    for (const std::string& m : h5::read_strings(g, "messages"))
      if (m.find("fail.") != std::string::npos) times.insert(m.substr(m.rfind("at t =")));
    EXPECT_GT(times.size(), 1u) << "the lanes fail at different samples";
  }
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

TEST(EngineCli, EachRealisticFeatureAloneGivesTheScalarEnginesDatasets) {
  // Each feature alone (once run on the scalar engine only, now batched): were it ignored
  // or modelled differently in the batch, the datasets would differ from the scalar
  // engine's.
  TempDir d;
  const std::string head =
      "[study]\nname = m\nsamples = 6\nseed = 2\nvariants = rteel+asbs2, teel+sbs\n"
      "reference = teel+sbs\n[scenario]\nduration_s = 2\n[sample]\n"
      "vehicle.mass = scale_uniform(0.9, 1.1)\n";
  const std::map<std::string, std::string> cases = {
      {"mixer", "[vehicle]\nmixer = true\n"},
      {"lag", "[actuator]\nmotor_tau_s = 0.01\n"},
      {"delay", "[actuator]\ndelay_s = 0.004\n"},
      {"sensor", "[sensor]\nrate_std_rad_s = 0.01\n"},
      {"drag", "[wind]\ndrag_kg_s = 0.2, 0.2, 0.3\nmean_m_s = 2, 0, 0\n"}};
  for (const auto& [name, section] : cases) {
    d.write(name + ".ini", head + section);
    const auto s =
        run_digest(d, name + ".ini", "--engine scalar --out s_" + name + ".h5");
    const auto b =
        run_digest(d, name + ".ini", "--engine batched --out b_" + name + ".h5");
    ASSERT_FALSE(s.empty()) << name;
    EXPECT_TRUE(test::differing(s, b).empty()) << name;
  }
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
