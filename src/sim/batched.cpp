// The batched engine's baseline side (docs/design.md, "Batched engine"): which cases it
// runs, the per-lane inputs in double, and the dispatch to the active instruction-set
// path's loops (src/simd/path_*.cpp, src/sim/batched_cascade.hpp).
#include "quadmc/sim/batched.hpp"

#include <atomic>
#include <exception>
#include <stdexcept>
#include <vector>

#include "plants/quadrotor.hpp"
#if defined(QUADMC_BATCH_GENERIC)
#include "batched_cascade.hpp"
#include "quadmc/control/attitude/abs.hpp"
#include "quadmc/control/attitude/asbs1.hpp"
#include "quadmc/control/attitude/asbs2.hpp"
#include "quadmc/control/attitude/bs.hpp"
#include "quadmc/control/attitude/sbs.hpp"
#include "quadmc/control/translational/robust_teel.hpp"
#include "quadmc/control/translational/teel.hpp"
#endif
#include "quadmc/control/attitude_backstepping.hpp"
#include "quadmc/math/simd.hpp"

namespace quadmc {

#if defined(QUADMC_BATCH_GENERIC)
// Sanitizer and fuzzing builds: the loops on the generic batch type (lane-by-lane math
// through the active path's one-lane functions: the same bits), built here for the
// baseline instruction set.
namespace {
template <int W>
void run_generic(std::size_t cascade, const batched::CascadeLane* in, int n) {
  using B = qm::Batch<W, 0>;
  using translational::RobustTeel;
  using translational::Teel;
  switch (cascade) {
    case 0:
      return batched::run_cascade<B, Teel, attitude::Bs>(in, n);
    case 1:
      return batched::run_cascade<B, Teel, attitude::Abs>(in, n);
    case 2:
      return batched::run_cascade<B, Teel, attitude::Sbs>(in, n);
    case 3:
      return batched::run_cascade<B, Teel, attitude::Asbs1>(in, n);
    case 4:
      return batched::run_cascade<B, Teel, attitude::Asbs2>(in, n);
    case 5:
      return batched::run_cascade<B, RobustTeel, attitude::Bs>(in, n);
    case 6:
      return batched::run_cascade<B, RobustTeel, attitude::Abs>(in, n);
    case 7:
      return batched::run_cascade<B, RobustTeel, attitude::Sbs>(in, n);
    case 8:
      return batched::run_cascade<B, RobustTeel, attitude::Asbs1>(in, n);
    case 9:
      return batched::run_cascade<B, RobustTeel, attitude::Asbs2>(in, n);
    default:
      return;
  }
}
}  // namespace
#else
namespace simd {
void run_cascade_batch_baseline(std::size_t cascade, const batched::CascadeLane*, int);
void run_cascade_batch_avx2(std::size_t cascade, const batched::CascadeLane*, int);
void run_cascade_batch_avx512(std::size_t cascade, const batched::CascadeLane*, int);
}  // namespace simd
#endif

namespace {
// The cascades are the first 2 x 5 variants of the quadrotor row (src/sim/registry.cpp).
constexpr std::size_t kCascades = 10;
}  // namespace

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
  return v.plant == PlantKind::kQuadrotor && sc.plant == PlantKind::kQuadrotor &&
         v.index < kCascades && !sc.vehicle.mixer && !(sc.actuator.motor_tau_s > 0.0) &&
         !sc.actuator.delay() && !sc.sensor.active() && !sc.wind.drag();
}

bool same_batch(const Scenario& a, const Scenario& b) {
  return a.sim.duration_s == b.sim.duration_s &&
         a.sim.controller_rate_hz == b.sim.controller_rate_hz &&
         a.sim.substeps == b.sim.substeps && a.steps() == b.steps() &&
         a.trajectory == b.trajectory && a.fail.overturn == b.fail.overturn &&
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
    thread_local std::vector<batched::CascadeLane> lanes;
    lanes.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const Scenario& sc = *scs[i];
      if (!batchable(sc, v) || !same_batch(sc, *scs[0]))
        throw std::logic_error("simulate_batch: case not batchable with lane 0");
      const double h = sc.dt() / sc.sim.substeps;
      batched::CascadeLane& l = lanes[static_cast<std::size_t>(i)];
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
        return run_generic<8>(v.index, lanes.data(), n);
      case 4:
        return run_generic<4>(v.index, lanes.data(), n);
      default:
        return run_generic<2>(v.index, lanes.data(), n);
    }
#else
    switch (simd::path()) {
      case simd::Path::kAvx512:
        return simd::run_cascade_batch_avx512(v.index, lanes.data(), n);
      case simd::Path::kAvx2:
        return simd::run_cascade_batch_avx2(v.index, lanes.data(), n);
      case simd::Path::kBaseline:
      default:
        return simd::run_cascade_batch_baseline(v.index, lanes.data(), n);
    }
#endif
  } catch (const std::exception& e) {
    for (int i = 0; i < n; ++i) {
      out[i] = SimulationResult{};
      out[i].status = Status::kError;
      out[i].message = e.what();
      out[i].metrics.fill(NAN);
    }
  }
}

}  // namespace quadmc
