// One variant's translation unit (docs/design.md, "Variant registry"): with
// QUADMC_VARIANT_PLANT, QUADMC_VARIANT_CONTROLLER (the types) and QUADMC_VARIANT_ENTRY
// (the name of the function returning its VariantEntry) defined and the headers of its
// plant, controller and laws included, including this file instantiates the closed loop
// of that pair for the scalar engine and, re-including src/sim/variant-inl.hpp once per
// Highway target (hwy/foreach_target.h), for the batched engine on every instruction-set
// path. The units under generated/variants/ (cmake/registry.cmake) and the tests'
// test-only laws are made so. One variant per translation unit.

#include "closed_loop.hpp"
#include "variant_entry.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sim/variant-inl.hpp"
#include <hwy/foreach_target.h>
// (foreach_target.h first)
#include <hwy/highway.h>

#include "variant-inl.hpp"
