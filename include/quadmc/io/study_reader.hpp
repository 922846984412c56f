#pragma once
/// @file
/// Reads the summary part of a `quadmc run` file (for `quadmc summarize` and tests).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "quadmc/study/study_summary.hpp"

namespace quadmc {

/// What `summarize` needs from a study file.
struct StudyFileSummary {
  std::string path, name, plant, reference, sampler;
  std::vector<std::string> variants;
  std::uint64_t n_samples{0}, seed{0}, sim_steps{0}, simulations{0};
  double wall_time_s{0}, cpu_time_s{0};
  bool complete{false};
  struct Variant {
    FailureStats failures;
    std::vector<SummaryRow> summary;
    std::map<std::string, PairedComparison> comparison;  ///< empty for the reference
  };
  std::vector<Variant> v;  ///< in `variants` order
};

/// Reads a study file; throws h5::Error if it is not a readable study file.
StudyFileSummary read_study_summary(const std::string& path);

}  // namespace quadmc
