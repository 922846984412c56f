// The time-step loop allocates nothing: a replaced global operator new counts heap
// allocations, and a simulation's count must not depend on the number of steps.
// (Its own binary: the replacement applies to the whole executable.)

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "quadmc/sim/simulate.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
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

}  // namespace
}  // namespace quadmc
