// quadmc margin: per variant, the largest parameter value at which a criterion holds.
// The search is a MarginSession (workflow/margin_session.hpp); this file parses the
// options and prints the table.

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "quadmc/workflow/margin_session.hpp"
#include "quadmc/workflow/text_table.hpp"

namespace quadmc::cli {

namespace {

std::string rate_ci(const MarginEvaluation& e) {
  return format_g4(e.failure_rate()) + " [" + format_g4(e.failure_ci.lo) + ", " +
         format_g4(e.failure_ci.hi) + "]";
}

// Options of `quadmc margin` into a request; false after --help.
bool parse_margin(int argc, char** argv, MarginRequest& rq, bool& quiet) {
  po::options_description desc(
      "usage: quadmc margin STUDY.ini --parameter KEY --range LO,HI --criterion EXPR\n"
      "                     [--tol T] [--samples N] [--threads T] [--out FILE]\n"
      "                     [--set section.key=value]... [--force] [--quiet]\n"
      "\nFor each study variant, finds the largest value of KEY in [LO, HI] at which "
      "the\ncriterion holds, by bisection on the same (paired) samples at every value. "
      "Criteria:\n'failure_rate <= 0.05', 'p95(pos_tail_max) <= 0.2', 'median(pos_rms) "
      "< 0.1', ...\n(STAT = pNN | median | mean | min | max; failed samples count as "
      "the worst value).\nThe criterion must hold below the margin and fail above it "
      "(monotone); a criterion\nmet everywhere or nowhere in the range is reported as "
      "such.\n\noptions");
  double tol = 0.0;
  long samples = -1, threads = 0;
  desc.add_options()("help,h", "show this help")(
      "parameter", po::value(&rq.parameter),
      "numeric config key to vary, e.g. disturbance.force.amplitude")(
      "range", po::value(&rq.range), "LO,HI")("criterion", po::value(&rq.criterion),
                                              "criterion that must hold")(
      "tol", po::value(&tol), "bracket width to stop at (default (HI - LO) / 64)")(
      "samples,n", po::value(&samples),
      "samples per evaluation (overrides study.samples)")(
      "threads,j", po::value(&threads), "OpenMP threads (default: all cores)")(
      "out,o", po::value(&rq.out), "output HDF5 file (default results/<name>_margin.h5)")(
      "set", po::value(&rq.sets)->composing(),
      "override a config key: section.key=value")("force", po::bool_switch(&rq.force),
                                                  "overwrite FILE if it exists")(
      "quiet,q", po::bool_switch(&quiet), "no per-evaluation progress lines");
  po::options_description hidden;
  hidden.add_options()("config", po::value(&rq.config));
  po::variables_map vm;
  if (!parse_args(argc, argv, desc, hidden, {{"config", 1}}, "margin", vm)) return false;
  if (rq.config.empty()) throw CliError{kExitInvalid, "STUDY.ini is required"};
  if (vm.count("threads") && (threads < 1 || threads > 1024))
    throw CliError{kExitInvalid,
                   "--threads " + std::to_string(threads) + " must be in [1, 1024]"};
  if (vm.count("tol")) rq.tol = tol;
  if (vm.count("samples")) rq.samples = samples;
  rq.threads = static_cast<int>(threads);
  return true;
}

void print_margins(const MarginSession& m, const std::vector<MarginResult>& results) {
  std::printf(
      "margin of %s in [%s, %s] for criterion '%s' (%llu paired samples per evaluation, "
      "tol %s)\n",
      m.parameter().name().c_str(), format_g4(m.lo()).c_str(), format_g4(m.hi()).c_str(),
      m.criterion().text.c_str(), static_cast<unsigned long long>(m.plan().n_samples),
      format_g4(m.tol()).c_str());
  std::printf("failure = %s%s\n", m.failure_definition().c_str(),
              m.oscillation_defaulted()
                  ? "\n  (the oscillation check is on by default in quadmc margin; "
                    "--set fail.oscillation=false for a divergence margin)"
                  : "");
  // Columns as wide as their widest cell (a margin of "3.125" is not padded to fit
  // ">= 10 (holds in the whole range)" unless a row holds one).
  // Columns as wide as their widest cell (a margin of "3.125" is not padded to fit
  // ">= 10 (holds in the whole range)" unless a row holds one).
  std::vector<std::vector<std::string>> rows{{"variant", "margin", "bracket",
                                              "failure rate at lo [95% CI]",
                                              "failure rate at hi [95% CI]", "evals"}};
  for (std::size_t v = 0; v < results.size(); ++v) {
    const MarginResult& r = results[v];
    std::string margin, bracket, at_lo, at_hi;
    switch (r.outcome) {
      case MarginResult::Outcome::kFound:
        margin = format_g4(r.margin);
        bracket = "[";  // appended piecewise: GCC 12 warns (-Wrestrict) on "[" + s
        bracket += format_g4(r.lo.value) + ", " + format_g4(r.hi.value) + "]";
        at_lo = rate_ci(r.lo);
        at_hi = rate_ci(r.hi);
        break;
      case MarginResult::Outcome::kHoldsEverywhere:
        margin = ">= " + format_g4(m.hi()) + " (holds in the whole range)";
        at_lo = rate_ci(r.evaluations.front());
        at_hi = rate_ci(r.lo);
        break;
      case MarginResult::Outcome::kFailsEverywhere:
        margin = "none (fails already at " + format_g4(m.lo()) + ")";
        at_lo = rate_ci(r.lo);
        break;
    }
    rows.push_back({m.plan().variants[v].name, margin, bracket, at_lo, at_hi,
                    std::to_string(r.evaluations.size())});
  }
  std::printf("%s", text_table(rows, {false, false, false, false, false, true}).c_str());
  for (std::size_t v = 0; v < results.size(); ++v)
    if (results[v].stopped_early)
      std::printf(
          "note: %s stopped after %zu evaluations, before the bracket reached the "
          "tolerance\n",
          m.plan().variants[v].name.c_str(), results[v].evaluations.size());
}

}  // namespace

int cmd_margin(int argc, char** argv, int argc0, char** argv0) {
  MarginRequest rq;
  bool quiet = false;
  if (!parse_margin(argc, argv, rq, quiet)) return kExitOk;
  rq.command_line = joined_command_line(argc0, argv0);
  std::atomic<bool> early_stop{false};
  StopOnSignal signals(early_stop);  // from the start: a stop leaves no file behind
  MarginSession m(rq);
  signals.retarget(m.stop_flag());
  for (const auto& w : m.warnings())
    std::fprintf(stderr, "quadmc margin: warning: %s\n", w.c_str());
  m.check_output();
  if (!quiet) {
    const Criterion& c = m.criterion();
    const std::string stat = c.stat == Criterion::Stat::kFailureRate
                                 ? "failure_rate"
                                 : c.text.substr(0, c.text.find(' '));
    m.set_on_evaluation([&m, stat](const std::string& v, const MarginEvaluation& e) {
      std::fprintf(stderr, "  %s: %s = %s -> %s = %s (%s)\n", v.c_str(),
                   m.parameter().name().c_str(), format_g4(e.value).c_str(), stat.c_str(),
                   format_g4(e.statistic).c_str(), e.holds ? "holds" : "fails");
    });
  }
  const std::vector<MarginResult> results = m.run();
  print_margins(m, results);
  m.write(results);
  std::printf("-> %s\n", m.output().c_str());
  return kExitOk;
}

}  // namespace quadmc::cli
