#pragma once
/// @file
/// The batched engine (docs/design.md, "Batched engine"): several samples of one variant
/// per run, one per SIMD lane of the instruction-set path chosen at start
/// (math/simd.hpp), each lane giving the scalar engine's result bit for bit. It is the
/// one closed loop (src/sim/closed_loop.hpp) on the path's batch type; every variant
/// whose controller runs on a batch type has it (all but the smc2 laws), with every
/// feature (mixer, motor lag, transport delay, sensor noise, wind and drag, traces).

#include <string>

#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"
#include "quadmc/sim/variant.hpp"

namespace quadmc {

/// Simulation engine of `quadmc run` (`--engine`).
enum class Engine {
  kScalar,   ///< one sample at a time (the closed loop on double)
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

/// True when variant v has a batched engine on the active path (asks its registry
/// entry; `quadmc list` shows it).
bool batched_variant(const Variant& v);
/// True when the batched engine runs this (validated) scenario under variant v.
bool batchable(const Scenario& sc, const Variant& v);
/// True when a and b can share a batch of variant v: the same time grid, reference and
/// the settings that select the plant's and the controller's code (the variant's
/// registry entry decides).
bool same_batch(const Scenario& a, const Scenario& b, const Variant& v);

/// Runs n <= batch_width() batchable scenarios under variant v, writing out[i] for scs[i]
/// (and its time series to traces[i] when traces and traces[i] are set): the results
/// simulate(*scs[i], v, traces[i]) gives, bit for bit. Lanes that cannot share a batch
/// run one by one. Never throws (an internal error gives every lane Status::kError).
void simulate_batch(const Scenario* const* scs, int n, const Variant& v,
                    SimulationResult* out, Trace* const* traces = nullptr);

}  // namespace quadmc
