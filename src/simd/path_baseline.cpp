// The baseline path of the vector math and of the batched engine (docs/design.md,
// "Batched engine"); built with the instruction-set flags of CMakeLists.txt
// (QUADMC_SIMD_FLAGS_BASELINE).
#include <hwy/highway.h>

// GCC's baseline static target is SCALAR, clang's EMU128; one lane of either is portable
// C++ without FMA (the project builds with -ffp-contract=off).
static_assert(HWY_STATIC_TARGET == HWY_SCALAR || HWY_STATIC_TARGET == HWY_EMU128,
              "built without the flags of the baseline path");

namespace quadmc::simd::HWY_NAMESPACE {
/// Lanes of this path's batched engine (its batch type) and tag of that type.
inline constexpr int kBatchLanes = 2;
inline constexpr int kIsa = 1;
/// Lanes of this path's batched math.
inline constexpr std::size_t kLanes = 1;
}  // namespace quadmc::simd::HWY_NAMESPACE

#include "math-inl.hpp"

QUADMC_DEFINE_SIMD_PATH(baseline)

// Sanitizer and fuzzing builds (not flattened: shared inline code could be emitted here
// with this unit's instruction set) run the generic batch type of src/sim/batched.cpp.
#if !defined(QUADMC_BATCH_GENERIC)
#include "engine-inl.hpp"

QUADMC_DEFINE_BATCH_ENGINE(baseline)
#endif
