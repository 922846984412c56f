#pragma once
/// @file
/// Entry point of one simulation: dispatches once on (plant, variant) to the monomorphic
/// closed loop of that combination, and turns exceptions into status `error`.

#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"
#include "quadmc/sim/variant.hpp"

namespace quadmc {

/// Runs one closed-loop simulation. Never throws: internal errors give Status::kError
/// with the message. `trace` may be null. Thread safe (all state is local). Precondition:
/// sc.validate() passed and v.plant == sc.plant.
SimulationResult simulate(const Scenario& sc, const Variant& v, Trace* trace = nullptr);

/// Whether metric m is defined on plant p (others are not written to result files).
bool metric_applies(PlantKind p, Metric m);

/// Unit of metric m on plant p: the tracking error is a position [m] on the quadrotor,
/// Euler angles [rad] on the attitude plant and the dimensionless state x1 on the small
/// example plants, whose input u is dimensionless too.
const char* metric_unit(PlantKind p, Metric m);

}  // namespace quadmc
