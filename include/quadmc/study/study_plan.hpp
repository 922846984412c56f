#pragma once
/// @file
/// A study plan: the resolved config, the parsed variants, the sampled parameters with
/// their distributions, and the sampler. Sample i's scenario is a pure function of
/// (config, seed, i, sampler): independent of threads, shards and scheduling.

#include <cstdint>
#include <string>
#include <vector>

#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/variant.hpp"
#include "quadmc/study/config.hpp"
#include "quadmc/study/distribution.hpp"
#include "quadmc/study/sampler.hpp"
#include "quadmc/study/sweep.hpp"

namespace quadmc {

/// One scalar sampled dimension (a vector key contributes three).
struct SampledParam {
  ParamRef ref;       ///< the key
  int element{0};     ///< element of a vector key (0 for scalars)
  std::string name;   ///< dataset name under /samples, e.g. "vehicle.mass"
  Distribution dist;  ///< its distribution
};

/// Everything needed to generate and run the samples of a study.
struct StudyPlan {
  Config config;                     ///< resolved configuration (nominal scenario)
  std::vector<Variant> variants;     ///< in config order
  std::size_t reference{0};          ///< index of the reference variant
  std::vector<SampledParam> params;  ///< sampled dimensions, in config order
  SamplerKind sampler_kind{SamplerKind::kRandom};
  std::uint64_t n_samples{0};
  std::uint64_t seed{1};
  SweepPlan sweep;  ///< empty when the study has no [sweep] section
  /// Non-fatal problems worth telling the user (e.g. a value that [sample] replaces).
  std::vector<std::string> warnings;
  /// Number of sweep points P (1 without a sweep); results have P x N rows.
  std::uint64_t n_points() const { return sweep.size(); }
};

/// Builds the plan; throws ConfigError for unknown variants, a bad reference, a bad
/// distribution (message names the key), a parameter sampled twice, a swept parameter
/// sampled with a non-scale distribution, or an invalid sweep point.
StudyPlan make_plan(const Config& cfg);

/// The scenario `base` with the swept values of point p applied (p < sweep.size()).
Scenario apply_sweep_point(const Scenario& base, const SweepPlan& sweep, std::uint64_t p);

/// Whether sweep axis `ax` writes the value that sampled dimension `sp` draws (so a
/// scale_* distribution on it multiplies the swept value).
bool sweep_touches(const SweepAxis& ax, const SampledParam& sp);

/// Generates sample values of a plan. Holds the sampler (O(N dims) for lhs/sobol).
class SampleGenerator {
 public:
  explicit SampleGenerator(const StudyPlan& plan);
  /// Sampled values of sample i at sweep point p (one per plan.params entry; a scale_*
  /// distribution on a swept parameter multiplies that point's value). Thread safe.
  std::vector<double> values(std::uint64_t i, std::uint64_t p = 0) const;
  /// The same values written to out[0 .. plan.params.size()), without heap allocation
  /// once this thread has been used. Thread safe.
  void values(std::uint64_t i, std::uint64_t p, double* out) const;
  /// Scenario of sweep point p with the given sampled values applied (not validated).
  Scenario scenario(const std::vector<double>& values, std::uint64_t p = 0) const;
  /// Convenience: scenario of sample i at sweep point p.
  Scenario scenario(std::uint64_t i, std::uint64_t p = 0) const {
    return scenario(values(i, p), p);
  }
  /// Nominal scenario of sweep point p (the swept values applied, nothing sampled).
  Scenario point_scenario(std::uint64_t p) const;
  /// The scenario of sample i at sweep point p, written into `out` (not validated):
  /// the same values as scenario(i, p), without heap allocation once `out` and this
  /// thread have been used (the study runner's per-sample path). Thread safe.
  void fill_scenario(std::uint64_t i, std::uint64_t p, Scenario& out) const;
  /// Per-sample generator seed (replayable), stored in /samples/seed.
  std::uint64_t seed_of(std::uint64_t i) const { return sample_seed(plan_->seed, i); }

 private:
  const StudyPlan* plan_;
  Sampler sampler_;
  std::vector<Scenario> points_;  ///< point_scenario(p) of the first kCachedPoints points
  std::vector<double> nominal_;   ///< their nominal value of each sampled dimension
  static constexpr std::uint64_t kCachedPoints = 4096;
};

}  // namespace quadmc
