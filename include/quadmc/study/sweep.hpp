#pragma once
/// @file
/// Parameter sweeps (`[sweep]` section): each swept key takes a list of values
/// (`0, 0.5, 1`, `linspace(a, b, n)` or `logspace(a, b, n)`); several keys form a
/// Cartesian grid (`mode = grid`, first key varying slowest) or are zipped element by
/// element (`mode = zip`, equal lengths). Every point runs the same N samples.

#include <string>
#include <vector>

#include "quadmc/study/config.hpp"

namespace quadmc {

/// Parses a value list; throws ConfigError naming `key` for empty or malformed lists.
/// linspace(a, b, n): n >= 2 equally spaced values from a to b inclusive;
/// logspace(a, b, n): n >= 2 geometrically spaced values from a to b inclusive (a, b > 0;
/// unlike numpy, a and b are the endpoints, not exponents).
std::vector<double> parse_sweep_values(const std::string& key, const std::string& text);

/// One swept parameter and its values.
struct SweepAxis {
  ParamRef param;
  std::string name;            ///< canonical spelling, dataset name under /sweep
  std::vector<double> values;  ///< its values
};

/// The expanded sweep: P points, each assigning one value per axis.
struct SweepPlan {
  std::vector<SweepAxis> axes;              ///< in config order
  std::vector<std::vector<double>> points;  ///< P x axes.size()
  std::string mode{"grid"};
  bool active() const { return !axes.empty(); }
  std::size_t size() const { return points.empty() ? 1 : points.size(); }
};

/// Expands the config's [sweep] entries (empty plan when none); throws ConfigError for
/// zip lists of unequal length, a key swept twice, or more than 100000 points.
SweepPlan make_sweep(const Config& cfg);

}  // namespace quadmc
