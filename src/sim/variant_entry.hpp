#pragma once
// A variant's entry in the registry (docs/design.md, "Variant registry"): its name and
// gain unit, and its own entry points: the scalar engine and, per instruction-set path,
// the batched engine (null where the variant has none or the build lacks the path). Made
// by the variant's translation unit (src/sim/variant.hpp); nothing here knows a
// variant's position.

#include <array>
#include <string>

#include "lanes.hpp"
#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"
#include "quadmc/sim/variant.hpp"

namespace quadmc {

struct VariantEntry {
  /// One simulation (scalar engine): writes `out`; `trace` may be null.
  using RunFn = void (*)(const Scenario& sc, Trace* trace, SimulationResult& out);
  /// n <= lanes(path) simulations in one batch: writes out[0 .. n-1]; traces may be null
  /// (else traces[i] may be null). Throws NotUniform when the lanes differ in a setting
  /// they must share.
  using BatchFn = void (*)(const Scenario* const* scs, Trace* const* traces,
                           SimulationResult* out, int n);
  PlantKind plant{PlantKind::kQuadrotor};
  std::string name;
  const char* gain_unit{"1"};
  RunFn run{nullptr};
  /// A variant whose code takes a context (a plug-in's controller: its PluginInfo) runs
  /// through run_with(context, ...) instead of run.
  using RunWithFn = void (*)(const void* context, const Scenario& sc, Trace* trace,
                             SimulationResult& out);
  RunWithFn run_with{nullptr};
  const void* context{nullptr};
  std::array<BatchFn, 3> batch{};  ///< by simd::Path
  /// True when two scenarios of this variant can share a batch (the time grid and the
  /// plant's and controller's code-selecting settings).
  bool (*same_batch)(const Scenario&, const Scenario&){nullptr};
};

/// The entry of variant C of plant P with these entry points.
template <class P, class C>
VariantEntry make_variant_entry(VariantEntry::RunFn run,
                                const std::array<VariantEntry::BatchFn, 3>& batch) {
  VariantEntry e;
  e.plant = P::kKind;
  e.name = C::name();
  e.gain_unit = C::gain_unit();
  e.run = run;
  e.batch = batch;
  e.same_batch = [](const Scenario& a, const Scenario& b) {
    return lanes::same_grid(a, b) && P::same_batch(a, b) && C::same_batch(a, b);
  };
  return e;
}

/// The registry's entry of a parsed variant.
const VariantEntry& variant_entry(const Variant& v);

/// Adds a variant after its plant's registered ones (its name must be new for the
/// plant: std::invalid_argument otherwise). For tests and plug-ins: call before any
/// simulation runs concurrently.
void register_variant(const VariantEntry& e);

}  // namespace quadmc
