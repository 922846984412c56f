// Google Benchmark programs (built by CMake, not run by ctest; scripts/bench.sh runs
// them): the plant derivative, one closed-loop step of each attitude law with the robust
// translational law, and a whole 10 s hover simulation.

#include <benchmark/benchmark.h>

#include "quadmc/control/attitude/abs.hpp"
#include "quadmc/control/attitude/asbs1.hpp"
#include "quadmc/control/attitude/asbs2.hpp"
#include "quadmc/control/attitude/bs.hpp"
#include "quadmc/control/attitude/sbs.hpp"
#include "quadmc/control/translational/robust_teel.hpp"
#include "quadmc/math/rotation.hpp"
#include "quadmc/model/quadrotor_dynamics.hpp"
#include "quadmc/sim/simulate.hpp"
#include "sim/closed_loop.hpp"
#include "sim/controllers/cascade.hpp"

namespace quadmc {
namespace {

// The reference case of the performance targets: hover, 1 kHz, RK4 with one substep,
// unit sinusoidal force and torque disturbances (so every term of the loop is active).
Scenario reference_case(double duration_s) {
  Scenario sc;
  sc.sim.duration_s = duration_s;
  sc.sim.controller_rate_hz = 1000.0;
  sc.sim.substeps = 1;
  sc.disturbance.force.amplitude = {1.0, 1.0, 1.0};
  sc.disturbance.torque.amplitude = {1.0, 1.0, 1.0};
  sc.validate();
  return sc;
}

void BM_PlantDerivative(benchmark::State& st) {
  const QuadrotorModel m(VehicleParams{});
  QuadrotorState s;
  s.q() = euler_to_quaternion(Eigen::Vector3d(0.1, -0.2, 0.3));
  s.w() = Eigen::Vector3d(0.3, -0.1, 0.2);
  QuadrotorInput in;
  in.thrust_n = 6.4;
  in.torque_nm = Eigen::Vector3d(1e-3, -2e-3, 5e-4);
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.x);
    QuadrotorState::Vector xd = quadrotor_derivative(m, s.x, in);
    benchmark::DoNotOptimize(xd);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_PlantDerivative);

// One closed-loop step (controller + 4 RK4 stages + metrics), measured over a 1 s run.
template <class AL>
void BM_ClosedLoopStep(benchmark::State& st) {
  const Scenario sc = reference_case(1.0);
  std::uint64_t steps = 0;
  for (auto _ : st) {
    const SimulationResult r =
        run_closed_loop<QuadrotorPlant, Cascade<translational::RobustTeel, AL>>(sc,
                                                                                nullptr);
    benchmark::DoNotOptimize(r.metrics);
    steps += r.steps;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(steps));
  st.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK_TEMPLATE(BM_ClosedLoopStep, attitude::Bs)->Name("BM_ClosedLoopStep/rteel+bs");
BENCHMARK_TEMPLATE(BM_ClosedLoopStep, attitude::Abs)->Name("BM_ClosedLoopStep/rteel+abs");
BENCHMARK_TEMPLATE(BM_ClosedLoopStep, attitude::Sbs)->Name("BM_ClosedLoopStep/rteel+sbs");
BENCHMARK_TEMPLATE(BM_ClosedLoopStep, attitude::Asbs1)
    ->Name("BM_ClosedLoopStep/rteel+asbs1");
BENCHMARK_TEMPLATE(BM_ClosedLoopStep, attitude::Asbs2)
    ->Name("BM_ClosedLoopStep/rteel+asbs2");

// A whole 10 s hover through the public entry point (variant dispatch included).
void BM_Hover10s(benchmark::State& st) {
  const Scenario sc = reference_case(10.0);
  const Variant v = parse_variant(PlantKind::kQuadrotor, "rteel+asbs2");
  std::uint64_t steps = 0;
  for (auto _ : st) {
    const SimulationResult r = simulate(sc, v);
    benchmark::DoNotOptimize(r.metrics);
    steps += r.steps;
  }
  st.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Hover10s)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace quadmc

BENCHMARK_MAIN();
