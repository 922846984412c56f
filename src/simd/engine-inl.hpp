// The batched closed loops of one instruction-set path (docs/design.md, "Batched
// engine"): the path's batch type, its W-lane math (the same templates as its one-lane
// functions, math-inl.hpp) and the batched quadrotor loops (src/sim/batched_loop.hpp)
// instantiated on it. Included once by each path unit, after math-inl.hpp and
// `kBatchLanes` / `kIsa`.

#include "quadmc/math/batch.hpp"

namespace quadmc::simd::HWY_NAMESPACE {
/// This path's batch type (distinct from every other unit's: I = kIsa).
using PathBatch = qm::Batch<kBatchLanes, kIsa>;

/// f on every lane: one W-lane call when the math has the batch's width, else lane by
/// lane through the one-lane function (the baseline path: 2 lanes, scalar math).
template <class F1, class FV>
HWY_INLINE PathBatch map_lanes(PathBatch x, F1 f1, FV fv) {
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
}  // namespace quadmc::simd::HWY_NAMESPACE

namespace quadmc::qm {
// W-lane overloads for this path's batch type (non-templates: they outrank batch.hpp's
// lane-by-lane templates).
#define QUADMC_PATH_FN1(name)                                                    \
  inline simd::HWY_NAMESPACE::PathBatch name(simd::HWY_NAMESPACE::PathBatch x) { \
    namespace N = simd::HWY_NAMESPACE;                                           \
    return N::map_lanes(x, N::name##_1,                                          \
                        [](auto d, auto v) { return N::name##_v(d, v); });       \
  }
QUADMC_PATH_FN1(sin)
QUADMC_PATH_FN1(cos)
QUADMC_PATH_FN1(tanh)
QUADMC_PATH_FN1(exp)
QUADMC_PATH_FN1(expm1)
QUADMC_PATH_FN1(acos)
QUADMC_PATH_FN1(asin)
#undef QUADMC_PATH_FN1
/// Square root, W lanes per instruction (IEEE sqrt: correctly rounded, as std::sqrt).
/// batch.hpp's lane-by-lane template stays scalar: with errno-setting sqrt GCC keeps each
/// lane's call.
inline simd::HWY_NAMESPACE::PathBatch sqrt(simd::HWY_NAMESPACE::PathBatch x) {
  namespace N = simd::HWY_NAMESPACE;
  N::PathBatch r;
  if constexpr (N::kLanes == static_cast<std::size_t>(N::kBatchLanes)) {
    const N::hn::FixedTag<double, N::kLanes> d;
    N::hn::StoreU(N::hn::Sqrt(N::hn::LoadU(d, reinterpret_cast<const double*>(&x.v))), d,
                  reinterpret_cast<double*>(&r.v));
  } else {
    for (int i = 0; i < N::kBatchLanes; ++i) r.v[i] = std::sqrt(x.v[i]);
  }
  return r;
}
inline simd::HWY_NAMESPACE::PathBatch atan2(simd::HWY_NAMESPACE::PathBatch y,
                                            simd::HWY_NAMESPACE::PathBatch x) {
  namespace N = simd::HWY_NAMESPACE;
  N::PathBatch r;
  if constexpr (N::kLanes == static_cast<std::size_t>(N::kBatchLanes)) {
    const N::hn::FixedTag<double, N::kLanes> d;
    N::hn::StoreU(N::atan2_v(d, N::hn::LoadU(d, reinterpret_cast<const double*>(&y.v)),
                             N::hn::LoadU(d, reinterpret_cast<const double*>(&x.v))),
                  d, reinterpret_cast<double*>(&r.v));
  } else {
    for (int i = 0; i < N::kBatchLanes; ++i) r.v[i] = N::atan2_1(y.v[i], x.v[i]);
  }
  return r;
}
}  // namespace quadmc::qm

#include "sim/batched_loop.hpp"

/// Defines run_batch_<suffix>(variant index, lanes, n) on this path's batch type.
#define QUADMC_DEFINE_BATCH_ENGINE(suffix)                                       \
  namespace quadmc::simd {                                                       \
  void run_batch_##suffix(std::size_t variant, const batched::QuadrotorLane* in, \
                          int n) {                                               \
    batched::run_batched_index<HWY_NAMESPACE::PathBatch>(variant, in, n);        \
  }                                                                              \
  }  // namespace quadmc::simd
