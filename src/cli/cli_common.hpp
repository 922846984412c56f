#pragma once
// Shared pieces of the quadmc subcommands: exit codes and error reporting.

#include <atomic>
#include <chrono>
#include <exception>
#include <string>
#include <vector>

#include "quadmc/study/config_file.hpp"
#include "quadmc/study/criteria.hpp"
#include "quadmc/study/study_plan.hpp"

namespace quadmc::cli {

/// Exit codes (contract; docs/design.md, "Command line").
enum ExitCode : int {
  kExitOk = 0,
  kExitInvalid = 2,       ///< invalid command line or config
  kExitOutput = 3,        ///< output cannot be written
  kExitSimError = 4,      ///< a simulation raised an internal error
  kExitCriteria = 5,      ///< a robustness criterion (--require, [criteria]) failed
  kExitInterrupted = 130  ///< SIGINT / SIGTERM
};

/// Error carrying an exit code.
struct CliError {
  int code;
  std::string message;
};

/// The command line as one string (for provenance).
std::string joined_command_line(int argc, char** argv);

/// Exit code of an exception escaping a command: CliError its own, ConfigError (and any
/// std::invalid_argument) 2, OutputError and h5::Error 3, Interrupted 130, others 2.
int exit_code(const std::exception_ptr& e);
/// Its message ("" for an unknown exception type).
std::string error_message(const std::exception_ptr& e);

/// While alive, SIGINT and SIGTERM set `flag` (a session's stop flag); the default
/// handlers come back at destruction.
class StopOnSignal {
 public:
  explicit StopOnSignal(std::atomic<bool>& flag);
  ~StopOnSignal();
  /// Signals now set `flag` (which inherits a signal that arrived before).
  void retarget(std::atomic<bool>& flag);
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
};

/// Throttles progress lines: due(key) is true for a new key and then at most every
/// `period` for the same key.
class ProgressThrottle {
 public:
  explicit ProgressThrottle(std::chrono::milliseconds period = std::chrono::seconds(2))
      : period_(period) {}
  bool due(const std::string& key) {
    const auto now = std::chrono::steady_clock::now();
    if (key == key_ && now - last_ < period_) return false;
    key_ = key;
    last_ = now;
    return true;
  }

 private:
  std::chrono::milliseconds period_;
  std::string key_;
  std::chrono::steady_clock::time_point last_{};
};

/// Prints the criteria table of a complete study (nothing when it has no criteria) and
/// writes `junit` when given; an incomplete study's criteria are not evaluated (said on
/// stderr when there are some). Throws OutputError when the JUnit file cannot be written.
void report_criteria(const std::vector<CriterionResult>& results, const StudyPlan& plan,
                     const std::string& junit, bool complete, const char* cmd);

/// Prints "quadmc <cmd>: error: msg" to stderr.
void print_error(const std::string& cmd, const std::string& msg);

}  // namespace quadmc::cli
