#pragma once
/// @file
/// One gust series per case, shared by the variants that fly it (docs/design.md, "Wind
/// and drag"): the paired variants of a sample meet the same Dryden realisation, so the
/// series (glibc's log, sin and cos per deviate: the costly part of a turbulent run) is
/// generated once and handed to each of them.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "quadmc/model/wind.hpp"

namespace quadmc {

/// A gust series [m/s], NED, as wind_gusts returns it.
using GustSeries = std::shared_ptr<const std::vector<Eigen::Vector3d>>;

/// wind_gusts(wind, h, n, seed), bit for bit, from a process-wide cache of the recent
/// series (at most 256 MiB, oldest dropped first) keyed by every argument it depends on.
/// Thread safe: a second caller of the same arguments waits for the first one's series
/// instead of generating it again. Never null (empty without turbulence).
GustSeries shared_wind_gusts(const WindParams& wind, double h, std::size_t n,
                             std::uint64_t seed);

/// How many series the cache generated, and how many calls it answered with one it
/// already had, since the process started (for its tests).
struct GustCacheCounts {
  std::uint64_t generated{0}, shared{0};
};
GustCacheCounts gust_cache_counts();

}  // namespace quadmc
