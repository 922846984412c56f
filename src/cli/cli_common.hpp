#pragma once
// Shared pieces of the quadmc subcommands: exit codes, config loading (the only place
// that parses INI files, with Boost.Program_options), error reporting.

#include <string>
#include <vector>

#include "quadmc/study/config_file.hpp"

namespace quadmc::cli {

/// Exit codes (contract, DESIGN CLI section).
enum ExitCode : int {
  kExitOk = 0,
  kExitInvalid = 2,       ///< invalid command line or config
  kExitOutput = 3,        ///< output cannot be written
  kExitSimError = 4,      ///< a simulation raised an internal error
  kExitInterrupted = 130  ///< SIGINT / SIGTERM
};

/// Error carrying an exit code.
struct CliError {
  int code;
  std::string message;
};

/// The command line as one string (for provenance).
std::string joined_command_line(int argc, char** argv);

/// Checks that `path` can be created (its directory exists and is writable) without
/// leaving anything behind; throws CliError{kExitOutput}.
void check_writable(const std::string& path);

/// True if a file exists at path.
bool file_exists(const std::string& path);

/// Prints "quadmc <cmd>: error: msg" to stderr.
void print_error(const std::string& cmd, const std::string& msg);

}  // namespace quadmc::cli
