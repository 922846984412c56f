// quadmc: Monte Carlo robustness studies of quadrotor trajectory-tracking controllers.

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "io/h5.hpp"
#include "mpi_run.hpp"
#include "quadmc/build_info.hpp"
#include "quadmc/math/simd.hpp"
#include "quadmc/study/plugins.hpp"

namespace {

// clang-format off
const char* kUsage =
    "usage: quadmc <command> [options]\n"
    "\n"
    "commands:\n"
    "  run STUDY.ini [--samples N] [--threads T] [--out FILE] [--resume] [--shard k/n]\n"
    "                                           Monte Carlo study (also under mpirun)\n"
    "  summarize FILE.h5 [--metric M]... [--csv]   per-variant table of a study file\n"
    "  margin STUDY.ini --parameter K --range LO,HI --criterion E\n"
    "                                           largest K at which the criterion holds\n"
    "  rare STUDY.ini --event E [--samples-per-level N] [--budget B]\n"
    "                                           P(E) far below 1/N by subset simulation\n"
    "  worst STUDY.ini --metric M [--budget N]  worst case in the [sample] box (CMA-ES)\n"
    "  sensitivity STUDY.ini [--samples N] [--replicates R] [--metric M]...\n"
    "                                           Sobol indices of the [sample] parameters\n"
    "  export FILE.h5 [--out table.csv]         per-sample results as one tidy CSV table\n"
    "  merge PART.h5... --out FILE              combine the shard files of a study\n"
    "  diff OLD.h5 NEW.h5 [--metric M]...       what got worse between two runs of a study\n"
    "  simulate [CONFIG.ini] --variant V [--sample i] [--set k=v]... --out FILE\n"
    "                                           one simulation with its full trace\n"
    "  check CONFIG.ini [--set k=v]...          validate; report theory conditions on gains\n"
    "  list                                     plants, variants, metrics, config keys\n"
    "\n"
    "  quadmc <command> --help   shows the options of a command\n"
    "  quadmc --version          prints the version\n"
    "  --verbose (with any command) also prints HDF5's own error messages\n"
    "  --plugin FILE.so (with any command, repeatable) loads a controller plug-in\n"
    "\n"
    "exit codes: 0 done, 2 invalid input, 3 output not writable, 4 internal simulation\n"
    "error, 5 a robustness criterion failed (--require, [criteria]; diff: a metric got\n"
    "worse), 130 interrupted\n";
// clang-format on

int dispatch(int argc, char** argv);

// Drops the lines the HDF5 C++ destructors print when closing fails ("DataSet::~DataSet -
// H5Dclose failed") after an error quadmc reports itself; forwards everything else.
class Hdf5NoiseFilter : public std::streambuf {
 public:
  explicit Hdf5NoiseFilter(std::streambuf* out) : out_(out) {}

 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    line_ += static_cast<char>(c);
    if (c == '\n') flush_line();
    return c;
  }
  // std::cerr is unit-buffered: it syncs after every insertion, mid-line. A line is
  // judged and forwarded only once complete (the rest at destruction).
  int sync() override { return out_->pubsync(); }

 public:
  ~Hdf5NoiseFilter() override { flush_line(); }

 private:
  void flush_line() {
    const bool noise = line_.find("::~") != std::string::npos &&
                       line_.find(" failed") != std::string::npos;
    if (!noise) out_->sputn(line_.data(), static_cast<std::streamsize>(line_.size()));
    line_.clear();
  }
  std::streambuf* out_;
  std::string line_;
};

}  // namespace

