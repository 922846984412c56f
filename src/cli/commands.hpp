#pragma once
// Subcommand entry points (one file each). Each returns the process exit code.

#include <string>

#include "quadmc/workflow/study_session.hpp"

namespace quadmc::cli {

int cmd_simulate(int argc, char** argv, int argc0, char** argv0);
int cmd_list(int argc, char** argv);
int cmd_check(int argc, char** argv);
int cmd_run(int argc, char** argv, int argc0, char** argv0);
int cmd_summarize(int argc, char** argv);
int cmd_margin(int argc, char** argv, int argc0, char** argv0);
int cmd_rare(int argc, char** argv, int argc0, char** argv0);
int cmd_worst(int argc, char** argv, int argc0, char** argv0);
int cmd_merge(int argc, char** argv, int argc0, char** argv0);
int cmd_diff(int argc, char** argv);
int cmd_export(int argc, char** argv);
int cmd_sensitivity(int argc, char** argv, int argc0, char** argv0);

/// How run_study() reports.
struct RunOptions {
  bool quiet{false};       ///< no progress display
  std::string junit;       ///< JUnit file of the criteria ("" none)
  std::string signal_at;   ///< testing aid: raise SIGINT at "setup" or "finish"
  std::string cmd{"run"};  ///< command name in messages ("quadmc <cmd>: ...")
};

/// Runs a study as `quadmc run` does (signals, MPI, progress, criteria, throughput line,
/// the resume hint of an interrupted run) and returns its exit code; `report_out`, when
/// given, receives the session's report.
int run_study(StudyRequest rq, const RunOptions& o, int argc0, char** argv0,
              bool out_given, StudyReport* report_out);

}  // namespace quadmc::cli
