#pragma once
/// @file
/// `quadmc worst` as a library (issue 39; docs/design.md, "Worst cases"): per variant, the
/// worst case in the box of the study's `[sample]` parameters, found by CMA-ES
/// (cma_es.hpp) on the simulations' objective, with the best-so-far history and a
/// `quadmc simulate` command that replays it bit for bit.
///
/// Objective: `--metric failure` maximises the margin-to-failure score (rare_event.hpp,
/// failure_score) and stops at the first failure (score >= 1); `--metric M` maximises M
/// in its bad direction (M where lower is better, -M where higher is better; a failed run
/// is the worst value, +infinity). The box: for each drawn dimension the unit interval of
/// its inverse CDF, its whole support for bounded families (uniform, loguniform,
/// truncnormal, choice, fixed) and the central 99.73 % (+-3 sigma) for normal and
/// lognormal ones. Stochastic parts are held fixed at the nominal run's realisation
/// (noise seed 0, what `quadmc simulate` without --sample meets), so a worst case is a
/// worst case for that realisation and its replay is exact.
///
///   WorstSession s(request);  // validates; throws ConfigError; no file touched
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

#include "quadmc/study/cma_es.hpp"
#include "quadmc/study/rare_event.hpp"
#include "quadmc/study/study_plan.hpp"
#include "quadmc/workflow/case_evaluator.hpp"
#include "quadmc/workflow/search_output.hpp"

namespace quadmc {

/// The options of `quadmc worst`.
struct WorstRequest {
  std::string config;             ///< STUDY.ini (a [sample] section, no [sweep], no design)
  std::vector<std::string> sets;  ///< `section.key=value` overrides
  std::string metric;             ///< `failure` or a metric column
  std::optional<long> budget;     ///< most simulations per variant (default 200)
  std::optional<long> population; ///< CMA-ES lambda (default 4 + 3 ln d)
  std::optional<std::uint64_t> seed;  ///< search seed (default study.seed)
  int threads{0};                 ///< OpenMP threads; 0: all cores
  std::string out;                ///< output; empty: results/<name>_worst.h5
  bool force{false};
  bool resume{false};             ///< continue the interrupted search in FILE.partial
  std::uint64_t stop_after{0};    ///< testing aid: stop as if interrupted after this many
  std::string command_line;       ///< provenance
};

/// One variant's worst case.
struct WorstResult {
  std::string variant;
  CmaResult search;              ///< points in the box's unit coordinates
  std::vector<double> best_unit;  ///< the best point as the inverse CDFs' u
  std::vector<std::string> settings;  ///< its `name=value` per drawn dimension
  std::string replay;            ///< the quadmc simulate command that replays it
  double metric_value{NAN};      ///< the metric (or failure score) of the worst case
  std::string status;            ///< its status name
};

/// What a worst-case file holds (and what `quadmc worst` prints).
struct WorstSummary {
  std::string study_name;
  std::string objective;  ///< what was maximised, in words
  std::string metric;     ///< `failure` or the metric column
  std::uint64_t budget{0}, seed{0};
  struct Row {
    std::string variant, status, stop, replay;
    double metric_value{NAN};
    std::uint64_t found_at{0}, evaluations{0};
    std::vector<std::string> settings;
  };
  std::vector<Row> rows;
};

/// The table: variant, worst value, status, found at simulation k of n, how it stopped,
/// then each worst case's parameter values and replay command.
std::string worst_report(const WorstSummary& s);
/// Whether `path` is a file `quadmc worst` wrote (its `objective` attribute, /worst).
bool is_worst_file(const std::string& path);
/// Reads a worst-case file; throws h5::Error when it is not one.
WorstSummary read_worst_file(const std::string& path);

class WorstSession {
 public:
  explicit WorstSession(const WorstRequest& request);

  const StudyPlan& plan() const { return plan_; }
  const std::string& objective() const { return objective_; }
  const CmaParams& params() const { return params_; }
  const std::string& output() const { return output_.path(); }
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::uint64_t simulations() const { return simulations_; }
  std::atomic<bool>& stop_flag() { return stop_; }
  /// Called after every generation: variant, simulations so far, best value so far.
  void set_on_progress(std::function<void(const std::string&, std::uint64_t, double)> f) {
    on_progress_ = std::move(f);
  }

  void check_output();
  /// Spreads each batch over processes (MPI); every process runs the session, only
  /// the root calls check_output() and write(). Null: this process alone.
  void set_distributor(CaseDistributor* d) { dist_ = d; }
  std::vector<WorstResult> run();
  /// What defines the search (the resolved config, the objective, the budget, the
  /// population, the seed): a resumed search must have the same.
  std::string fingerprint() const;
  void write(const std::vector<WorstResult>& results);
  /// The summary of these results (what write() stores; worst_report() prints it).
  WorstSummary summary(const std::vector<WorstResult>& results) const;

 private:
  double objective_of(const Scenario& sc, const SimulationResult& r) const;

  WorstRequest request_;
  StudyPlan plan_;
  bool failure_{false};
  MetricColumn column_{};
  bool higher_better_{false};
  std::string objective_;            ///< what is maximised, in words
  std::vector<double> lo_, hi_;      ///< the box in inverse-CDF u per drawn dimension
  CmaParams params_;
  int threads_{1};
  SearchOutput output_;
  std::vector<std::string> warnings_;
  std::uint64_t simulations_{0};
  std::atomic<bool> stop_{false};
  CaseDistributor* dist_{nullptr};
  std::function<void(const std::string&, std::uint64_t, double)> on_progress_;
};

}  // namespace quadmc
