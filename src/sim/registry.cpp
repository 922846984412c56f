// The variant registry (docs/design.md, "Variant registry"): one table of plants and
// the controllers each runs. Variant names, parsing, dispatch, metric applicability and
// units, default variants and the plant-specific theory checks all derive from it.
//
//   Adding a law:   its header (control/<family>/<law>.hpp) + its type in the law list
//                   below (+ its gains keys in src/study/parameters.cpp).
//   Adding a plant: its header (src/sim/plants/) + a PlantKind value + a row of Table.
//
// This is the only translation unit that instantiates the closed loop.

#include <exception>
#include <stdexcept>

#include "closed_loop.hpp"
#include "controllers/attitude_tracker.hpp"
#include "controllers/cascade.hpp"
#include "controllers/chain_regulator.hpp"
#include "controllers/smc_regulator.hpp"
#include "plants/attitude.hpp"
#include "plants/integrator3.hpp"
#include "plants/quadrotor.hpp"
#include "plants/smc2.hpp"
#include "quadmc/control/attitude/abs.hpp"
#include "quadmc/control/attitude/asbs1.hpp"
#include "quadmc/control/attitude/asbs2.hpp"
#include "quadmc/control/attitude/bs.hpp"
#include "quadmc/control/attitude/sbs.hpp"
#include "quadmc/control/smc2/asmc1.hpp"
#include "quadmc/control/smc2/asmc2.hpp"
#include "quadmc/control/smc2/sbs1.hpp"
#include "quadmc/control/smc2/sbs2.hpp"
#include "quadmc/control/smc2/smc.hpp"
#include "quadmc/control/translational/robust_teel.hpp"
#include "quadmc/control/translational/teel.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/sim/theory_checks.hpp"

namespace quadmc {

namespace {

// ---- type lists ---------------------------------------------------------------------

template <class... T>
struct TypeList {};
template <class... A, class... B>
constexpr TypeList<A..., B...> operator+(TypeList<A...>, TypeList<B...>) {
  return {};
}
// The types of two lists, in order (e.g. a product row plus standalone controllers).
template <class A, class B>
using Concat = decltype(A{} + B{});
// TypeList<C<L>...> for a list L.
template <template <class> class C, class L>
struct EachOf;
template <template <class> class C, class... L>
struct EachOf<C, TypeList<L...>> {
  using type = TypeList<C<L>...>;
};
// TypeList<C<A1, B1>, C<A1, B2>, ..., C<A2, B1>, ...> (first list varying slowest).
template <template <class, class> class C, class A>
struct BindFirst {
  template <class B>
  using type = C<A, B>;
};
template <template <class, class> class C, class L1, class L2>
struct ProductOf;
template <template <class, class> class C, class... A, class L2>
struct ProductOf<C, TypeList<A...>, L2> {
  using type = decltype((TypeList<>{} + ... +
                         typename EachOf<BindFirst<C, A>::template type, L2>::type{}));
};

// ---- the table ----------------------------------------------------------------------

using TranslationalLaws = TypeList<translational::Teel, translational::RobustTeel>;
using AttitudeLaws = TypeList<attitude::Bs, attitude::Abs, attitude::Sbs, attitude::Asbs1,
                              attitude::Asbs2>;
using SmcLaws = TypeList<smc2::Smc, smc2::Asmc1, smc2::Asmc2, smc2::Sbs1, smc2::Sbs2>;

template <class Plant, class Controllers>
struct PlantRow;

// One row per plant, in PlantKind order.
using Table = TypeList<
    PlantRow<QuadrotorPlant, ProductOf<Cascade, TranslationalLaws, AttitudeLaws>::type>,
    PlantRow<Integrator3Plant, EachOf<ChainRegulator, TranslationalLaws>::type>,
    PlantRow<AttitudePlant, EachOf<AttitudeTracker, AttitudeLaws>::type>,
    PlantRow<Smc2Plant, EachOf<SmcRegulator, SmcLaws>::type>>;

// ---- what the table becomes at run time ---------------------------------------------

using RunFn = SimulationResult (*)(const Scenario&, Trace*);

struct VariantEntry {
  std::string name;
  RunFn run;
};

struct PlantEntry {
  PlantKind kind;
  std::string name, default_variant;
  int gain_width;
  bool (*applies)(Metric);
  const char* (*unit)(Metric);
  void (*checks)(const Scenario&, std::vector<TheoryCheck>&);
  std::vector<VariantEntry> variants;
};

template <class Plant, class... C>
struct PlantRow<Plant, TypeList<C...>> {
  static PlantEntry entry() {
    return {
        Plant::kKind,           Plant::kName,
        Plant::kDefaultVariant, Plant::kGainWidth,
        &Plant::metric_applies, &Plant::metric_unit,
        &Plant::theory_checks,  {VariantEntry{C::name(), &run_closed_loop<Plant, C>}...}};
  }
};

template <class... Row>
std::vector<PlantEntry> build(TypeList<Row...>) {
  std::vector<PlantEntry> rows{Row::entry()...};
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (static_cast<std::size_t>(rows[i].kind) != i)
      throw std::logic_error("variant registry: plant rows out of PlantKind order");
  return rows;
}

const std::vector<PlantEntry>& registry() {
  static const std::vector<PlantEntry> rows = build(Table{});
  return rows;
}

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
  throw std::invalid_argument("unknown plant '" + name +
                              "' (known: " + join(plant_names()) + ")");
}

std::string plant_name(PlantKind p) { return row(p).name; }
std::string default_variant(PlantKind p) { return row(p).default_variant; }
bool metric_applies(PlantKind p, Metric m) { return row(p).applies(m); }
const char* metric_unit(PlantKind p, Metric m) { return row(p).unit(m); }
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
  throw std::invalid_argument("unknown variant '" + name + "' for plant " +
                              plant_name(plant) +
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
    return row(sc.plant).variants.at(v.index).run(sc, trace);
  } catch (const std::exception& e) {
    return error_result(e.what());
  } catch (...) {
    return error_result("unknown exception");
  }
}

}  // namespace quadmc
