// The time-step loop allocates nothing: a replaced global operator new counts heap
// allocations, and a simulation's count must not depend on the number of steps.
// (Its own binary: the replacement applies to the whole executable.)

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "quadmc/sim/batched.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/study/config.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/study/runner.hpp"
#include "quadmc/study/study_plan.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
// The nothrow forms too (std::stable_sort's buffer uses them): every form that can
// reach the replaced operator delete below must come from the same malloc.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept {
  return operator new(n, t);
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace quadmc {
namespace {

long allocations_of(const Scenario& sc, const Variant& v, Trace* trace) {
  const long before = g_allocations.load();
  const SimulationResult r = simulate(sc, v, trace);
  const long after = g_allocations.load();
  EXPECT_EQ(r.status, Status::kOk) << v.name << " " << r.message;
  return after - before;
}

Scenario busy(PlantKind p, double duration) {
  Scenario sc;
  sc.plant = p;
  sc.sim.duration_s = duration;
  // Mild disturbances so every term of the loop is active and every variant runs to the
  // end.
  sc.disturbance.force.amplitude = {0.5, 0.5, 0.5};
  sc.disturbance.torque.amplitude = {0.3, 0.3, 0.3};
  if (p == PlantKind::kSmc2) sc.disturbance.force.amplitude = {1.0, 0.0, 0.0};
  if (p == PlantKind::kAttitude) sc.initial.omega_mode = OmegaInit::kReference;
  return sc;
}

TEST(Allocation, UntracedSimulationAllocatesNothingInTheLoop) {
  for (PlantKind p : {PlantKind::kQuadrotor, PlantKind::kIntegrator3,
                      PlantKind::kAttitude, PlantKind::kSmc2}) {
    for (const auto& name : variant_names(p)) {
      const Variant v = parse_variant(p, name);
      const long short_run = allocations_of(busy(p, 0.5), v, nullptr);
      const long long_run = allocations_of(busy(p, 5.0), v, nullptr);
      EXPECT_EQ(short_run, long_run) << plant_name(p) << " " << name;
      EXPECT_EQ(long_run, 0) << plant_name(p) << " " << name;
    }
  }
}

// The batched engine (docs/design.md, "Batched engine"): a run of W lanes allocates
// nothing once its thread has run one batch, whatever the length, for every cascade, lee
// and pid.
TEST(Allocation, BatchedSimulationAllocatesNothingInTheLoop) {
  const int w = batch_width();
  int cascades = 0;
  for (const auto& name : variant_names(PlantKind::kQuadrotor)) {
    const Variant v = parse_variant(PlantKind::kQuadrotor, name);
    std::vector<Scenario> shorts(w, busy(PlantKind::kQuadrotor, 0.5)),
        longs(w, busy(PlantKind::kQuadrotor, 5.0));
    std::vector<const Scenario*> ps, pl;
    for (int i = 0; i < w; ++i) {
      shorts[i].vehicle.mass_kg = longs[i].vehicle.mass_kg = 0.6 + 0.02 * i;
      ps.push_back(&shorts[i]);
      pl.push_back(&longs[i]);
    }
    ASSERT_TRUE(batchable(shorts[0], v)) << name;
    ++cascades;
    std::vector<SimulationResult> out(w);
    simulate_batch(ps.data(), w, v, out.data());  // this thread's buffers
    const long before = g_allocations.load();
    simulate_batch(ps.data(), w, v, out.data());
    const long short_run = g_allocations.load() - before;
    simulate_batch(pl.data(), w, v, out.data());
    const long long_run = g_allocations.load() - before - short_run;
    for (const SimulationResult& r : out) EXPECT_EQ(r.status, Status::kOk) << r.message;
    EXPECT_EQ(short_run, 0) << name;
    EXPECT_EQ(long_run, 0) << name;
  }
  EXPECT_EQ(cascades, 12);
}

TEST(Allocation, RotorMixerPathAllocatesNothing) {
  const Variant v = parse_variant(PlantKind::kQuadrotor, "rteel+bs");
  Scenario a = busy(PlantKind::kQuadrotor, 0.5), b = busy(PlantKind::kQuadrotor, 5.0);
  a.vehicle.mixer = b.vehicle.mixer = true;
  EXPECT_EQ(allocations_of(a, v, nullptr), 0);
  EXPECT_EQ(allocations_of(b, v, nullptr), 0);
}

TEST(Allocation, TracedSimulationAllocatesOnlyUpFront) {
  const Variant v = parse_variant(PlantKind::kQuadrotor, "rteel+asbs2");
  Trace a, b;
  const long short_run = allocations_of(busy(PlantKind::kQuadrotor, 0.5), v, &a);
  const long long_run = allocations_of(busy(PlantKind::kQuadrotor, 5.0), v, &b);
  EXPECT_EQ(short_run, long_run);  // columns reserved once, no growth per step
  EXPECT_GT(long_run, 0);
  EXPECT_EQ(b.rows(), 5001u);
}

// A study's per-sample path (scenario from the sampled values, validation, simulation,
// metrics, result) allocates nothing once each thread has run one sample.
TEST(Allocation, StudySamplePathAllocatesNothingPerSample) {
  const StudyPlan plan = make_plan(build_config({
      {"study.samples", "40", "t"},
      {"study.sampler", "lhs", "t"},
      {"study.variants", "rteel+asbs2, teel+sbs", "t"},
      {"scenario.duration_s", "0.01", "t"},
      {"sample.vehicle.mass", "scale_uniform(0.8, 1.2)", "t"},
      {"sample.vehicle.inertia_xx", "scale_uniform(0.5, 1.5)", "t"},
      {"sample.disturbance.force.amplitude", "uniform(0, 2)", "t"},
      {"sample.disturbance.torque.frequency", "loguniform(0.1, 10)", "t"},
      {"sample.gains.translational.K", "scale_normal(1, 0.1)", "t"},
      {"sweep.vehicle.inertia_scale", "0.5, 2", "t"},
  }));
  const SampleGenerator gen(plan);
  run_sample(gen, 0, 0, plan.variants[0], nullptr);  // this thread's buffers
  const long before = g_allocations.load();
  for (std::uint64_t i = 1; i < 40; ++i)
    for (std::uint64_t p = 0; p < 2; ++p)
      for (const Variant& v : plan.variants) {
        const SimulationResult r = run_sample(gen, i, p, v, nullptr);
        EXPECT_EQ(r.status, Status::kOk) << r.message;
      }
  EXPECT_EQ(g_allocations.load() - before, 0);
  // The allocation-free path gives the same scenario as the general one.
  Scenario sc;
  for (std::uint64_t i : {0u, 17u, 39u}) {
    gen.fill_scenario(i, 1, sc);
    EXPECT_EQ(scenario_to_ini(sc), scenario_to_ini(gen.scenario(i, 1))) << i;
  }
}

}  // namespace
}  // namespace quadmc
