#pragma once
/// @file
/// Variance-based (Sobol) sensitivity indices from Saltelli's sampling scheme with
/// Jansen's estimators (docs/design.md, "Sensitivity indices"). For k parameters and N
/// base points, the design has the matrices A and B (N x k, the first and last k
/// coordinates of a 2k-dimensional Sobol point) and AB_i (A with column i from B), so
/// N (k + 2) model evaluations. With f_A, f_B, f_ABi the model values on them and V the
/// variance of f over A and B together (divisor 2N: the mean of a randomised Sobol
/// design is all but exact, so Bessel's 2N - 1 would bias V up by 1/(2N - 1)):
///
///   S1_i = (V - 1/(2N) sum_j (f_B,j - f_ABi,j)^2) / V     (first order)
///   ST_i = 1/(2N) sum_j (f_A,j - f_ABi,j)^2 / V            (total)
///
/// Jansen (1999); Saltelli et al. (2010), "Variance based sensitivity analysis of model
/// output", Comput. Phys. Commun. 181, table 2 (f) and (b). Confidence intervals come
/// from R independently shifted replicates of the whole design (replicate_indices():
/// the pooled estimate ± t_{R-1,0.975} sd / sqrt(R) of the replicates' estimates) or,
/// with one replicate, from a percentile bootstrap over the base points j (which
/// ignores the low-discrepancy structure of the design: far too wide, issue 36).

#include <cstdint>
#include <string>
#include <vector>

#include "quadmc/study/runner.hpp"
#include "quadmc/study/sampler.hpp"
#include "quadmc/study/statistics.hpp"

namespace quadmc {

/// The unit-cube points of a Saltelli design: `a` and `b` are N x k (row-major), every
/// coordinate in (0, 1); AB_i is `a` with column i replaced by that of `b`.
struct SaltelliDesign {
  std::uint64_t n{0};     ///< base points N
  int k{0};               ///< parameters
  std::vector<double> a;  ///< N x k
  std::vector<double> b;  ///< N x k
  /// Point j of AB_i written to out[0..k).
  void ab_point(int i, std::uint64_t j, double* out) const;
};

/// The design from the study's Sobol sampler (`sampler_kind`, seed): point j of the
/// 2k-dimensional sequence gives row j of A (its first k coordinates) and of B (the
/// last k). Throws ConfigError as Sampler does (too many dimensions);
/// std::invalid_argument for k < 1 or n < 2.
SaltelliDesign saltelli_design(SamplerKind sampler_kind, std::uint64_t seed,
                               std::uint64_t n, int k);

/// First-order and total index of one parameter with their 95 % intervals.
struct SobolIndex {
  double s1{NAN};  ///< first-order index S1 (Jansen), dimensionless
  Interval s1_ci;  ///< 95 % interval of S1 (replicate t or percentile bootstrap)
  double st{NAN};  ///< total index ST (Jansen), dimensionless
  Interval st_ci;  ///< 95 % interval of ST (replicate t or percentile bootstrap)
};

/// Jansen estimates of S1 and ST of every parameter from the model values on A (`fa`,
/// N values), B (`fb`) and AB_i (`fab[i]`, N values each), with `n_boot` bootstrap
/// resamples of the base points (seeded by `seed`; 0: no intervals). Rows with a NaN in
/// any of the k + 2 values are dropped first (a failed simulation has no metric). NaN
/// indices when fewer than 2 rows remain or the variance is 0.
/// @throws std::invalid_argument when the lengths differ.
/// Thread safety: pure, reentrant.
std::vector<SobolIndex> jansen_indices(const std::vector<double>& fa,
                                       const std::vector<double>& fb,
                                       const std::vector<std::vector<double>>& fab,
                                       int n_boot = 1000, std::uint64_t seed = 1);

/// The 95 % interval of an index from R independent replicates of the design:
/// `centre` ± t_{R-1,0.975} sd / sqrt(R), sd the sample standard deviation (divisor
/// R - 1) of `estimates` (one per replicate; Student's t quantile from Boost.Math).
/// NaN bounds unless `centre` and every estimate are finite and R >= 2 (a replicate
/// without the index, e.g. no failure in it, leaves the interval undefined rather than
/// narrowed by dropping it). Identical estimates give [centre, centre] exactly.
/// Thread safety: pure, reentrant.
Interval replicate_interval(double centre, const std::vector<double>& estimates);

/// The indices of one replicated Saltelli design: `fa`, `fb` and every `fab[i]` hold
/// R N values, replicate r at positions [r N, (r + 1) N) (R = `replicates`, which must
/// divide the length). The point estimates are jansen_indices() of all R N rows pooled
/// (NaN rows dropped as there); the intervals replicate_interval() of the R
/// replicates' own jansen_indices() around them. With `per_replicate` given, it
/// receives those R estimates of every parameter ([r][i]).
/// @throws std::invalid_argument when the lengths differ, replicates < 1 or it does
///         not divide them.
/// Thread safety: pure, reentrant.
std::vector<SobolIndex> replicate_indices(
    const std::vector<double>& fa, const std::vector<double>& fb,
    const std::vector<std::vector<double>>& fab, std::size_t replicates,
    std::vector<std::vector<SobolIndex>>* per_replicate = nullptr);

/// Bootstrap resamples of the indices of a one-replicate sensitivity study.
inline constexpr int kSensitivityBootstrap = 1000;

/// How the intervals of a sensitivity study were computed: "replicates" (R >= 2
/// independently shifted designs, replicate_indices()) or "bootstrap" (R = 1: the
/// percentile bootstrap over the base rows of jansen_indices()).
std::string sensitivity_interval_method(std::uint64_t replicates);

/// Sobol indices of one (variant, metric) of a `saltelli` study, one per parameter
/// (StudyPlan::groups()).
struct SensitivityTable {
  std::string variant;            ///< variant name
  std::string metric;             ///< metric column, or "failure" (indicator 1 = failed)
  std::vector<SobolIndex> index;  ///< per parameter group, in groups() order
  /// base rows used, over all replicates (no failed or invalid run among them)
  std::uint64_t n_rows{0};
  std::uint64_t bootstrap_seed{0};  ///< the seed jansen_indices() was given; 0: none
};

/// The indices of a complete `saltelli` study without a sweep (docs/design.md,
/// "Sensitivity indices"): for every variant, every summary metric column (a row whose
/// k + 2 runs are not all ok is dropped: a failed run has no metric) and the failure
/// indicator (1 for a valid run that did not end ok, 0 for ok; a row with an invalid
/// case is dropped). With plan.replicates = R >= 2 by replicate_indices(); with R = 1
/// by jansen_indices() with kSensitivityBootstrap resamples seeded from the study seed.
/// Sample i of replicate r, block b and base row j is i = (r (k + 2) + b) N + j
/// (SampleGenerator::unit_point()).
/// @throws std::invalid_argument unless the plan's sampler is saltelli, it has no sweep
///         and every row has run.
std::vector<SensitivityTable> study_sensitivity(const StudyPlan& plan,
                                                const StudyResults& results);

}  // namespace quadmc
