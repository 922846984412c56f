// quadmc worst: per variant, the worst case in the box of the [sample] parameters by
// CMA-ES. The search is a WorstSession (workflow/worst_session.hpp); this file parses
// the options and prints the table.

#include <cstdio>
#include <string>
#include <vector>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "search_command.hpp"
#include "quadmc/workflow/text_table.hpp"
#include "quadmc/workflow/worst_session.hpp"

namespace quadmc::cli {

namespace {

// Options of `quadmc worst` into a request; false after --help.
bool parse_worst(int argc, char** argv, WorstRequest& rq, bool& quiet) {
  po::options_description desc(
      "usage: quadmc worst STUDY.ini --metric M [--budget N] [--population L] [--seed S]\n"
      "                    [--threads T] [--out FILE] [--set section.key=value]...\n"
      "                    [--force | --resume] [--quiet]\n"
      "\nFor each study variant, searches the box of the [sample] parameters (a bounded\n"
      "distribution's support, +-3 sigma of a normal or lognormal one) for the worst case "
      "by\nCMA-ES: M = failure maximises the margin-to-failure score max(pos_max /\n"
      "fail.position_m, 1 - r33_min) and stops at the first failure; M = a metric\n"
      "maximises it in its bad direction (a failed run is the worst). Prints the worst\n"
      "case, when it was found, and a quadmc simulate command that replays it bit for "
      "bit\n(turbulence and noise are those of the nominal run).\n\noptions");
  long budget = 0, population = 0, threads = 0;
  unsigned long long seed = 0;
  desc.add_options()("help,h", "show this help")(
      "metric,m", po::value(&rq.metric), "failure | a metric column, e.g. pos_rms")(
      "budget", po::value(&budget), "most simulations per variant (default 200)")(
      "population", po::value(&population), "CMA-ES population (default 4 + 3 ln d)")(
      "seed", po::value(&seed), "search seed (default study.seed)")(
      "threads,j", po::value(&threads), "OpenMP threads (default: all cores)")(
      "out,o", po::value(&rq.out), "output HDF5 file (default results/<name>_worst.h5)")(
      "set", po::value(&rq.sets)->composing(), "override a config key: section.key=value")(
      "force", po::bool_switch(&rq.force), "overwrite FILE (or an interrupted search)")(
      "resume", po::bool_switch(&rq.resume),
      "continue the interrupted search in FILE.partial (the same file bit for bit)")(
      "quiet,q", po::bool_switch(&quiet), "no progress lines");
  po::options_description hidden;
  hidden.add_options()("config", po::value(&rq.config))(
      "debug-stop-after", po::value(&rq.stop_after),
      "testing aid: act as if interrupted after this many simulations");
  po::variables_map vm;
  if (!parse_args(argc, argv, desc, hidden, {{"config", 1}}, "worst", vm)) return false;
  if (rq.config.empty()) throw CliError{kExitInvalid, "STUDY.ini is required"};
  if (vm.count("threads") && (threads < 1 || threads > 1024))
    throw CliError{kExitInvalid,
                   "--threads " + std::to_string(threads) + " must be in [1, 1024]"};
  if (vm.count("budget")) rq.budget = budget;
  if (vm.count("population")) rq.population = population;
  if (vm.count("seed")) rq.seed = seed;
  rq.threads = static_cast<int>(threads);
  return true;
}

}  // namespace

int cmd_worst(int argc, char** argv, int argc0, char** argv0) {
  WorstRequest rq;
  bool quiet = false;
  if (!parse_worst(argc, argv, rq, quiet)) return kExitOk;
  rq.command_line = joined_command_line(argc0, argv0);
  return run_search<WorstSession>(
      rq, quiet, "worst",
      [](WorstSession& s, ProgressThrottle& throttle) {
        s.set_on_progress([&throttle](const std::string& v, std::uint64_t done, double best) {
          if (throttle.due(v))
            std::fprintf(stderr, "  %s: %llu simulations, best of the last generation %s\n",
                         v.c_str(), static_cast<unsigned long long>(done),
                         format_g4(best).c_str());
        });
      },
      [](const WorstSummary& w) { return worst_report(w); });
}

}  // namespace quadmc::cli
