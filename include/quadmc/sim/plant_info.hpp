#pragma once
/// @file
/// What the variant registry (src/sim/registry.cpp) knows about each plant: its name,
/// default variant, which metrics are defined on it and in which units.

#include <string>
#include <vector>

#include "quadmc/sim/metric.hpp"
#include "quadmc/sim/scenario.hpp"

namespace quadmc {

/// Names of the plants (`scenario.plant`), in PlantKind order.
const std::vector<std::string>& plant_names();
/// Plant by name; throws std::invalid_argument listing the known names.
PlantKind parse_plant(const std::string& name);
/// Name of a plant.
std::string plant_name(PlantKind p);
/// The variant `simulate` runs when neither --variant nor study.variants names one.
std::string default_variant(PlantKind p);

/// Whether metric m is defined on plant p (others are not written to result files).
bool metric_applies(PlantKind p, Metric m);
/// Unit of metric m on plant p: the tracking error is a position [m] on the quadrotor,
/// Euler angles [rad] on the attitude plant and the dimensionless state x1 on the small
/// example plants, whose input u is dimensionless too. The gain metrics' unit depends on
/// the law: this gives "per law"; use metric_unit(const Variant&, Metric) (variant.hpp).
const char* metric_unit(PlantKind p, Metric m);
/// Number of defined elements of the per-axis gain_* metrics on plant p (3, or 1 for
/// the single adaptive gain of smc2).
int gain_width(PlantKind p);

}  // namespace quadmc
