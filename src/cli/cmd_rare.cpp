// quadmc rare: per variant, the probability of a rare event by subset simulation. The
// estimate is a RareSession (workflow/rare_session.hpp); this file parses the options
// and prints the table.

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "search_command.hpp"
#include "quadmc/workflow/rare_session.hpp"
#include "quadmc/workflow/text_table.hpp"

namespace quadmc::cli {

namespace {

// Options of `quadmc rare` into a request; false after --help.
bool parse_rare(int argc, char** argv, RareRequest& rq, bool& quiet) {
  po::options_description desc(
      "usage: quadmc rare STUDY.ini --event EXPR [--samples-per-level N]\n"
      "                   [--level-probability P0] [--budget B] [--threads T] [--out FILE]\n"
      "                   [--set section.key=value]... [--force | --resume] [--quiet]\n"
      "\nFor each study variant, estimates the probability of EXPR under the study's "
      "[sample]\ndistributions by subset simulation (Au & Beck 2001): levels of "
      "conditional probability\nP0 climbed by Markov chains, far below 1/N. Events: "
      "'failure' (the run fails; levels\non the margin-to-failure score max(pos_max / "
      "fail.position_m, 1 - r33_min)) or\n'METRIC OP x' ('pos_rms > 0.5', 'r33_min < "
      "0.3'; a failed run is the metric's worst\nvalue). Prints P, its 95 % interval, "
      "its coefficient of variation and each variant's\nratio to the reference "
      "variant.\n\noptions");
  long n = 0, budget = 0, threads = 0;
  double p0 = 0.1;
  desc.add_options()("help,h", "show this help")(
      "event", po::value(&rq.event), "the event: failure | METRIC OP x")(
      "samples-per-level,n", po::value(&n), "simulations per level N (default 1000)")(
      "level-probability", po::value(&p0),
      "conditional probability P0 of each level (default 0.1; N P0 whole)")(
      "budget", po::value(&budget),
      "most simulations per variant (default: up to 30 levels)")(
      "threads,j", po::value(&threads), "OpenMP threads (default: all cores)")(
      "out,o", po::value(&rq.out), "output HDF5 file (default results/<name>_rare.h5)")(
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
  if (!parse_args(argc, argv, desc, hidden, {{"config", 1}}, "rare", vm)) return false;
  if (rq.config.empty()) throw CliError{kExitInvalid, "STUDY.ini is required"};
  if (vm.count("threads") && (threads < 1 || threads > 1024))
    throw CliError{kExitInvalid,
                   "--threads " + std::to_string(threads) + " must be in [1, 1024]"};
  if (vm.count("samples-per-level")) rq.samples_per_level = n;
  if (vm.count("budget")) rq.budget = budget;
  rq.level_probability = p0;
  rq.threads = static_cast<int>(threads);
  return true;
}

}  // namespace

int cmd_rare(int argc, char** argv, int argc0, char** argv0) {
  RareRequest rq;
  bool quiet = false;
  if (!parse_rare(argc, argv, rq, quiet)) return kExitOk;
  rq.command_line = joined_command_line(argc0, argv0);
  return run_search<RareSession>(
      rq, quiet, "rare",
      [](RareSession& s, ProgressThrottle& throttle) {
        s.set_on_progress([&throttle](const std::string& v, std::uint64_t done) {
          if (throttle.due(v))
            std::fprintf(stderr, "  %s: %llu simulations\n", v.c_str(),
                         static_cast<unsigned long long>(done));
        });
      },
      [](const RareSummary& r) { return rare_report(r); });
}

}  // namespace quadmc::cli
