#pragma once
/// @file
/// `quadmc margin` as a library (docs/design.md, "Study session"): per variant, the
/// largest value of one parameter in a range at which a criterion on the study's
/// statistics holds, by bisection on the same paired samples at every value; results to
/// an HDF5 file written under a temporary name and renamed when complete.
///
///   MarginSession m(request);        // validates; throws ConfigError; no file touched
///   m.check_output();                // OutputError when it cannot be written
///   auto results = m.run();          // throws Interrupted on a stop request
///   m.write(results);                // OutputError

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "quadmc/study/margin.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/study/study_plan.hpp"
#include "quadmc/workflow/output_file.hpp"

namespace quadmc {

/// The options of `quadmc margin`.
struct MarginRequest {
  std::string config;             ///< STUDY.ini (no [sweep] section)
  std::vector<std::string> sets;  ///< `section.key=value` overrides
  std::string parameter;          ///< numeric key to vary
  std::string range;              ///< "LO,HI"
  std::string criterion;          ///< e.g. "failure_rate <= 0.05"
  std::optional<double> tol;      ///< bracket width to stop at; default (HI - LO) / 64
  std::optional<long> samples;    ///< samples per evaluation (overrides study.samples)
  int threads{0};                 ///< OpenMP threads; 0: all cores
  std::string out;                ///< output; empty: results/<name>_margin.h5
  bool force{false};              ///< overwrite an existing output
  std::string command_line;       ///< provenance
};

/// The failure statuses of scenario sc's checks with their limits (the nominal values;
/// see MarginSession::failure_definition).
std::string failure_definition(const Scenario& sc);

/// One margin search per variant (see the file comment). A margin is a stability margin:
/// for a quadrotor config that does not set fail.oscillation, the search turns the
/// sustained-oscillation check on (docs/design.md, "Study session").
class MarginSession {
 public:
  /// Validates every part of the request (key, range ends, criterion, tolerance, the
  /// plan); throws ConfigError naming what is wrong.
  explicit MarginSession(const MarginRequest& request);

  const StudyPlan& plan() const { return plan_; }
  const std::vector<std::string>& warnings() const { return plan_.warnings; }
  const Criterion& criterion() const { return criterion_; }
  const ParamRef& parameter() const { return param_; }
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  double tol() const { return tol_; }
  /// The statuses that count as failures, with the limits of their checks, e.g.
  /// "diverged (|e_p| > 10 m or |w|_inf > 100 rad/s) | overturned (R33 <= 0) | singular |
  /// nonfinite | error | oscillating (RMS |w| > 1 rad/s over the last 5 s)".
  const std::string& failure_definition() const { return failure_definition_; }
  /// True when the margin turned fail.oscillation on (the config does not set it).
  bool oscillation_defaulted() const { return oscillation_defaulted_; }
  const std::string& output() const { return out_; }
  /// Simulations run so far.
  std::uint64_t simulations() const { return simulations_; }

  /// Called after every evaluation with the variant name.
  void set_on_evaluation(
      std::function<void(const std::string&, const MarginEvaluation&)> f) {
    on_evaluation_ = std::move(f);
  }
  /// Setting the flag stops the search (run() then throws Interrupted).
  std::atomic<bool>& stop_flag() { return stop_; }

  /// Throws OutputError when the output exists without `force`, is being written by
  /// another process or cannot be written; takes the output's lock (the file is written
  /// as FILE.partial and renamed by write()).
  void check_output();
  ~MarginSession();
  /// The searches, in variant order.
  std::vector<MarginResult> run();
  /// Writes the file (temporary name, then renamed); throws OutputError.
  void write(const std::vector<MarginResult>& results);

 private:
  MarginEvaluation evaluate(const StudyPlan& one_variant, double x);

  MarginRequest request_;
  StudyPlan plan_;
  Criterion criterion_;
  ParamRef param_;
  double lo_{0.0}, hi_{0.0}, tol_{0.0};
  int threads_{1};
  std::string out_;
  std::string failure_definition_;
  bool oscillation_defaulted_{false};
  std::unique_ptr<OutputLock> lock_;
  std::uint64_t simulations_{0};
  std::atomic<bool> stop_{false};
  std::function<void(const std::string&, const MarginEvaluation&)> on_evaluation_;
};

}  // namespace quadmc
