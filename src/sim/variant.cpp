#include "quadmc/sim/variant.hpp"

#include <stdexcept>

namespace quadmc {

namespace {

constexpr AttitudeLaw kAttLaws[] = {AttitudeLaw::kBs, AttitudeLaw::kAbs,
                                    AttitudeLaw::kSbs, AttitudeLaw::kAsbs1,
                                    AttitudeLaw::kAsbs2};
constexpr SmcLaw kSmcLaws[] = {SmcLaw::kSmc, SmcLaw::kAsmc1, SmcLaw::kAsmc2,
                               SmcLaw::kSbs1, SmcLaw::kSbs2};
constexpr TranslationalLaw kTransLaws[] = {TranslationalLaw::kTeel,
                                           TranslationalLaw::kRobustTeel};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

std::vector<std::string> variant_names(PlantKind plant) {
  std::vector<std::string> v;
  switch (plant) {
    case PlantKind::kQuadrotor:
      for (auto t : kTransLaws)
        for (auto a : kAttLaws)
          v.push_back(translational_law_name(t) + "+" + attitude_law_name(a));
      break;
    case PlantKind::kIntegrator3:
      for (auto t : kTransLaws) v.push_back(translational_law_name(t));
      break;
    case PlantKind::kAttitude:
      for (auto a : kAttLaws) v.push_back(attitude_law_name(a));
      break;
    case PlantKind::kSmc2:
      for (auto s : kSmcLaws) v.push_back(smc_law_name(s));
      break;
  }
  return v;
}

Variant parse_variant(PlantKind plant, const std::string& name) {
  Variant v;
  v.plant = plant;
  v.name = name;
  switch (plant) {
    case PlantKind::kQuadrotor:
      for (auto t : kTransLaws)
        for (auto a : kAttLaws)
          if (name == translational_law_name(t) + "+" + attitude_law_name(a)) {
            v.translational = t;
            v.attitude = a;
            return v;
          }
      break;
    case PlantKind::kIntegrator3:
      for (auto t : kTransLaws)
        if (name == translational_law_name(t)) {
          v.translational = t;
          return v;
        }
      break;
    case PlantKind::kAttitude:
      for (auto a : kAttLaws)
        if (name == attitude_law_name(a)) {
          v.attitude = a;
          return v;
        }
      break;
    case PlantKind::kSmc2:
      for (auto s : kSmcLaws)
        if (name == smc_law_name(s)) {
          v.smc = s;
          return v;
        }
      break;
  }
  throw std::invalid_argument("unknown variant '" + name + "' for plant " +
                              plant_name(plant) +
                              " (valid: " + join(variant_names(plant)) + ")");
}

}  // namespace quadmc
