#pragma once
// Subcommand entry points (one file each). Each returns the process exit code.

namespace quadmc::cli {

int cmd_simulate(int argc, char** argv, int argc0, char** argv0);
int cmd_list(int argc, char** argv);
int cmd_check(int argc, char** argv);
int cmd_run(int argc, char** argv, int argc0, char** argv0);
int cmd_summarize(int argc, char** argv);
int cmd_margin(int argc, char** argv, int argc0, char** argv0);
int cmd_merge(int argc, char** argv, int argc0, char** argv0);
int cmd_diff(int argc, char** argv);
int cmd_export(int argc, char** argv);

}  // namespace quadmc::cli
