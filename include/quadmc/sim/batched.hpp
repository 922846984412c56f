#pragma once
/// @file
/// The batched engine (docs/design.md, "Batched engine"): several samples of one variant
/// per run, one per SIMD lane of the instruction-set path chosen at start
/// (math/simd.hpp), each lane giving the scalar engine's result bit for bit. Supported:
/// every quadrotor variant (the ten cascades `teel|rteel + bs|abs|sbs|asbs1|asbs2`,
/// `lee` and `pid`), without rotor mixer, motor lag, transport delay, sensor noise, drag or
/// wind; other cases run on the scalar engine.

#include <Eigen/Core>
#include <string>

// The batch type first: the kernels' qualified qm:: calls find the batch overloads only
// when they are declared before the kernel templates.
#include "quadmc/math/batch.hpp"
// (clang-format off keeps this order)
#include "quadmc/control/command_filter.hpp"
#include "quadmc/model/disturbance.hpp"
#include "quadmc/model/quadrotor_dynamics.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/variant.hpp"

namespace quadmc {

/// Simulation engine of `quadmc run` (`--engine`).
enum class Engine {
  kScalar,   ///< one sample at a time (run_closed_loop)
  kBatched,  ///< W samples per run where batchable(), else scalar
};
/// "scalar" / "batched"; parse_engine throws std::invalid_argument naming the value.
const char* engine_name(Engine e);
Engine parse_engine(const std::string& name);

/// The engine of studies in this process (default batched); `run --engine` sets it.
Engine engine();
void set_engine(Engine e);

/// Largest batch width of any path.
inline constexpr int kMaxBatchWidth = 8;
/// Samples per batched run on the active path (8, 4 or 2).
int batch_width();

/// True when the batched engine runs this (validated) scenario under variant v.
bool batchable(const Scenario& sc, const Variant& v);
/// True when a and b can share a batch: the same time grid, reference trajectory and
/// code-selecting settings (both batchable under the same variant).
bool same_batch(const Scenario& a, const Scenario& b);

/// Runs n <= batch_width() batchable, same_batch scenarios under variant v, writing
/// out[i] for scs[i]: the results simulate(*scs[i], v) gives, bit for bit. Never throws
/// (an internal error gives every lane Status::kError).
void simulate_batch(const Scenario* const* scs, int n, const Variant& v,
                    SimulationResult* out);

namespace batched {

/// Registry numbers of the quadrotor variants with a batched loop: the cascades
/// [0, kBatchedCascades), lee and pid.
inline constexpr std::size_t kBatchedCascades = 10;
inline constexpr std::size_t kBatchedLee = 10;
inline constexpr std::size_t kBatchedPid = 11;

/// One lane's inputs, built in double by the baseline unit.
struct QuadrotorLane {
  const Scenario* sc;
  QuadrotorModel body;               ///< the true rigid body
  DisturbanceStepper force, torque;  ///< for the plant step h
  CommandFilter filter;              ///< b3d filter for the control period
  Eigen::Vector3d a0;                ///< nominal Coriolis coefficients
  Eigen::Matrix<double, 13, 1> x0;   ///< initial rigid-body state
  SimulationResult* out;             ///< where the lane's result goes
};

/// QuadrotorPlant::check_values for one lane (out of line: called only when a lane
/// fails).
bool check_lane(const FailureLimits& fail, double error, const Eigen::Vector3d& w,
                double r33, double t, SimulationResult& res);

}  // namespace batched
}  // namespace quadmc
