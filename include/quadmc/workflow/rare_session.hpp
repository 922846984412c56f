#pragma once
/// @file
/// `quadmc rare` as a library (issue 39; docs/design.md, "Rare events"): per variant, the
/// probability of an event (rare_event.hpp) under the study's `[sample]` distributions,
/// estimated by subset simulation (subset_simulation.hpp) with its coefficient of
/// variation and 95 % interval, and each variant's ratio to the reference variant.
///
/// The sampled dimensions are mapped to standard normal space by their marginals'
/// inverse CDFs (x_j = F_j^-1(Phi(z_j)), every distribution quadmc offers; the
/// `[sample]` entries are independent). The stochastic parts of a case (turbulence,
/// sensor noise) are part of the input: a point's noise seed is a hash of the study seed
/// and the bits of its coordinates, so a chain step that moves the point meets a fresh
/// realisation (an independence proposal from the noise's own distribution, Metropolis
/// ratio 1, accepted or rejected with the move) and a point kept keeps its realisation.
/// Every variant starts from the same first-level points (common random numbers); the
/// levels then differ.
///
///   RareSession s(request);   // validates; throws ConfigError; no file touched
///   s.check_output();         // OutputError when it cannot be written
///   auto results = s.run();   // throws Interrupted on a stop request
///   s.write(results);         // OutputError

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "quadmc/study/rare_event.hpp"
#include "quadmc/study/study_plan.hpp"
#include "quadmc/study/subset_simulation.hpp"
#include "quadmc/workflow/case_evaluator.hpp"
#include "quadmc/workflow/search_output.hpp"

namespace quadmc {

/// The options of `quadmc rare`.
struct RareRequest {
  std::string config;             ///< STUDY.ini (a [sample] section, no [sweep], no design)
  std::vector<std::string> sets;  ///< `section.key=value` overrides
  std::string event;              ///< `failure` or `METRIC OP x`
  std::optional<long> samples_per_level;  ///< N (default 1000)
  double level_probability{0.1};          ///< p0
  std::optional<long> budget;  ///< most simulations per variant (default: 30 levels)
  int threads{0};              ///< OpenMP threads; 0: all cores
  std::string out;             ///< output; empty: results/<name>_rare.h5
  bool force{false};           ///< overwrite an existing output
  bool resume{false};          ///< continue the interrupted estimate in FILE.partial
  std::uint64_t stop_after{0};  ///< testing aid: stop as if interrupted after this many
  std::string command_line;    ///< provenance
};

/// One variant's estimate.
struct RareResult {
  std::string variant;
  SubsetResult estimate;
  /// Ratio of its probability to the reference variant's, with a 95 % interval that
  /// treats the two estimates as independent (lognormal on both cov_max bounds; their
  /// shared first level correlates them positively, so the interval is conservative).
  /// NaN when the reference's estimate is 0.
  double ratio{NAN}, ratio_lo{NAN}, ratio_hi{NAN};
};

/// What a rare-event file holds (and what `quadmc rare` prints): the estimate's settings
/// and each variant's result.
struct RareSummary {
  std::string study_name;
  std::string event;               ///< canonical event text
  bool failure{false};             ///< the `failure` event
  std::string failure_definition;  ///< the failure statuses with their limits
  std::string reference;           ///< reference variant
  SubsetParams params;             ///< N, p0, max_levels, seed
  std::uint64_t simulations{0};
  std::vector<RareResult> results;
};

/// The table of estimates (variant, P, 95 % CI, CoV and its bound, levels, simulations,
/// ratio to the reference with its interval) with the heading and notes.
std::string rare_report(const RareSummary& s);

/// Whether `path` is a file `quadmc rare` wrote (its `event` attribute and /rare group).
bool is_rare_file(const std::string& path);
/// Reads a rare-event file; throws h5::Error (or ConfigError) when it is not one.
RareSummary read_rare_file(const std::string& path);

/// Standard normal CDF Phi(z), accurate in both tails (erfc).
double standard_normal_cdf(double z);

/// The noise seed of a point z[0..d) of a study of master seed `seed` (see the file
/// comment): a pure function of the seed and the bits of the coordinates.
std::uint64_t rare_point_seed(std::uint64_t seed, const double* z, std::size_t d);

class RareSession {
 public:
  /// Validates the request (event, N, p0, budget, the plan: a [sample] section with a
  /// drawn dimension, no sweep, no design); throws ConfigError naming what is wrong.
  explicit RareSession(const RareRequest& request);

  const StudyPlan& plan() const { return plan_; }
  const RareEvent& event() const { return event_; }
  const SubsetParams& params() const { return params_; }
  const std::string& output() const { return output_.path(); }
  /// Failure statuses with their limits (margin_session.hpp's failure_definition()).
  const std::string& failure_definition() const { return failure_definition_; }
  /// Warnings of the plan and of the request (e.g. an ignored study.sampler).
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// Simulations run so far (all variants).
  std::uint64_t simulations() const { return simulations_; }
  /// Setting the flag stops the estimate (run() then throws Interrupted).
  std::atomic<bool>& stop_flag() { return stop_; }
  /// Called from the calling thread after every batch: variant, simulations of this
  /// variant so far.
  void set_on_progress(std::function<void(const std::string&, std::uint64_t)> f) {
    on_progress_ = std::move(f);
  }

  /// Throws OutputError when the output exists without `force`, is being written by
  /// another process or cannot be written; takes the output's lock.
  void check_output();
  /// Spreads each batch over processes (MPI); every process runs the session, only
  /// the root calls check_output() and write(). Null: this process alone.
  void set_distributor(CaseDistributor* d) { dist_ = d; }
  /// The estimates, in variant order.
  std::vector<RareResult> run();
  /// Writes the file (temporary name, then renamed); throws OutputError.
  void write(const std::vector<RareResult>& results);
  /// The summary of these results (what write() stores).
  RareSummary summary(std::vector<RareResult> results) const;

  /// The severities of n points (row-major, plan().drawn_dims() coordinates each) for
  /// variant v, computed in parallel: what run() gives subset simulation.
  void evaluate(std::size_t v, const double* z, std::size_t n, double* severity);
  /// What defines the estimate (the resolved config, the event, N, p0, the levels, the
  /// seed): a resumed estimate must have the same.
  std::string fingerprint() const;

 private:
  RareRequest request_;
  StudyPlan plan_;
  RareEvent event_;
  SubsetParams params_;
  int threads_{1};
  SearchOutput output_;
  std::string failure_definition_;
  std::vector<std::string> warnings_;
  std::uint64_t simulations_{0};
  std::atomic<bool> stop_{false};
  CaseDistributor* dist_{nullptr};
  std::function<void(const std::string&, std::uint64_t)> on_progress_;
};

}  // namespace quadmc
