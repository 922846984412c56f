#pragma once
/// @file
/// A study plan: the resolved config, the parsed variants, the sampled parameters with
/// their distributions or design columns, and the sampler. Sample i's scenario is a pure
/// function of (config, seed, i, sampler, design file): independent of threads, shards
/// and scheduling.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/variant.hpp"
#include "quadmc/study/config.hpp"
#include "quadmc/study/design.hpp"
#include "quadmc/study/distribution.hpp"
#include "quadmc/study/sampler.hpp"
#include "quadmc/study/sweep.hpp"

namespace quadmc {

/// One scalar sampled dimension (a vector key contributes three).
struct SampledParam {
  ParamRef ref;       ///< the key
  int element{0};     ///< element of a vector key (0 for scalars)
  std::string name;   ///< dataset name under /samples, e.g. "vehicle.mass"
  Distribution dist;  ///< its distribution (unused for a design column)
  /// Column of StudyPlan::design whose row i is this dimension's value of sample i;
  /// -1: drawn from `dist` by the sampler.
  int design_column{-1};
  /// The `[sample]` entry that draws it (its key without `sample.`, e.g.
  /// "disturbance.force.amplitude" for all three axes); empty for a design column.
  std::string entry;
  bool from_design() const { return design_column >= 0; }
};

/// The drawn dimensions of one `[sample]` entry: one parameter of a sensitivity study
/// (a per-axis list key drawn by one entry is one parameter of three dimensions).
struct ParamGroup {
  std::string name;               ///< the entry's key, e.g. "vehicle.mass"
  std::vector<std::size_t> dims;  ///< indices into StudyPlan::params
};

/// Everything needed to generate and run the samples of a study.
struct StudyPlan {
  Config config;                  ///< resolved configuration (nominal scenario)
  std::vector<Variant> variants;  ///< in config order
  std::size_t reference{0};       ///< index of the reference variant
  /// Sampled dimensions: the [sample] distributions in config order (the sampler's
  /// dimensions, drawn_dims() of them), then the design columns in header order.
  std::vector<SampledParam> params;
  /// The `[sample] design` file, when the config names one and make_plan() read it.
  std::optional<Design> design;
  SamplerKind sampler_kind{SamplerKind::kRandom};
  std::uint64_t n_samples{0};
  std::uint64_t seed{1};
  /// `saltelli`: independently shifted replicates R of the design (study.replicates);
  /// n_samples = R N (groups + 2). 1 for every other sampler.
  std::uint64_t replicates{1};
  SweepPlan sweep;  ///< empty when the study has no [sweep] section
  /// Non-fatal problems worth telling the user (e.g. a value that [sample] replaces).
  std::vector<std::string> warnings;
  /// Number of sweep points P (1 without a sweep); results have P x N rows.
  std::uint64_t n_points() const { return sweep.size(); }
  /// Number of dimensions the sampler draws (the params before the design columns).
  std::size_t drawn_dims() const;
  /// The drawn dimensions grouped by `[sample]` entry, in config order.
  std::vector<ParamGroup> groups() const;
  /// `saltelli`: the base points N of one replicate of the design
  /// (n_samples = replicates N (groups + 2)); 0 for other samplers.
  std::uint64_t saltelli_base() const;
};

/// What make_plan() does with the config's `[sample] design` file.
enum class DesignUse {
  kRead,  ///< read it: the plan generates samples (run, simulate, merge, margin)
  /// leave it unread: the plan only reads the result rows of a file the study wrote
  /// (summarize, diff), so the design file need not exist any more; it has no design
  /// columns and must not be given to a SampleGenerator.
  kSkip,
};

/// Builds the plan; throws ConfigError for unknown variants, a bad reference, a bad
/// distribution (message names the key), a parameter sampled twice, a swept parameter
/// sampled with a non-scale distribution, or an invalid sweep point. With a design
/// (docs/design.md, "Study configuration"): its file problems (read_design()), a column
/// also sampled by a distribution or swept, and study.samples above its row count; an
/// unset study.samples becomes the row count, a smaller one takes the first rows.
StudyPlan make_plan(const Config& cfg, DesignUse design = DesignUse::kRead);

/// Checks a result file's `design_sha1` (`stored_sha1`, "" when it has none) against
/// the design the plan read (nothing to check without one): throws ConfigError naming
/// the design file and both hashes when they differ. `what` names the result file in
/// the message (resume and merge refuse a design that changed since).
void check_design_hash(const StudyPlan& plan, const std::string& stored_sha1,
                       const std::string& what);

/// The scenario `base` with the swept values of point p applied (p < sweep.size()).
Scenario apply_sweep_point(const Scenario& base, const SweepPlan& sweep, std::uint64_t p);

/// Whether sweep axis `ax` writes the value that sampled dimension `sp` draws (so a
/// scale_* distribution on it multiplies the swept value).
bool sweep_touches(const SweepAxis& ax, const SampledParam& sp);

/// The master seed of the Sobol sampler (its digital shift) of replicate r of a
/// `saltelli` study of master seed `seed`: `seed` itself for r = 0 (a one-replicate
/// design is the one of before replicates), otherwise a counter-based word of (seed, r)
/// (sample_seed at an index no sample reaches), so the shifts are independent and the
/// design a pure function of (seed, r).
std::uint64_t saltelli_replicate_seed(std::uint64_t seed, std::uint64_t r);

/// Generates sample values of a plan. Holds the sampler (O(N dims) for lhs/sobol).
class SampleGenerator {
 public:
  /// Builds the sampler of the plan's drawn dimensions. Throws std::logic_error for a
  /// plan whose config names a design that make_plan() did not read (DesignUse::kSkip).
  explicit SampleGenerator(const StudyPlan& plan);
  /// Sampled values of sample i at sweep point p (one per plan.params entry; a scale_*
  /// distribution on a swept parameter multiplies that point's value; a design column
  /// is its row i). Thread safe.
  std::vector<double> values(std::uint64_t i, std::uint64_t p = 0) const;
  /// The same values written to out[0 .. plan.params.size()), without heap allocation
  /// once this thread has been used. Thread safe.
  void values(std::uint64_t i, std::uint64_t p, double* out) const;
  /// Scenario of sweep point p with the given sampled values applied (not validated).
  Scenario scenario(const std::vector<double>& values, std::uint64_t p = 0) const;
  /// Convenience: scenario of sample i at sweep point p.
  Scenario scenario(std::uint64_t i, std::uint64_t p = 0) const {
    Scenario s = scenario(values(i, p), p);
    s.noise_seed = seed_of(i);
    return s;
  }
  /// Nominal scenario of sweep point p (the swept values applied, nothing sampled).
  Scenario point_scenario(std::uint64_t p) const;
  /// The scenario of sample i at sweep point p, written into `out` (not validated):
  /// the same values as scenario(i, p), without heap allocation once `out` and this
  /// thread have been used (the study runner's per-sample path). Thread safe.
  void fill_scenario(std::uint64_t i, std::uint64_t p, Scenario& out) const;
  /// The unit-cube point (drawn dimensions) of sample i: the sampler's point, or for
  /// `saltelli` (replicate r = i / (N (k + 2)), l = i mod N (k + 2)) row j = l mod N of
  /// block b = l / N (0: A, 1: B, 2 + g: A with the dimensions of group g from B) of
  /// the 2d-dimensional sobol point j, digitally shifted by saltelli_replicate_seed(
  /// seed, r). Thread safe.
  void unit_point(std::uint64_t i, double* out) const;
  /// Per-sample generator seed (replayable), stored in /samples/seed.
  /// For `saltelli` the seed of the base row r N + j (replicate r, row j as in
  /// unit_point()): the rows A_j, B_j and AB_g,j of one base point meet the same
  /// turbulence and sensor noise (common random numbers), so the noise is not
  /// attributed to the parameters (docs/design.md, "Sensitivity indices"); replicates
  /// meet independent realisations.
  std::uint64_t seed_of(std::uint64_t i) const {
    if (base_n_ == 0) return sample_seed(plan_->seed, i);
    const std::uint64_t per = base_n_ * (group_count_ + 2);
    return sample_seed(plan_->seed, (i / per) * base_n_ + i % base_n_);
  }

 private:
  const StudyPlan* plan_;
  std::size_t drawn_;  ///< plan_->drawn_dims()
  Sampler sampler_;
  std::vector<Sampler> replicas_;  ///< saltelli: the samplers of replicates 1 .. R-1
  std::vector<int> group_of_;     ///< saltelli: group of each drawn dimension
  std::uint64_t base_n_{0};       ///< saltelli: base points N of one replicate
  std::uint64_t group_count_{0};  ///< saltelli: parameters k
  std::vector<Scenario> points_;  ///< point_scenario(p) of the first kCachedPoints points
  std::vector<double> nominal_;   ///< their nominal value of each sampled dimension
  static constexpr std::uint64_t kCachedPoints = 4096;
};

}  // namespace quadmc
