// The batch type of one instruction-set path (docs/design.md, "Batched engine"):
// `PathBatch` = qm::Batch<kBatchLanes, BatchMath> with BatchMath the path's W-lane vector
// math (math-inl.hpp: the same templates as its one-lane functions, so each lane has the
// scalar engine's bits). A per-target header in Highway's sense: included once per target
// by the variant units (src/sim/variant-inl.hpp, through hwy/foreach_target.h), compiled
// for that target; BatchMath lives in the target's namespace, so every path's batch is
// its own type and no instantiation on it is shared between paths.

#include "quadmc/math/scalar.hpp"

#if defined(QUADMC_SIMD_BATCH_MATH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef QUADMC_SIMD_BATCH_MATH_INL_H_
#undef QUADMC_SIMD_BATCH_MATH_INL_H_
#else
#define QUADMC_SIMD_BATCH_MATH_INL_H_
#endif

#include "simd/math-inl.hpp"

HWY_BEFORE_NAMESPACE();
namespace quadmc::simd::HWY_NAMESPACE {

struct BatchMath;
/// This path's batch type: kBatchLanes samples (8 on AVX-512, 4 on AVX2, 2 on the
/// baseline).
using PathBatch = qm::Batch<kBatchLanes, BatchMath>;

/// W lanes per instruction when the math has the batch's width, else lane by lane
/// through the one-lane function (the baseline: 2 lanes, scalar math). Plain inline
/// functions, not always_inline: they are called from qm's templates (built for the
/// baseline) and inlined where those are, into this path's flattened loops.
struct BatchMath {
  QUADMC_BATCH_VECTOR_OPS
  template <class F1, class FV>
  static PathBatch map(PathBatch x, F1 f1, FV fv) {
    PathBatch r;
    if constexpr (kLanes == static_cast<std::size_t>(kBatchLanes)) {
      const hn::FixedTag<double, kLanes> d;
      hn::StoreU(fv(d, hn::LoadU(d, reinterpret_cast<const double*>(&x.v))), d,
                 reinterpret_cast<double*>(&r.v));
    } else {
      for (int i = 0; i < kBatchLanes; ++i) r.v[i] = f1(x.v[i]);
    }
    return r;
  }
#define QUADMC_PATH_FN1(name)                                                         \
  static PathBatch name(PathBatch x) {                                     \
    return map(x, name##_1, [](auto d, auto v) { return name##_v(d, v); });           \
  }
  QUADMC_PATH_FN1(sin)
  QUADMC_PATH_FN1(cos)
  QUADMC_PATH_FN1(tanh)
  QUADMC_PATH_FN1(exp)
  QUADMC_PATH_FN1(expm1)
  QUADMC_PATH_FN1(acos)
  QUADMC_PATH_FN1(asin)
  QUADMC_PATH_FN1(log)
#undef QUADMC_PATH_FN1
  /// Square root, W lanes per instruction (IEEE sqrt: correctly rounded, as std::sqrt;
  /// a lane-by-lane std::sqrt keeps each lane's errno check under -fmath-errno).
  static PathBatch sqrt(PathBatch x) {
    PathBatch r;
    if constexpr (kLanes == static_cast<std::size_t>(kBatchLanes)) {
      const hn::FixedTag<double, kLanes> d;
      hn::StoreU(hn::Sqrt(hn::LoadU(d, reinterpret_cast<const double*>(&x.v))), d,
                 reinterpret_cast<double*>(&r.v));
    } else {
      for (int i = 0; i < kBatchLanes; ++i) r.v[i] = __builtin_sqrt(x.v[i]);
    }
    return r;
  }
  static PathBatch atan2(PathBatch y, PathBatch x) {
    PathBatch r;
    if constexpr (kLanes == static_cast<std::size_t>(kBatchLanes)) {
      const hn::FixedTag<double, kLanes> d;
      hn::StoreU(atan2_v(d, hn::LoadU(d, reinterpret_cast<const double*>(&y.v)),
                         hn::LoadU(d, reinterpret_cast<const double*>(&x.v))),
                 d, reinterpret_cast<double*>(&r.v));
    } else {
      for (int i = 0; i < kBatchLanes; ++i) r.v[i] = atan2_1(y.v[i], x.v[i]);
    }
    return r;
  }
};

}  // namespace quadmc::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
