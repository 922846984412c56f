#pragma once
/// @file
/// Controller variants (contract names), all derived from the variant registry
/// (src/sim/registry.cpp). Quadrotor: `<translational>+<attitude>` with translational in
/// {teel, rteel} and attitude in {bs, abs, sbs, asbs1, asbs2}; integrator3: `teel`,
/// `rteel`; attitude plant: `bs` ... `asbs2`; smc2: `smc`, `asmc1`, `asmc2`, `sbs1`,
/// `sbs2`.

#include <cstddef>
#include <string>
#include <vector>

#include "quadmc/sim/metric.hpp"
#include "quadmc/sim/plant_info.hpp"
#include "quadmc/sim/scenario.hpp"

namespace quadmc {

/// A parsed variant of one plant.
struct Variant {
  PlantKind plant{PlantKind::kQuadrotor};
  std::string name;      ///< canonical contract name
  std::size_t index{0};  ///< position among the plant's variants in the registry
};

/// Parses a variant name for a plant; throws std::invalid_argument listing the valid
/// names.
Variant parse_variant(PlantKind plant, const std::string& name);
/// All valid variant names of a plant, in registry order.
std::vector<std::string> variant_names(PlantKind plant);

/// Unit of metric `m` for variant `v`: that of the plant (metric_unit(PlantKind,
/// Metric)), except the gain metrics, which take the unit of the law's gain (rad/s^2 for
/// K-hat of sbs/asbs1/asbs2, "1" for a-hat of abs and for the dimensionless smc2 plant).
const char* metric_unit(const Variant& v, Metric m);

}  // namespace quadmc
