#pragma once
/// @file
/// Writes one `quadmc simulate` run: /trace/*, /metrics/*, /status and root provenance.
/// The file is written under a temporary name and renamed when complete, so a crash never
/// leaves a half-written file under the requested name.

#include <string>

#include "quadmc/io/provenance.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"

namespace quadmc {

/// Writes the run to `path`; throws h5::Error (or std::runtime_error) when it cannot.
void write_simulation(const std::string& path, const Provenance& prov, PlantKind plant,
                      const std::string& variant, const SimulationResult& r,
                      const Trace& trace);

}  // namespace quadmc
