#pragma once
/// @file
/// Result of one closed-loop simulation.

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "quadmc/sim/metric.hpp"
#include "quadmc/sim/status.hpp"

namespace quadmc {

/// Outcome, metrics and work done by one simulation.
struct SimulationResult {
  Status status{Status::kNotRun};
  MetricValues metrics{};   ///< NaN where not applicable
  std::string message;      ///< failure detail (status error / singular ...)
  std::uint64_t steps{0};   ///< control periods simulated
  double simulated_s{0.0};  ///< simulated time [s]
  double fail_time_s{NAN};  ///< time of the failure [s], NaN while ok

  /// Records a failure at time t [s]; the loop then stops.
  void fail(Status s, double t, std::string detail) {
    status = s;
    fail_time_s = t;
    message = std::move(detail);
  }
};

}  // namespace quadmc
