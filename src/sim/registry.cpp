// The variant registry (docs/design.md, "Variant registry"): one table of plants and the
// variants each runs, built at start-up from src/sim/registry.def (cmake/registry.cmake
// generates the table, registry_table.inc, and one translation unit per variant, whose
// entry carries its own entry points). Variant names, parsing, dispatch, metric
// applicability and units, default variants and the plant-specific theory checks all
// derive from it.
//
//   Adding a law:        its header + one QUADMC_LAW line in src/sim/registry.def (+ its
//                        gains keys in src/study/parameters.cpp if it has new ones).
//   Adding a plant:      its header (src/sim/plants/) + a PlantKind value + a QUADMC_PLANT
//                        and a QUADMC_ROW line.
//   At run time:         register_variant (tests, plug-ins).

#include <cctype>
#include <exception>
#include <mutex>
#include <stdexcept>

#include "plants/attitude.hpp"
#include "plants/integrator3.hpp"
#include "plants/quadrotor.hpp"
#include "plants/smc2.hpp"
#include "quadmc/sim/batched.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/sim/suggestion.hpp"
#include "quadmc/sim/theory_checks.hpp"
#include "variant_entry.hpp"

namespace quadmc {

// The variants' entry functions (one per generated translation unit).
#define QUADMC_REGISTRY_PLANT(Type)
#define QUADMC_REGISTRY_VARIANT(fn) const VariantEntry& fn();
#include "variants/registry_table.inc"
#undef QUADMC_REGISTRY_PLANT
#undef QUADMC_REGISTRY_VARIANT

namespace {

struct PlantEntry {
  PlantKind kind;
  std::string name, default_variant;
  int gain_width;
  bool (*applies)(Metric);
  const char* (*unit)(Metric);
  void (*checks)(const Scenario&, std::vector<TheoryCheck>&);
  std::vector<VariantEntry> variants;
};

template <class P>
PlantEntry plant_entry() {
  return {P::kKind,         P::kName,           P::kDefaultVariant, P::kGainWidth,
          &P::metric_applies, &P::metric_unit, &P::theory_checks, {}};
}

std::vector<PlantEntry> build() {
  std::vector<PlantEntry> rows;
#define QUADMC_REGISTRY_PLANT(Type) rows.push_back(plant_entry<Type>());
#define QUADMC_REGISTRY_VARIANT(fn) rows.back().variants.push_back(fn());
#include "variants/registry_table.inc"
#undef QUADMC_REGISTRY_PLANT
#undef QUADMC_REGISTRY_VARIANT
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (static_cast<std::size_t>(rows[i].kind) != i)
      throw std::logic_error("variant registry: plant rows out of PlantKind order");
    for (const VariantEntry& v : rows[i].variants)
      if (v.plant != rows[i].kind)
        throw std::logic_error("variant registry: " + v.name + " in the wrong plant row");
  }
  return rows;
}

std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::vector<PlantEntry>& mutable_registry() {
  static std::vector<PlantEntry> rows = build();
  return rows;
}
const std::vector<PlantEntry>& registry() { return mutable_registry(); }

const PlantEntry& row(PlantKind p) { return registry().at(static_cast<std::size_t>(p)); }

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

SimulationResult error_result(const std::string& message) {
  SimulationResult r;
  r.status = Status::kError;
  r.message = message;
  r.metrics.fill(NAN);
  return r;
}

}  // namespace

void register_variant(const VariantEntry& e) {
  const std::lock_guard<std::mutex> lock(registry_mutex());
  PlantEntry& r = mutable_registry().at(static_cast<std::size_t>(e.plant));
  for (const VariantEntry& v : r.variants)
    if (v.name == e.name)
      throw std::invalid_argument("variant '" + e.name + "' of plant " + r.name +
                                  " is already registered");
  r.variants.push_back(e);
}

const VariantEntry& variant_entry(const Variant& v) {
  return row(v.plant).variants.at(v.index);
}

const std::vector<std::string>& plant_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const PlantEntry& e : registry()) n.push_back(e.name);
    return n;
  }();
  return names;
}

PlantKind parse_plant(const std::string& name) {
  for (const PlantEntry& e : registry())
    if (e.name == name) return e.kind;
  throw std::invalid_argument("unknown plant '" + name + "'" +
                              did_you_mean(nearest_all(name, plant_names())) +
                              " (known: " + join(plant_names()) + ")");
}

std::string plant_name(PlantKind p) { return row(p).name; }
std::string default_variant(PlantKind p) { return row(p).default_variant; }
bool metric_applies(PlantKind p, Metric m) { return row(p).applies(m); }
const char* metric_unit(PlantKind p, Metric m) { return row(p).unit(m); }

const char* metric_unit(const Variant& v, Metric m) {
  const bool gain =
      m == Metric::kGainFinal || m == Metric::kGainMax || m == Metric::kGainMean;
  return gain ? row(v.plant).variants.at(v.index).gain_unit : row(v.plant).unit(m);
}
int gain_width(PlantKind p) { return row(p).gain_width; }

std::vector<std::string> variant_names(PlantKind plant) {
  std::vector<std::string> v;
  for (const VariantEntry& e : row(plant).variants) v.push_back(e.name);
  return v;
}

Variant parse_variant(PlantKind plant, const std::string& name) {
  const auto& vs = row(plant).variants;
  for (std::size_t i = 0; i < vs.size(); ++i)
    if (vs[i].name == name) return {plant, name, i};
  // A suggestion: the same name with '_', '-' or ' ' for '+' and in lower case, else the
  // nearest name of this plant, else the plant the name belongs to.
  std::string normal = name;
  for (char& c : normal) {
    if (c == '_' || c == '-' || c == ' ') c = '+';
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  std::vector<std::string> close;
  for (const std::string& v : variant_names(plant)) {
    if (v.size() > normal.size() &&
        v.compare(v.size() - normal.size(), normal.size(), normal) == 0 &&
        v[v.size() - normal.size() - 1] == '+') {
      close.push_back(v);  // "asbs2" -> "teel+asbs2", "rteel+asbs2"
    }
  }
  if (close.empty()) close = nearest_all(normal, variant_names(plant));
  std::string hint = did_you_mean(close);
  for (const PlantEntry& other : registry()) {
    for (const VariantEntry& v : other.variants) {
      if (other.kind != plant && v.name == normal) {
        hint += (hint.empty() ? "; '" : " '") + v.name +
                "' alone is a variant of plant " + other.name +
                " (scenario.plant = " + other.name + ")";
      }
    }
  }
  throw std::invalid_argument("unknown variant '" + name + "' for plant " +
                              plant_name(plant) + hint +
                              " (valid: " + join(variant_names(plant)) + ")");
}

std::vector<TheoryCheck> check_theory(const Scenario& sc) {
  std::vector<TheoryCheck> out;
  row(sc.plant).checks(sc, out);
  return out;
}

SimulationResult simulate(const Scenario& sc, const Variant& v, Trace* trace) {
  try {
    if (v.plant != sc.plant)
      throw std::logic_error("variant plant differs from scenario plant");
    SimulationResult r;
    const VariantEntry& e = variant_entry(v);
    if (e.run_with != nullptr)
      e.run_with(e.context, sc, trace, r);
    else
      e.run(sc, trace, r);
    return r;
  } catch (const std::exception& e) {
    return error_result(e.what());
  } catch (...) {
    return error_result("unknown exception");
  }
}

}  // namespace quadmc