int main(int argc, char** argv) {
  // A file size limit (ulimit -f) must fail a write with EFBIG, reported as exit 3, not
  // kill the process with SIGXFSZ.
  std::signal(SIGXFSZ, SIG_IGN);
  std::streambuf* const err = std::cerr.rdbuf();
  Hdf5NoiseFilter filter(err);
  std::cerr.rdbuf(&filter);
  quadmc::cli::mpi::init(&argc, &argv);
  const int code = dispatch(argc, argv);
  quadmc::cli::mpi::finalize();
  std::cerr.flush();
  std::cerr.rdbuf(err);  // the filter ends with main
  if (code == quadmc::cli::kExitOutput) {
    // After a failed write (disk full) HDF5 still holds the file it could not close and
    // crashes closing it again at exit: leave without running its clean-up.
    std::fflush(stdout);
    std::_Exit(code);
  }
  return code;
}

namespace {

int dispatch(int argc, char** argv) {
  using namespace quadmc::cli;
  // --verbose (anywhere) keeps HDF5's own error stack on stderr.
  bool verbose = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--verbose") != 0) continue;
    verbose = true;
    for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
    --argc;
    --i;
  }
  if (!verbose) quadmc::h5::silence_errors();
  // --plugin FILE (anywhere, repeatable): controller plug-ins, loaded before the command
  // reads its config (docs/plugins.md).
  std::vector<std::string> plugins;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    int take = 0;
    if (a == "--plugin") {
      if (i + 1 >= argc || std::strncmp(argv[i + 1], "--", 2) == 0) {
        std::cerr << "quadmc: --plugin needs a FILE.so\n";
        return kExitInvalid;
      }
      plugins.push_back(argv[i + 1]);
      take = 2;
    } else if (a.rfind("--plugin=", 0) == 0) {
      plugins.push_back(a.substr(9));
      take = 1;
    }
    if (take == 0) continue;
    for (int j = i; j + take < argc; ++j) argv[j] = argv[j + take];
    argc -= take;
    --i;
  }
  if (argc < 2) {
    std::cerr << kUsage;
    return kExitInvalid;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << kUsage;
    return kExitOk;
  }
  if (cmd == "--version" || cmd == "-V") {
    std::cout << "quadmc " << quadmc::kVersion << " (" << quadmc::kGitCommit << ")\n"
              << "vector math: " << quadmc::simd::describe()
              << ", Highway contrib math (QUADMC_SIMD selects a lower path)\n";
    return kExitOk;
  }
  // Sub-command argv: argv[1..] so the command name is argv[0] for Boost.
  const int sub_argc = argc - 1;
  char** sub_argv = argv + 1;
  try {
    for (const std::string& p : plugins) quadmc::load_plugin(p, "--plugin");
    if (cmd == "simulate") return cmd_simulate(sub_argc, sub_argv, argc, argv);
    if (cmd == "list") return cmd_list(sub_argc, sub_argv);
    if (cmd == "check") return cmd_check(sub_argc, sub_argv);
    if (cmd == "run") return cmd_run(sub_argc, sub_argv, argc, argv);
    if (cmd == "summarize") return cmd_summarize(sub_argc, sub_argv);
    if (cmd == "margin") return cmd_margin(sub_argc, sub_argv, argc, argv);
    if (cmd == "rare") return cmd_rare(sub_argc, sub_argv, argc, argv);
    if (cmd == "worst") return cmd_worst(sub_argc, sub_argv, argc, argv);
    if (cmd == "merge") return cmd_merge(sub_argc, sub_argv, argc, argv);
    if (cmd == "diff") return cmd_diff(sub_argc, sub_argv);
    if (cmd == "export") return cmd_export(sub_argc, sub_argv);
    if (cmd == "sensitivity") return cmd_sensitivity(sub_argc, sub_argv, argc, argv);
  } catch (...) {
    // Every rank fails alike; rank 0 alone says why.
    const std::exception_ptr e = std::current_exception();
    const std::string msg = error_message(e);
    if (mpi::rank() == 0 && !msg.empty()) print_error(cmd, msg);
    return exit_code(e);
  }
  std::cerr << "quadmc: unknown command '" << cmd << "'\n\n" << kUsage;
  return kExitInvalid;
}

}  // namespace
