#pragma once
/// @file
/// HDF5 file of a `quadmc run` study (contract: docs/design.md, "File layout"):
///   /                               provenance + seed, sampler, n_samples, throughput,
///                                   plant, study_name, variants, reference, complete,
///                                   design_sha1 (with a `[sample] design` file)
///   /samples/index, /samples/seed   uint64 (N)
///   /samples/<parameter>            float64 (N), every sampled parameter by config name
///   /variants/<v>/status            uint8 (N), 255 = not run (yet)
///   /variants/<v>/metrics/<m>       float64 (N) or (N x 3)
///   /variants/<v>/messages          string (N), failure detail
///   /variants/<v>/summary           compound table (metric, n_ok, mean, ..., mean_ci_hi)
///   /variants/<v>/failures          attrs: counts per status, failure_rate, Wilson CI;
///                                   datasets sample, status, message of failed samples
///   /comparison/<v>/<m>             paired vs reference: n, median_diff, ci_lo, ci_hi,
///                                   win_rate, wilcoxon_p
///   /traces/<v>/<sample>/...        time series of the first study.traces samples
/// A shard file (`run --shard k/n`) has the same layout with only its samples' rows
/// filled, and root attributes shard_index, shard_count, shard_begin, shard_end.
/// Result rows are written in ranges of samples and flushed by the caller (the study
/// session flushes at most every --flush-interval seconds), so a crash loses
/// at most the rows since the last flush; `complete` is 1 only after the summaries are
/// written.
/// Single-threaded use only.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "quadmc/io/provenance.hpp"
#include "quadmc/sim/trace.hpp"
#include "quadmc/study/criteria.hpp"
#include "quadmc/study/runner.hpp"
#include "quadmc/study/shard.hpp"
#include "quadmc/study/study_plan.hpp"

namespace quadmc {

/// Work and time spent by one `run` invocation.
struct Throughput {
  double wall_time_s{0.0};
  double cpu_time_s{0.0};
  std::uint64_t sim_steps{0};
  std::uint64_t simulations{0};
  double simulated_s{0.0};
};

/// Writer of one study file (the HDF5 details live in the implementation).
class StudyWriter {
 public:
  /// Creates `path` (truncating): provenance, /samples, and all-not-run result datasets.
  /// `threads` bounds the OpenMP threads of its parallel parts (the samples here, the
  /// comparisons in finish()); 0: OpenMP's default. The file is the same for any value.
  static StudyWriter create(const std::string& path, const StudyPlan& plan,
                            const SampleGenerator& gen, const Provenance& prov,
                            const Shard& shard = Shard{}, int threads = 0);
  /// Opens `path` to finish an interrupted study: checks that it was written by the same
  /// resolved config and design file contents (throws ConfigError naming the difference
  /// or the design otherwise) and loads the results done so far into `results`.
  static StudyWriter resume(const std::string& path, const StudyPlan& plan,
                            StudyResults& results, const Shard& shard = Shard{},
                            int threads = 0);
  /// The read-only checks of resume() (a study file of this config, design and shard,
  /// with every variant), naming `path` in the ConfigError; the file is not changed.
  static void check_resumable(const std::string& path, const StudyPlan& plan,
                              const Shard& shard = Shard{});

  /// Writes result rows [i0, i1) of every variant (every sweep point); flush() makes them
  /// durable.
  void write_block(const StudyResults& r, std::uint64_t i0, std::uint64_t i1);
  /// Flushes everything written so far to the file.
  void flush();
  /// Writes the traces of sample i (one per variant; empty traces are skipped).
  void write_traces(std::uint64_t i, const std::vector<Trace>& per_variant);
  /// Copies every /traces group of another study file (merge of shards).
  void copy_traces_from(const std::string& path);
  /// Writes /criteria: one row per (criterion, point) with its value, interval and
  /// outcome; attrs n_criteria, n_failed (docs/design.md, "Criteria").
  void write_criteria(const std::vector<CriterionResult>& results);
  /// Sets a string attribute on the root group.
  void set_root_attr(const std::string& name, const std::string& value);
  /// Adds this invocation's throughput to the file's totals; when `complete`, writes
  /// summaries, failures and comparisons and sets complete = 1. Flushes.
  /// With `totals`, the file's simulations / sim_steps / simulated_s become those counts
  /// of all its rows (count_work) instead of growing by this invocation's.
  void finish(const StudyResults& r, const Throughput& t, bool complete,
              const WorkCount* totals = nullptr);

  ~StudyWriter();
  StudyWriter(StudyWriter&&) noexcept;
  StudyWriter& operator=(StudyWriter&&) noexcept;

 private:
  struct Impl;
  explicit StudyWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadmc
