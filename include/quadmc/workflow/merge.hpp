#pragma once
/// @file
/// `quadmc merge` as a library: combines the shard files of one study (`run --shard
/// k/n`) into the study file a single run would have written. Checks that every part
/// comes from the same resolved config, seed and quadmc version (and, with a `[sample]
/// design`, from the design file as it is now: design_sha1), is complete, and that
/// the shards cover every sample exactly once (naming any missing or duplicated shard),
/// then recomputes summaries and paired comparisons and copies the traces.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "quadmc/study/criteria.hpp"

namespace quadmc {

/// The options of `quadmc merge`.
struct MergeRequest {
  std::vector<std::string> parts;  ///< shard files, any order
  std::string out;                 ///< merged file (required)
  bool force{false};               ///< overwrite an existing `out`
  std::string command_line;        ///< provenance
  /// `--require 'VARIANT: EXPR'` criteria added to the parts' [criteria].
  std::vector<std::string> requirements;
  /// When set (a signal handler may set it), the merge stops between parts: Interrupted,
  /// no output left behind.
  const std::atomic<bool>* stop{nullptr};
};

/// What was merged.
struct MergeReport {
  std::size_t parts{0};
  std::uint64_t shard_count{0}, n_samples{0}, n_points{0};
  std::size_t variants{0};
  std::string out;
  std::vector<CriterionResult> criteria;  ///< evaluated on the merged study
  StudyPlan plan;                         ///< the study the parts form
};

/// Merges; throws ConfigError for parts that do not form one complete study (naming
/// the part and the problem) and OutputError when `out` cannot be written.
MergeReport merge_shards(const MergeRequest& request);

}  // namespace quadmc
