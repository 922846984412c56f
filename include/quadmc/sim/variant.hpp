#pragma once
/// @file
/// Controller variants (contract names). Quadrotor: `<translational>+<attitude>` with
/// translational in {teel, rteel} and attitude in {bs, abs, sbs, asbs1, asbs2};
/// integrator3: `teel`, `rteel`; attitude plant: `bs` ... `asbs2`;
/// smc2: `smc`, `asmc1`, `asmc2`, `sbs1`, `sbs2`.

#include <string>
#include <vector>

#include "quadmc/control/attitude_backstepping.hpp"
#include "quadmc/control/nested_saturation.hpp"
#include "quadmc/control/smc.hpp"
#include "quadmc/sim/scenario.hpp"

namespace quadmc {

/// A parsed variant for one plant.
struct Variant {
  PlantKind plant{PlantKind::kQuadrotor};
  TranslationalLaw translational{TranslationalLaw::kRobustTeel};
  AttitudeLaw attitude{AttitudeLaw::kAsbs2};
  SmcLaw smc{SmcLaw::kSmc};
  std::string name;  ///< canonical contract name
};

/// Parses a variant name for a plant; throws std::invalid_argument listing the valid
/// names.
Variant parse_variant(PlantKind plant, const std::string& name);
/// All valid variant names of a plant, in a stable order.
std::vector<std::string> variant_names(PlantKind plant);

}  // namespace quadmc
