#pragma once
/// @file
/// Result of one closed-loop simulation.

#include <cstdint>
#include <string>

#include "quadmc/sim/metrics.hpp"
#include "quadmc/sim/status.hpp"

namespace quadmc {

/// Outcome, metrics and work done by one simulation.
struct SimulationResult {
  Status status{Status::kNotRun};
  MetricValues metrics{};   ///< NaN where not applicable
  std::string message;      ///< failure detail (status error / singular ...)
  std::uint64_t steps{0};   ///< control periods simulated
  double simulated_s{0.0};  ///< simulated time [s]
};

}  // namespace quadmc
