// The batched closed loops of one instruction-set path (docs/design.md, "Batched
// engine"): the path's batch type, its W-lane math (the same templates as its one-lane
// functions, math-inl.hpp) and the ten cascade loops (src/sim/batched_cascade.hpp)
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
#undef QUADMC_PATH_FN1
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

#include "quadmc/control/attitude/abs.hpp"
#include "quadmc/control/attitude/asbs1.hpp"
#include "quadmc/control/attitude/asbs2.hpp"
#include "quadmc/control/attitude/bs.hpp"
#include "quadmc/control/attitude/sbs.hpp"
#include "quadmc/control/translational/robust_teel.hpp"
#include "quadmc/control/translational/teel.hpp"
#include "sim/batched_cascade.hpp"

/// Defines run_cascade_batch_<suffix>(cascade index, lanes, n): the registry's order,
/// translational law slowest (teel, rteel) x attitude law (bs, abs, sbs, asbs1, asbs2).
#define QUADMC_DEFINE_BATCH_ENGINE(suffix)                                             \
  namespace quadmc::simd {                                                             \
  void run_cascade_batch_##suffix(std::size_t cascade, const batched::CascadeLane* in, \
                                  int n) {                                             \
    using B = HWY_NAMESPACE::PathBatch;                                                \
    using translational::RobustTeel;                                                   \
    using translational::Teel;                                                         \
    switch (cascade) {                                                                 \
      case 0:                                                                          \
        return batched::run_cascade<B, Teel, attitude::Bs>(in, n);                     \
      case 1:                                                                          \
        return batched::run_cascade<B, Teel, attitude::Abs>(in, n);                    \
      case 2:                                                                          \
        return batched::run_cascade<B, Teel, attitude::Sbs>(in, n);                    \
      case 3:                                                                          \
        return batched::run_cascade<B, Teel, attitude::Asbs1>(in, n);                  \
      case 4:                                                                          \
        return batched::run_cascade<B, Teel, attitude::Asbs2>(in, n);                  \
      case 5:                                                                          \
        return batched::run_cascade<B, RobustTeel, attitude::Bs>(in, n);               \
      case 6:                                                                          \
        return batched::run_cascade<B, RobustTeel, attitude::Abs>(in, n);              \
      case 7:                                                                          \
        return batched::run_cascade<B, RobustTeel, attitude::Sbs>(in, n);              \
      case 8:                                                                          \
        return batched::run_cascade<B, RobustTeel, attitude::Asbs1>(in, n);            \
      case 9:                                                                          \
        return batched::run_cascade<B, RobustTeel, attitude::Asbs2>(in, n);            \
      default:                                                                         \
        return;                                                                        \
    }                                                                                  \
  }                                                                                    \
  }  // namespace quadmc::simd
