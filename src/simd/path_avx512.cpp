// The avx512 path of the vector math and of the batched engine (docs/design.md, "Batched
// engine"); built with the instruction-set flags of CMakeLists.txt
// (QUADMC_SIMD_FLAGS_AVX512).
#include <hwy/highway.h>

static_assert(HWY_STATIC_TARGET == HWY_AVX3,
              "built without the flags of the avx512 path");

namespace quadmc::simd::HWY_NAMESPACE {
/// Lanes of this path's batched engine (its batch type) and tag of that type.
inline constexpr int kBatchLanes = 8;
inline constexpr int kIsa = 3;
/// Lanes of this path's batched math.
inline constexpr std::size_t kLanes = 8;
}  // namespace quadmc::simd::HWY_NAMESPACE

#include "math-inl.hpp"

QUADMC_DEFINE_SIMD_PATH(avx512)

// Sanitizer and fuzzing builds (not flattened: shared inline code could be emitted here
// with this unit's instruction set) run the generic batch type of src/sim/batched.cpp.
#if !defined(QUADMC_BATCH_GENERIC)
#include "engine-inl.hpp"

QUADMC_DEFINE_BATCH_ENGINE(avx512)
#endif
