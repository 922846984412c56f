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
#include <utility>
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
/// scenario, its result); an exception inside a case is scored as a run with status
/// error (the nominal scenario, metrics NaN). Each
/// case is a pure function of its point and seed, so out does not depend on `threads`.
/// When `stop` is set, the remaining cases score NaN and this returns false.
bool evaluate_cases(const StudyPlan& plan, std::size_t v, const double* u,
                    const std::uint64_t* seeds, std::size_t n, int threads,
                    const std::atomic<bool>& stop, const CaseScore& score, double* out);

/// Spreads the cases of each batch over processes (MPI ranks; src/cli/mpi_run.hpp): every
/// process runs the same search (it is a pure function of the values, so they stay in
/// step), simulates its share of each batch, and then holds every value. Without one, a
/// process simulates every case itself.
class CaseDistributor {
 public:
  virtual ~CaseDistributor() = default;
  /// Whether this process writes the output (rank 0).
  virtual bool root() const = 0;
  /// The cases [first, second) of a batch of n this process simulates.
  virtual std::pair<std::size_t, std::size_t> share(std::size_t n) const = 0;
  /// Fills values[0 .. n) from every process's share (this one's is in place) and
  /// returns whether any process was stopped; every process calls it for every batch.
  virtual bool gather(double* values, std::size_t n, bool stopped) = 0;
  /// Whether `ok` holds on every process (a collective: every process calls it).
  virtual bool agree(bool ok) = 0;
  /// Rank 0's values to every process.
  virtual void broadcast(std::vector<double>& values) = 0;
};

/// Runs f on the root process only (on this one when `dist` is null) and has every
/// process agree whether it succeeded: the root rethrows f's exception, the others throw
/// ConfigError with no message (only rank 0 reports). Every process calls it.
void on_root(CaseDistributor* dist, const std::function<void()>& f);

/// evaluate_cases over a distributor (every case when `dist` is null): false when any
/// process was stopped. Every value of out[0..n) is set on every process.
bool evaluate_distributed(CaseDistributor* dist, const StudyPlan& plan, std::size_t v,
                          const double* u, const std::uint64_t* seeds, std::size_t n,
                          int threads, const std::atomic<bool>& stop, const CaseScore& score,
                          double* out);

}  // namespace quadmc
