// Google Benchmark programs (built by CMake, not run by ctest; scripts/bench.sh runs
// them): the plant derivative, one closed-loop step of each attitude law with the robust
// translational law (scalar engine), a batch of rteel+asbs2 (batched engine) and a whole
// 10 s hover simulation; and the cost of subset simulation (quadmc rare) per probability
// level on a linear limit state, with crude Monte Carlo's cost for the same precision.

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "quadmc/math/rotation.hpp"
#include "quadmc/model/quadrotor_dynamics.hpp"
#include "quadmc/sim/batched.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/study/subset_simulation.hpp"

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

// One closed-loop step (controller + 4 RK4 stages + metrics) of the scalar engine,
// measured over a 1 s run of the registry's variant (the product's code).
void BM_ClosedLoopStep(benchmark::State& st, const char* variant) {
  const Scenario sc = reference_case(1.0);
  const Variant v = parse_variant(PlantKind::kQuadrotor, variant);
  std::uint64_t steps = 0;
  for (auto _ : st) {
    const SimulationResult r = simulate(sc, v);
    benchmark::DoNotOptimize(r.metrics);
    steps += r.steps;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(steps));
  st.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_ClosedLoopStep, rteel_bs, "rteel+bs")->Name("BM_ClosedLoopStep/rteel+bs");
BENCHMARK_CAPTURE(BM_ClosedLoopStep, rteel_abs, "rteel+abs")
    ->Name("BM_ClosedLoopStep/rteel+abs");
BENCHMARK_CAPTURE(BM_ClosedLoopStep, rteel_sbs, "rteel+sbs")
    ->Name("BM_ClosedLoopStep/rteel+sbs");
BENCHMARK_CAPTURE(BM_ClosedLoopStep, rteel_asbs1, "rteel+asbs1")
    ->Name("BM_ClosedLoopStep/rteel+asbs1");
BENCHMARK_CAPTURE(BM_ClosedLoopStep, rteel_asbs2, "rteel+asbs2")
    ->Name("BM_ClosedLoopStep/rteel+asbs2");

// The batched engine: one batch of the active path's width (each lane its own mass),
// 1 s, per lane-step.
void BM_BatchedStep(benchmark::State& st, const char* variant) {
  const int w = batch_width();
  std::vector<Scenario> scs(static_cast<std::size_t>(w), reference_case(1.0));
  std::vector<const Scenario*> ps;
  for (int i = 0; i < w; ++i) {
    scs[static_cast<std::size_t>(i)].vehicle.mass_kg *= 1.0 + 0.01 * i;
    ps.push_back(&scs[static_cast<std::size_t>(i)]);
  }
  const Variant v = parse_variant(PlantKind::kQuadrotor, variant);
  std::vector<SimulationResult> out(static_cast<std::size_t>(w));
  std::uint64_t steps = 0;
  for (auto _ : st) {
    simulate_batch(ps.data(), w, v, out.data());
    benchmark::DoNotOptimize(out.data());
    for (const SimulationResult& r : out) steps += r.steps;
  }
  st.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_BatchedStep, rteel_asbs2, "rteel+asbs2")
    ->Name("BM_BatchedStep/rteel+asbs2");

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

// Subset simulation (N = 1000, p0 = 0.1, seed 1) of P(sum(u) / sqrt(10) >= beta), u
// standard normal in 10 dimensions: P = Phi(-beta) exactly. Counters: the estimate, the
// simulations it took, its coefficient of variation (Au & Beck's, and the bound the
// interval uses), and the simulations crude Monte Carlo needs for the bound's precision,
// (1 - P) / (P cov_max^2). The argument is 100 beta.
void BM_SubsetSimulation(benchmark::State& st) {
  const double beta = static_cast<double>(st.range(0)) / 100.0;
  SubsetParams p;
  SubsetResult r;
  for (auto _ : st) {
    r = subset_simulation(10, beta, p, [](const double* u, std::size_t n, double* s) {
      for (std::size_t k = 0; k < n; ++k) {
        double sum = 0.0;
        for (int i = 0; i < 10; ++i) sum += u[k * 10 + i];
        s[k] = sum / std::sqrt(10.0);
      }
    });
    // Not DoNotOptimize(r.probability): with GCC 12 and Debian's benchmark 1.7.1 the
    // double read back garbage (0, 3e-322, inf) after it.
    benchmark::DoNotOptimize(r.evaluations);
  }
  st.counters["exact"] = 0.5 * std::erfc(beta / std::sqrt(2.0));
  st.counters["estimate"] = r.probability;
  st.counters["sims"] = static_cast<double>(r.evaluations);
  st.counters["cov"] = r.cov;
  st.counters["cov_max"] = r.cov_max;
  st.counters["crude_sims"] =
      (1.0 - r.probability) / (r.probability * r.cov_max * r.cov_max);
}
// P = 1e-2, 1e-3, 1e-4, 1e-5, 1e-6
BENCHMARK(BM_SubsetSimulation)->Arg(233)->Arg(309)->Arg(372)->Arg(426)->Arg(475)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace quadmc

BENCHMARK_MAIN();
