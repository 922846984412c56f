#pragma once
/// @file
/// Entry point of one simulation: dispatches once on the variant to the monomorphic
/// closed loop of its (plant, controller) pair, and turns exceptions into status
/// `error`.

#include "quadmc/sim/plant_info.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"
#include "quadmc/sim/variant.hpp"

namespace quadmc {

/// Runs one closed-loop simulation. Never throws: internal errors give Status::kError
/// with the message. `trace` may be null. Thread safe (all state is local). Precondition:
/// sc.validate() passed and v.plant == sc.plant.
SimulationResult simulate(const Scenario& sc, const Variant& v, Trace* trace = nullptr);

}  // namespace quadmc
