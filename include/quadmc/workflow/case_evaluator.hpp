#pragma once
/// @file
/// Cases at chosen points of a study's `[sample]` space, simulated in parallel: what the
/// searches over that space (`quadmc rare`, `quadmc worst`; docs/design.md, "Rare
/// events", "Worst cases") evaluate, where `quadmc run` draws its cases from a sampler.
///
/// A point is a unit point u in (0,1)^d, d = plan.drawn_dims(): drawn dimension j takes
/// F_j^-1(u_j), its distribution's inverse CDF (Distribution::sample, a scale_* form
/// times the nominal value), exactly as a study maps its sampler's points.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/study/study_plan.hpp"

namespace quadmc {

/// The plan of a search over a study's `[sample]` space: the config (with --set
/// overrides) must draw at least one dimension and have no `[sweep]` and no design file.
/// Throws ConfigError naming the config and `command` ("quadmc rare").
StudyPlan load_search_plan(const std::string& config, const std::vector<std::string>& sets,
                           const std::string& command);

/// The nominal scenario of the plan with drawn dimension j set to F_j^-1(u[j]) (not
/// validated; noise_seed 0).
Scenario scenario_at(const StudyPlan& plan, const double* u);

/// The config keys and values of the point u, for a `quadmc simulate --set` replay:
/// "name=value" per drawn dimension, values printed to round-trip exactly.
std::vector<std::string> point_settings(const StudyPlan& plan, const double* u);

/// Scores the run of a case (its scenario and result), e.g. a severity or a metric.
using CaseScore = std::function<double(const Scenario&, const SimulationResult&)>;

/// Simulates n cases of variant `v` in parallel (OpenMP over `threads`, dynamic): case k
/// at the unit point u[k d .. k d + d) with noise seed seeds[k], out[k] = score(its
/// scenario, its result); an exception inside a case scores +infinity (a failure). Each
/// case is a pure function of its point and seed, so out does not depend on `threads`.
/// When `stop` is set, the remaining cases score NaN and this returns false.
bool evaluate_cases(const StudyPlan& plan, std::size_t v, const double* u,
                    const std::uint64_t* seeds, std::size_t n, int threads,
                    const std::atomic<bool>& stop, const CaseScore& score, double* out);

}  // namespace quadmc
