// The batched engine's baseline side (docs/design.md, "Batched engine"): which cases it
// runs, the per-lane inputs in double, and the dispatch to the active instruction-set
// path's loops (src/simd/path_*.cpp, src/sim/batched_loop.hpp).
#include "quadmc/sim/batched.hpp"

#include <atomic>
#include <bit>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <vector>

#include "plants/quadrotor.hpp"
#if defined(QUADMC_BATCH_GENERIC)
#include "batched_loop.hpp"
#endif
#include "quadmc/control/attitude_backstepping.hpp"
#include "quadmc/math/simd.hpp"

namespace quadmc {

// Sanitizer and fuzzing builds (QUADMC_BATCH_GENERIC) run the loops on the generic batch
// type (lane-by-lane math through the active path's one-lane functions: the same bits),
// built here for the baseline instruction set; other builds those of the path units.
#if !defined(QUADMC_BATCH_GENERIC)
namespace simd {
void run_batch_baseline(std::size_t variant, const batched::QuadrotorLane*, int);
void run_batch_avx2(std::size_t variant, const batched::QuadrotorLane*, int);
void run_batch_avx512(std::size_t variant, const batched::QuadrotorLane*, int);
}  // namespace simd
#endif

const char* engine_name(Engine e) { return e == Engine::kScalar ? "scalar" : "batched"; }

Engine parse_engine(const std::string& name) {
  if (name == "scalar") return Engine::kScalar;
  if (name == "batched") return Engine::kBatched;
  throw std::invalid_argument("--engine = '" + name + "': expected scalar or batched");
}

namespace {
std::atomic<Engine> g_engine{Engine::kBatched};
}  // namespace
Engine engine() { return g_engine.load(std::memory_order_relaxed); }
void set_engine(Engine e) { g_engine.store(e, std::memory_order_relaxed); }

int batch_width() { return simd::lanes(simd::path()); }

bool batchable(const Scenario& sc, const Variant& v) {
  // The cascades are the first 2 x 5 variants of the quadrotor row, then lee and pid
  // (src/sim/registry.cpp); the name guards the number.
  const bool law = v.index < batched::kBatchedCascades ||
                   (v.index == batched::kBatchedLee && v.name == "lee") ||
                   (v.index == batched::kBatchedPid && v.name == "pid");
  return v.plant == PlantKind::kQuadrotor && sc.plant == PlantKind::kQuadrotor && law &&
         !sc.vehicle.mixer && !(sc.actuator.motor_tau_s > 0.0) && !sc.actuator.delay() &&
         !sc.sensor.active() && !sc.wind.drag();
}

namespace {
void fail_all(SimulationResult* out, int n, const char* what) {
  for (int i = 0; i < n; ++i) {
    out[i] = SimulationResult{};
    out[i].status = Status::kError;
    out[i].message = what;
    out[i].metrics.fill(NAN);
  }
}
// Bitwise equality of the reference parameters (lane 0's serve every lane, so -0 and +0
// must not be confused).
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool same_trajectory(const TrajectoryParams& a, const TrajectoryParams& b) {
  return a.kind == b.kind && same_bits(a.climb_m, b.climb_m) &&
         same_bits(a.climb_tau_s, b.climb_tau_s) && same_bits(a.ax_m, b.ax_m) &&
         same_bits(a.ay_m, b.ay_m) && same_bits(a.px_s, b.px_s) &&
         same_bits(a.py_s, b.py_s) && same_bits(a.t0_s, b.t0_s) &&
         same_bits(a.yaw_rad, b.yaw_rad) && same_bits(a.yaw_rate_rad_s, b.yaw_rate_rad_s);
}
}  // namespace

bool same_batch(const Scenario& a, const Scenario& b) {
  return a.sim.duration_s == b.sim.duration_s &&
         a.sim.controller_rate_hz == b.sim.controller_rate_hz &&
         a.sim.substeps == b.sim.substeps && a.steps() == b.steps() &&
         same_trajectory(a.trajectory, b.trajectory) &&
         a.fail.overturn == b.fail.overturn &&
         a.translational.saturation == b.translational.saturation &&
         a.translational.switching.kind == b.translational.switching.kind &&
         a.translational.inner_sign == b.translational.inner_sign &&
         a.attitude.switching.kind == b.attitude.switching.kind &&
         a.attitude.model_compensation == b.attitude.model_compensation;
}

namespace batched {
bool check_lane(const FailureLimits& fail, double error, const Eigen::Vector3d& w,
                double r33, double t, SimulationResult& res) {
  return QuadrotorPlant::check_values(fail, error, w, r33, t, res);
}
}  // namespace batched

void simulate_batch(const Scenario* const* scs, int n, const Variant& v,
                    SimulationResult* out) {
  try {
    if (n < 1 || n > batch_width())
      throw std::logic_error("simulate_batch: lane count out of range");
    thread_local std::vector<batched::QuadrotorLane> lanes;
    lanes.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const Scenario& sc = *scs[i];
      if (!batchable(sc, v) || !same_batch(sc, *scs[0]))
        throw std::logic_error("simulate_batch: case not batchable with lane 0");
      const double h = sc.dt() / sc.sim.substeps;
      batched::QuadrotorLane& l = lanes[static_cast<std::size_t>(i)];
      l.sc = &sc;
      l.body = QuadrotorModel(sc.vehicle);
      l.force = DisturbanceStepper(sc.disturbance.force, h);
      l.torque = DisturbanceStepper(sc.disturbance.torque, h);
      l.filter = CommandFilter(sc.filter, sc.dt());
      l.a0 = coriolis_coefficients(sc.nominal.inertia_kgm2);
      l.x0 = QuadrotorPlant::body_initial_state(sc);
      l.out = &out[i];
    }
#if defined(QUADMC_BATCH_GENERIC)
    switch (batch_width()) {
      case 8:
        return batched::run_batched_index<qm::Batch<8, 0>>(v.index, lanes.data(), n);
      case 4:
        return batched::run_batched_index<qm::Batch<4, 0>>(v.index, lanes.data(), n);
      default:
        return batched::run_batched_index<qm::Batch<2, 0>>(v.index, lanes.data(), n);
    }
#else
    switch (simd::path()) {
      case simd::Path::kAvx512:
        return simd::run_batch_avx512(v.index, lanes.data(), n);
      case simd::Path::kAvx2:
        return simd::run_batch_avx2(v.index, lanes.data(), n);
      case simd::Path::kBaseline:
      default:
        return simd::run_batch_baseline(v.index, lanes.data(), n);
    }
#endif
  } catch (const std::exception& e) {
    fail_all(out, n, e.what());
  } catch (...) {
    fail_all(out, n, "unknown exception");
  }
}

}  // namespace quadmc
