// The variant registry (docs/design.md, "Variant registry"): one table of plants and
// the controllers each runs. Variant names, parsing, dispatch, metric applicability and
// units, default variants and the plant-specific theory checks all derive from it.
//
//   Adding a law:   its header (control/<family>/<law>.hpp) + its type in the law list
//                   below (+ its gains keys in src/study/parameters.cpp).
//   Adding a quadrotor controller that is not a cascade (lee, pid): its controller type
//                   (src/sim/controllers/) concatenated to the quadrotor row; to run it
//                   on the batched engine too, a batched law adapter (LeeLaw in
//                   src/sim/batched_loop.hpp), its registry number in
//                   include/quadmc/sim/batched.hpp and batchable() (src/sim/batched.cpp).
//   Adding a plant: its header (src/sim/plants/) + a PlantKind value + a row of Table.
//
// This is the only translation unit that instantiates the closed loop.

#include <cctype>
#include <exception>
#include <stdexcept>

#include "closed_loop.hpp"
#include "controllers/attitude_tracker.hpp"
#include "controllers/cascade.hpp"
#include "controllers/chain_regulator.hpp"
#include "controllers/lee.hpp"
#include "controllers/pid.hpp"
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
#include "quadmc/sim/suggestion.hpp"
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
using Table =
    TypeList<PlantRow<QuadrotorPlant,
                      Concat<ProductOf<Cascade, TranslationalLaws, AttitudeLaws>::type,
                             TypeList<Lee, Pid>>>,
             PlantRow<Integrator3Plant, EachOf<ChainRegulator, TranslationalLaws>::type>,
             PlantRow<AttitudePlant, EachOf<AttitudeTracker, AttitudeLaws>::type>,
             PlantRow<Smc2Plant, EachOf<SmcRegulator, SmcLaws>::type>>;

// ---- what the table becomes at run time ---------------------------------------------

using RunFn = SimulationResult (*)(const Scenario&, Trace*);

struct VariantEntry {
  std::string name;
  RunFn run;
  const char* gain_unit;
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
    return {Plant::kKind,
            Plant::kName,
            Plant::kDefaultVariant,
            Plant::kGainWidth,
            &Plant::metric_applies,
            &Plant::metric_unit,
            &Plant::theory_checks,
            {VariantEntry{C::name(), &run_closed_loop<Plant, C>, C::gain_unit()}...}};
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
    return row(sc.plant).variants.at(v.index).run(sc, trace);
  } catch (const std::exception& e) {
    return error_result(e.what());
  } catch (...) {
    return error_result("unknown exception");
  }
}

}  // namespace quadmc
