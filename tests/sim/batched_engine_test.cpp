// The batched engine against the scalar one (docs/design.md, "Batched engine"), one batch
// at a time on the active path (ctest runs these tests again under every QUADMC_SIMD path
// the machine has, tests/CMakeLists.txt): every variant of the registry that has a
// batched engine (enumerated, not listed), with lanes that differ in vehicle, nominal
// model, gains, disturbances, initial state and failure limits (valid for any lane count
// from 1 to 16), one lane that diverges early and one that goes singular, full and
// partial batches; every quadrotor feature (mixer, motor lag, transport delay, sensor
// noise, wind and drag, Dryden turbulence, all of them at once) and traces; every field
// of every lane's result, and every trace column, equal bit for bit to simulate()'s.
// And which cases share a batch, and that lanes which cannot still get their results.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "quadmc/control/px4/px4_cascade.hpp"
#include "quadmc/math/simd.hpp"
#include "quadmc/sim/batched.hpp"
#include "quadmc/sim/plant_info.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/sim/trajectory.hpp"
#include "sim/controllers/pid.hpp"
#include "support/engine_lanes.hpp"

namespace quadmc {
namespace {

using test::expect_batch_equals_scalar;
using test::expect_same;
using test::Feature;
using test::lanes;
using test::quadrotor_features;


// The path QUADMC_SIMD asks for, when the machine does not have it: the test is skipped
// (and says so), not run on another path.
#define SKIP_UNLESS_REQUESTED_PATH()                                                   \
  do {                                                                                 \
    const char* want = std::getenv("QUADMC_SIMD");                                     \
    if (want && *want && std::string(want) != simd::path_name(simd::path()))           \
      GTEST_SKIP() << "path " << want << " not available here (running "             \
                   << simd::path_name(simd::path()) << ")";                            \
  } while (0)

TEST(BatchedEngine, EveryRegisteredVariantGivesTheScalarResultsBitForBit) {
  SKIP_UNLESS_REQUESTED_PATH();
  const int w = batch_width();
  int batched = 0, scalar_only = 0;
  for (const std::string& plant : plant_names()) {
    const PlantKind p = parse_plant(plant);
    for (const std::string& name : variant_names(p)) {
      const Variant v = parse_variant(p, name);
      if (!batched_variant(v)) {
        ++scalar_only;
        continue;
      }
      ++batched;
      for (int n : {w, w - 1, 1}) {
        if (n < 1) continue;
        const std::vector<Scenario> s = lanes(p, n);
        ASSERT_TRUE(batchable(s[0], v)) << name;
        expect_batch_equals_scalar(s, v, false, plant);
        // The lanes do what they are built for.
        if (n > 2) {
          SimulationResult r1 = simulate(s[1], v), r2 = simulate(s[2], v);
          EXPECT_EQ(r1.status, Status::kDiverged) << name;
          if (p != PlantKind::kIntegrator3 && name != "pid") {
            EXPECT_EQ(r2.status, Status::kSingular) << name << ": " << r2.message;
          }
        }
      }
    }
  }
  // The smc2 laws keep their gains in double (control/smc_law.hpp): scalar only; every
  // other variant has a batched engine.
  EXPECT_EQ(scalar_only, static_cast<int>(variant_names(PlantKind::kSmc2).size()));
  EXPECT_EQ(batched, static_cast<int>(variant_names(PlantKind::kQuadrotor).size() +
                                      variant_names(PlantKind::kAttitude).size() +
                                      variant_names(PlantKind::kIntegrator3).size()));
}

TEST(BatchedEngine, EveryQuadrotorFeatureAndTracesAreBatchedBitForBit) {
  SKIP_UNLESS_REQUESTED_PATH();
  const int w = batch_width();
  for (const Feature& f : quadrotor_features()) {
    const std::vector<Scenario> s = lanes(PlantKind::kQuadrotor, w, &f);
    for (const std::string& name : variant_names(PlantKind::kQuadrotor)) {
      const Variant v = parse_variant(PlantKind::kQuadrotor, name);
      ASSERT_TRUE(batchable(s[0], v)) << f.name << " " << name;
      expect_batch_equals_scalar(s, v, true, f.name);
    }
  }
  // The attitude and integrator3 plants' traces too.
  for (PlantKind p : {PlantKind::kAttitude, PlantKind::kIntegrator3}) {
    const std::vector<Scenario> s = lanes(p, w);
    for (const std::string& name : variant_names(p))
      expect_batch_equals_scalar(s, parse_variant(p, name), true, plant_name(p));
  }
}

TEST(BatchedEngine, OscillationCheckSplitsTheLanesAndIsBatchedBitForBit) {
  SKIP_UNLESS_REQUESTED_PATH();
  // The "oscillation" feature's limits span the lanes' tail RMS |w|: over 16 lanes (on
  // the scalar engine, whatever the width) some lanes end oscillating and some ok, with
  // a message naming the key; the batch gives every lane's result bit for bit (the
  // feature test above runs it too, with traces).
  const Feature* osc = nullptr;
  for (const Feature& f : quadrotor_features())
    if (std::string(f.name) == "oscillation") osc = &f;
  ASSERT_NE(osc, nullptr);
  int oscillating = 0, ok = 0;
  for (const std::string& name : variant_names(PlantKind::kQuadrotor)) {
    const Variant v = parse_variant(PlantKind::kQuadrotor, name);
    for (const Scenario& sc : lanes(PlantKind::kQuadrotor, 16, osc)) {
      const SimulationResult r = simulate(sc, v);
      if (r.status == Status::kOscillating) {
        ++oscillating;
        EXPECT_NE(r.message.find("fail.oscillation_rate_rad_s"), std::string::npos)
            << r.message;
        EXPECT_EQ(r.fail_time_s, sc.sim.duration_s) << name;
        EXPECT_EQ(r.steps, static_cast<std::uint64_t>(sc.steps())) << name;
      }
      ok += r.status == Status::kOk;
    }
    for (int n : {batch_width(), batch_width() - 1, 1})
      if (n >= 1)
        expect_batch_equals_scalar(lanes(PlantKind::kQuadrotor, n, osc), v, false,
                                   "oscillation " + name);
  }
  EXPECT_GT(oscillating, 0);
  EXPECT_GT(ok, 0);
}

TEST(BatchedEngine, LaneInputsAreValidForAnyWidthUpToSixteen) {
  // lanes() validates every scenario it makes (a throw fails the test): the test holds
  // for any SIMD width, AVX-512's 8 lanes and beyond.
  for (int n = 1; n <= 16; ++n)
    for (const std::string& plant : plant_names()) {
      EXPECT_NO_THROW(lanes(parse_plant(plant), n)) << plant << " " << n;
      if (plant == "quadrotor") {
        for (const Feature& f : quadrotor_features())
          EXPECT_NO_THROW(lanes(PlantKind::kQuadrotor, n, &f)) << f.name << " " << n;
      }
    }
}

TEST(BatchedEngine, PidUpsideDownOnTheReferenceTakesTheOppositeVectorCase) {
  SKIP_UNLESS_REQUESTED_PATH();
  // The last lane (not lane 0: a lane mix-up would go unseen) at rest upside down exactly
  // on the reference: the commanded thrust is vertical and the body's z axis exactly
  // opposite it, so the reduced attitude is Eigen's SVD construction (lane by lane in
  // double inside the batch). The overturn check is off in every lane (a batch shares
  // it); the other lanes vary as in lanes().
  const int w = batch_width();
  std::vector<Scenario> s = lanes(PlantKind::kQuadrotor, w);
  const ReferencePoint r = evaluate_trajectory(s[0].trajectory, 0.0);
  ASSERT_EQ(r.a.x(), 0.0);
  ASSERT_EQ(r.a.y(), 0.0);
  const std::size_t u = static_cast<std::size_t>(w - 1);
  for (Scenario& sc : s) sc.fail.overturn = false;
  s[u].initial.position_m = r.p;
  s[u].initial.velocity_m_s = r.v;
  s[u].initial.euler_rad = {3.141592653589793, 0.0, 0.0};
  s[u].initial.omega_rad_s.setZero();
  for (auto& sc : s) sc.validate();
  // The case is taken: the first command's desired z axis against the body's.
  {
    const px4::PidConstantsT<double> c = Pid::constants(s[u]);
    const auto x = QuadrotorPlant::body_initial_state(s[u]);
    const Eigen::Vector3d p0 = x.segment<3>(0), v0 = x.segment<3>(3),
                          w0 = x.segment<3>(10);
    const Eigen::Matrix3d R0 =
        Eigen::Map<const Eigen::Quaterniond>(x.data() + 6).toRotationMatrix();
    px4::PidStateT<double> st;
    st.v_prev = v0;
    st.w_prev = w0;
    const px4::PidStepT<double> o = px4::pid_step<double>(
        s[u].pid, c, st, s[u].dt(), p0, v0, w0, R0, r.p, r.v, r.a, r.yaw, r.yaw_rate);
    EXPECT_LT(R0.col(2).dot(o.Rd.col(2)), -1.0 + 1e-12);
  }
  const Variant v = parse_variant(PlantKind::kQuadrotor, "pid");
  expect_batch_equals_scalar(s, v, true, "upside down");
  EXPECT_GT(simulate(s[u], v).steps, 10u);  // it flies on past the first samples
}

TEST(BatchedEngine, LanesThatCannotShareABatchStillGetTheScalarResults) {
  SKIP_UNLESS_REQUESTED_PATH();
  // Lane 1 differs in a setting that selects code: same_batch says so, and a batch of
  // them anyway (a caller that did not ask) runs its lanes one by one: the same results.
  const int w = batch_width();
  if (w < 2) GTEST_SKIP() << "one lane per batch";
  const Variant v = parse_variant(PlantKind::kQuadrotor, "rteel+asbs2");
  const std::vector<std::function<void(Scenario&)>> differ = {
      [](Scenario& s) { s.attitude.switching.kind = SwitchingKind::kSign; },
      [](Scenario& s) { s.translational.saturation = SaturationKind::kHard; },
      [](Scenario& s) { s.vehicle.mixer = true; },
      [](Scenario& s) { s.actuator.delay_s = 0.002; },
      [](Scenario& s) { s.trajectory.climb_m = 2.0; },
      [](Scenario& s) {
        s.fail.oscillation = true;
        s.fail.oscillation_window_s = 1.0;
      },
  };
  for (std::size_t d = 0; d < differ.size(); ++d) {
    std::vector<Scenario> s = lanes(PlantKind::kQuadrotor, w);
    differ[d](s[1]);
    s[1].validate();
    EXPECT_FALSE(same_batch(s[0], s[1], v)) << d;
    if (w > 2) {
      EXPECT_TRUE(same_batch(s[0], s[2], v)) << d;
    }
    expect_batch_equals_scalar(s, v, true, "differing setting " + std::to_string(d));
  }
}

TEST(BatchedEngine, BatchableAndSameBatchAskTheRegistry) {
  Scenario sc;
  for (const std::string& name : variant_names(PlantKind::kQuadrotor))
    EXPECT_TRUE(batchable(sc, parse_variant(PlantKind::kQuadrotor, name))) << name;
  const Variant cas = parse_variant(PlantKind::kQuadrotor, "rteel+asbs2");
  for (const Feature& f : quadrotor_features()) {
    Scenario g = sc;
    f.set(g, 0.5);
    EXPECT_TRUE(batchable(g, cas)) << f.name;
  }
  Scenario smc;
  smc.plant = PlantKind::kSmc2;
  EXPECT_FALSE(batchable(smc, parse_variant(PlantKind::kSmc2, "asmc2")));
  EXPECT_FALSE(batched_variant(parse_variant(PlantKind::kSmc2, "asmc2")));
  EXPECT_TRUE(batched_variant(parse_variant(PlantKind::kAttitude, "asbs2")));
  // Lanes share the time grid, the reference and the code-selecting settings.
  Scenario t = sc;
  t.sim.duration_s = 2.0;
  EXPECT_FALSE(same_batch(sc, t, cas));
  Scenario k = sc;
  k.attitude.switching.kind = SwitchingKind::kSign;
  EXPECT_FALSE(same_batch(sc, k, cas));
  EXPECT_TRUE(same_batch(sc, k, parse_variant(PlantKind::kQuadrotor, "lee")));
  Scenario g = sc;
  g.attitude.gamma = 9.0;  // a gain: per lane
  g.vehicle.mass_kg = 0.7;
  g.actuator.motor_tau_s = 0.0;
  EXPECT_TRUE(same_batch(sc, g, cas));
  Scenario l = sc;
  l.actuator.motor_tau_s = 0.02;  // the lag on: its code runs
  EXPECT_FALSE(same_batch(sc, l, cas));
  Scenario l2 = l;
  l2.actuator.motor_tau_s = 0.03;  // its time constant: per lane
  EXPECT_TRUE(same_batch(l, l2, cas));
}

}  // namespace
}  // namespace quadmc
