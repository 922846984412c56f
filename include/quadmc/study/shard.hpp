#pragma once
/// @file
/// Deterministic partition of a study's samples into shards for batch-scheduler job
/// arrays: shard k of n holds the contiguous samples [floor(k N / n), floor((k+1) N /
/// n)), so every sample is in exactly one shard, independent of threads and machines.

#include <cstdint>
#include <string>

namespace quadmc {

/// A shard of a study: index k in [0, count) and its sample range [begin, end).
struct Shard {
  std::uint64_t index{0}, count{1};
  std::uint64_t begin{0}, end{0};
  bool active() const { return count > 1; }
  std::string label() const {
    return std::to_string(index) + "/" + std::to_string(count);
  }
};

/// Sample range of shard k of n for N samples. Preconditions: n >= 1, k < n.
Shard make_shard(std::uint64_t k, std::uint64_t n, std::uint64_t n_samples);

/// Parses "k/n" (0 <= k < n <= 100000); throws ConfigError naming --shard.
Shard parse_shard(const std::string& text, std::uint64_t n_samples);

}  // namespace quadmc
