#pragma once
/// @file
/// `quadmc simulate` as a library: one closed-loop simulation with the nominal values of
/// a config, or the exact replay of sample i (at sweep point p) of a study, with its full
/// trace; and the file it writes.
///
///   SimulationCase c(request);   // config, variant, replayed sample; ConfigError
///   c.run();                     // fills result() and trace()
///   c.write(out);                // OutputError

#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "quadmc/workflow/output_file.hpp"
#include "quadmc/sim/simulation_result.hpp"
#include "quadmc/sim/trace.hpp"
#include "quadmc/sim/variant.hpp"
#include "quadmc/study/config.hpp"

namespace quadmc {

/// The options of `quadmc simulate`.
struct SimulationRequest {
  std::string config;             ///< CONFIG.ini (empty: built-in defaults)
  std::vector<std::string> sets;  ///< `section.key=value` overrides
  std::string variant;         ///< empty: study.variants' first, else the plant's default
  std::optional<long> sample;  ///< replay sample i of the study
  std::optional<long> point;   ///< with `sample`: the sweep point (default 0)
  std::string command_line;    ///< provenance
};

/// One simulation case (see the file comment).
class SimulationCase {
 public:
  /// Resolves config, variant and the replayed sample; throws ConfigError.
  explicit SimulationCase(const SimulationRequest& request);

  const Config& config() const { return config_; }
  const Variant& variant() const { return variant_; }
  /// The scenario simulated (the study sample's when replaying).
  const Scenario& scenario() const { return scenario_; }
  /// Runs the simulation (again); never throws (internal errors are status `error`).
  void run();
  const SimulationResult& result() const { return result_; }
  const Trace& trace() const { return trace_; }
  double wall_time_s() const { return wall_s_; }
  /// Tracking error at the last trace row: |p - p_d| (quadrotor), |x1| (small plants),
  /// |Theta - Theta_d| (attitude plant); NaN without a trace.
  double final_error() const;
  /// Claims `path` as this case's output before it runs: refused when it (or its
  /// temporary) is the config or design file (ConfigError), or when something other than
  /// an earlier `simulate` output is there and `force` is off (a study, the config, any
  /// other file: OutputError); then the temporary PATH.partial is created and locked
  /// (OutputLock: a second writer of the same output is refused, a planted link too).
  void claim_output(const std::string& path, bool force);
  /// Writes /trace/*, /metrics/*, /status with provenance (temporary name, then renamed);
  /// throws OutputError, leaving no temporary behind.
  void write(const std::string& path) const;

 private:
  SimulationRequest request_;
  Config config_;
  Variant variant_;
  Scenario scenario_;
  std::string design_sha1_;  ///< of the design a replayed sample came from ("": none)
  std::string design_path_;  ///< that design file ("": none)
  std::unique_ptr<OutputLock> lock_;  ///< on the output's temporary (claim_output)
  SimulationResult result_;
  Trace trace_;
  double wall_s_{0.0};
};

}  // namespace quadmc
