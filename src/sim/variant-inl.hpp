// The per-target part of a variant's translation unit (src/sim/variant.hpp): included
// once per Highway target, each time compiled for that target. The batched engine of the
// variant on this target's batch type is one flattened function, the whole loop
// inlined into code built for this instruction set (nothing that takes a batch is
// called out of line: docs/design.md, "Batched engine"). The last inclusion (HWY_ONCE)
// adds the scalar engine and the variant's entry with its table of paths.

#include "simd/batch_math-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace quadmc::variant_unit::HWY_NAMESPACE {
/// The loop's cold parts as functions of their own, built for this instruction set
/// (closed_loop.hpp, InlineCalls).
struct Outline {
  template <class F>
  [[gnu::noinline]] QUADMC_FLATTEN static void call(const F& f) {
    f();
  }
};
/// The batched engine of variant V (VariantTypes) on this path.
template <class V>
QUADMC_FLATTEN void run_batch(const Scenario* const* scs, Trace* const* traces,
                              SimulationResult* out, int n) {
  using B = simd::HWY_NAMESPACE::PathBatch;
  run_closed_loop<typename V::Plant, typename V::Controller, B, Outline>(
      Lanes<B>(scs, traces, out, n));
}
}  // namespace quadmc::variant_unit::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace quadmc::variant_unit {
/// The variant's types as one (a macro argument holds no comma).
template <class P, class C>
struct VariantTypes {
  using Plant = P;
  using Controller = C;
};
/// The scalar engine's cold parts as functions of their own.
struct ScalarOutline {
  template <class F>
  [[gnu::noinline]] QUADMC_FLATTEN static void call(const F& f) {
    f();
  }
};
/// The scalar engine of variant V.
template <class V>
QUADMC_FLATTEN void run_scalar(const Scenario& sc, Trace* trace, SimulationResult& out) {
  const Scenario* s = &sc;
  run_closed_loop<typename V::Plant, typename V::Controller, double, ScalarOutline>(
      Lanes<double>(&s, &trace, &out, 1));
}
/// The batched engine of variant V on each path (none for a scalar-only controller).
template <class V>
std::array<VariantEntry::BatchFn, 3> batch_paths() {
  if constexpr (batched_controller<typename V::Controller>) {
    return {&HWY_STATIC_DISPATCH(run_batch<V>), HWY_CHOOSE_AVX2(run_batch<V>),
            HWY_CHOOSE_AVX3(run_batch<V>)};
  } else {
    return {};
  }
}
}  // namespace quadmc::variant_unit

namespace quadmc {
const VariantEntry& QUADMC_VARIANT_ENTRY() {
  using V = variant_unit::VariantTypes<QUADMC_VARIANT_PLANT, QUADMC_VARIANT_CONTROLLER>;
  static const VariantEntry entry =
      make_variant_entry<typename V::Plant, typename V::Controller>(
          &variant_unit::run_scalar<V>, variant_unit::batch_paths<V>());
  return entry;
}
}  // namespace quadmc
#endif  // HWY_ONCE
