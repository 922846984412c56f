#pragma once
/// @file
/// Reads the summary part of a `quadmc run` file (for `quadmc summarize` and tests).

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "quadmc/study/runner.hpp"
#include "quadmc/study/sensitivity.hpp"
#include "quadmc/study/study_plan.hpp"
#include "quadmc/study/study_summary.hpp"

namespace quadmc {

/// What `summarize` needs from a study file.
struct StudyFileSummary {
  std::string path, name, plant, reference, sampler;
  std::vector<std::string> variants;
  std::uint64_t n_samples{0}, n_points{1}, seed{0}, sim_steps{0}, simulations{0};
  double wall_time_s{0}, cpu_time_s{0};
  bool complete{false};
  std::vector<std::string> sweep_names;           ///< swept parameters (empty: no sweep)
  std::vector<std::vector<double>> sweep_points;  ///< P x sweep_names.size()
  struct Variant {
    std::vector<FailureStats> failures;  ///< per point
    /// (point, metric) -> summary over successful samples
    std::map<std::pair<std::uint64_t, std::string>, Summary> summary;
    /// (point, metric) -> paired comparison with the reference (empty for the reference)
    /// (point, metric) -> paired comparison with the reference over the samples where
    /// both ended ok (empty for the reference)
    std::map<std::pair<std::uint64_t, std::string>, PairedComparison> comparison;
    /// (point, metric) -> the headline comparison over all valid pairs, failures ranked
    /// worst (empty for the reference and for files written before it existed)
    std::map<std::pair<std::uint64_t, std::string>, WorstRankComparison> comparison_all;
    /// Per point: the paired failure-rate difference (empty as comparison_all)
    std::vector<PairedRateDifference> failure_comparison;
  };
  std::vector<Variant> v;  ///< in `variants` order
  /// Invalid sampled cases (status invalid: the same for every variant), from the first
  /// variant's failure list: (point, sample, message), in row order.
  struct Invalid {
    std::uint64_t point{0}, sample{0};
    std::string message;
  };
  std::vector<Invalid> invalid;
  /// "x = 1, y = 2" label of a sweep point ("" without a sweep).
  std::string point_label(std::uint64_t p) const;
};

/// The /sensitivity group of a `quadmc sensitivity` file.
struct StudySensitivity {
  std::uint64_t base_samples{0};         ///< N, base points per replicate
  std::uint64_t replicates{1};           ///< R, replicates of the design
  std::string interval;                  ///< "replicates" or "bootstrap"
  std::vector<std::string> parameters;   ///< the k parameters, in row order
  std::vector<SensitivityTable> tables;  ///< per (variant, metric), in file order
};

/// Reads /sensitivity of a study file (empty `tables` when it has none); throws
/// h5::Error if the file cannot be read.
StudySensitivity read_sensitivity(const std::string& path);

/// Reads a study file; throws h5::Error if it is not a readable study file.
StudyFileSummary read_study_summary(const std::string& path);

/// Reads the result rows of samples [begin, end) (every variant, every sweep point) of
/// the study file `path`, written by `plan`, into `results` (sized by the caller).
/// Throws ConfigError naming the file, sample and variant of a row that was not run.
void read_result_rows(const std::string& path, const StudyPlan& plan, std::uint64_t begin,
                      std::uint64_t end, StudyResults& results);

}  // namespace quadmc
