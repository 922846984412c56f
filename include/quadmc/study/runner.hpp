#pragma once
/// @file
/// Parallel execution of a study: every variant on every sample (paired, common random
/// numbers), OpenMP over (sample, variant) work items with dynamic scheduling, in blocks
/// of samples so that results are handed to the writer in sample order regardless of
/// scheduling. No exception escapes the parallel region: a failure becomes a status.

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"
#include "quadmc/study/study_plan.hpp"

namespace quadmc {

/// Results of one variant over all points and samples (row p N + i = sample i of sweep
/// point p; P = 1 without a sweep).
struct VariantResults {
  std::vector<std::uint8_t> status;   ///< P N, Status codes (255 = not run yet)
  std::vector<double> metrics;        ///< P N x kMetricSlots, row-major
  std::vector<std::string> messages;  ///< P N, failure detail (empty when none)
  const double* row(std::uint64_t r) const { return metrics.data() + r * kMetricSlots; }
};

/// Results of a study, plus the work done in this process.
struct StudyResults {
  std::vector<VariantResults> variants;  ///< by plan variant index
  std::uint64_t sim_steps{0};            ///< closed-loop steps simulated (this process)
  std::uint64_t simulations{0};          ///< simulations run (this process)
  double simulated_s{0.0};               ///< simulated seconds (this process)
  /// Allocates rows (P N) per variant, all `not_run`.
  void reset(std::size_t n_variants, std::uint64_t rows);
};

/// Execution options.
struct RunnerOptions {
  int threads{1};                            ///< OpenMP threads (>= 1)
  std::uint64_t block_samples{256};          ///< samples per block (handed to on_block)
  const std::atomic<bool>* cancel{nullptr};  ///< set (e.g. by SIGINT) to stop early
  /// Called from the calling thread, at most every ~0.2 s: (done, total) simulations.
  std::function<void(std::uint64_t, std::uint64_t)> progress;
  /// Testing aid: behave as if interrupted once this many simulations are done (0:
  /// never).
  std::uint64_t stop_after{0};
  /// Samples to run: [sample_begin, sample_end) (a shard); sample_end = 0 means all.
  std::uint64_t sample_begin{0}, sample_end{0};
  /// Called after each block [i0, i1) with its traces (sample -> per-variant trace).
  std::function<void(std::uint64_t, std::uint64_t,
                     std::map<std::uint64_t, std::vector<Trace>>&)>
      on_block;
};

/// Results of the samples [i0, i1) of one block, every point and variant. Row of
/// (point p, sample i) in `rows`: p (i1 - i0) + (i - i0).
struct BlockResults {
  std::uint64_t i0{0}, i1{0};
  StudyResults rows;
  /// Traces of traced samples, keyed by the study row p N + i, one per variant.
  std::map<std::uint64_t, std::vector<Trace>> traces;
  std::uint64_t row(std::uint64_t p, std::uint64_t i) const {
    return p * (i1 - i0) + (i - i0);
  }
};

/// Copies the rows of a block that ran (status != not_run) into the study's results
/// (row p N + i) and adds the block's work counters.
void store_block(const BlockResults& block, std::uint64_t n_samples,
                 StudyResults& results);

/// Runs, for samples [i0, i1), every (point, sample, variant) item whose flag in
/// `todo[v][row]` (rows as in BlockResults) is nonzero; other rows stay `not_run`.
/// OpenMP over work units (an item, or with the batched engine up to batch_width()
/// untraced items of one variant and point) with dynamic scheduling; exception free.
/// `cancelled` is polled before each unit; `on_item` (may be empty) is called from the
/// thread that finished an item (thread safe) with the number of items finished in this
/// block. Returns the number of items run.
std::uint64_t run_block(const StudyPlan& plan, const SampleGenerator& gen,
                        std::uint64_t i0, std::uint64_t i1,
                        const std::vector<std::vector<std::uint8_t>>& todo, int threads,
                        const std::function<bool()>& cancelled,
                        const std::function<void(std::uint64_t)>& on_item,
                        BlockResults& out);

/// Runs every (point, sample, variant) whose status is `not_run`, in blocks of samples
/// (all points of a block together). Samples i < plan.config.study.traces are traced at
/// every point. Returns true when all work is done, false when cancelled (unfinished
/// items stay `not_run`). on_block receives traces keyed by row p N + i.
bool run_study(const StudyPlan& plan, const SampleGenerator& gen, StudyResults& results,
               const RunnerOptions& opt);

/// Work represented by the rows that ran (status other than not_run): simulations, their
/// closed-loop steps and simulated seconds, recomputed from the statuses and failure
/// times with each sample's scenario (so a study finished after a crash counts the work
/// of every invocation, the killed ones included). Status error counts no steps.
struct WorkCount {
  std::uint64_t simulations{0}, sim_steps{0};
  double simulated_s{0.0};
};
WorkCount count_work(const StudyPlan& plan, const SampleGenerator& gen,
                     const StudyResults& results);

/// Simulates a sampled scenario as a study does: a scenario that violates a constraint
/// (e.g. a negative sampled mass) gives status error with the reason, else simulate().
SimulationResult simulate_sampled(const Scenario& sc, const Variant& v, Trace* trace);

/// Runs sample i of sweep point p with variant v exactly as run_study does.
SimulationResult run_sample(const SampleGenerator& gen, std::uint64_t i, std::uint64_t p,
                            const Variant& v, Trace* trace);

}  // namespace quadmc
