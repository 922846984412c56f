// quadmc sensitivity: Sobol indices of a study's [sample] parameters (docs/design.md,
// "Sensitivity indices"). The study runs as `quadmc run` does, with study.sampler =
// saltelli and N (k + 2) samples; the writer adds /sensitivity before the file is
// complete, and this command prints the table.

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "quadmc/io/study_reader.hpp"
#include "quadmc/study/config_file.hpp"
#include "quadmc/study/study_summary.hpp"

namespace quadmc::cli {

namespace {

std::string num(double v, const char* f = "%.3f") {
  if (std::isnan(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string with_ci(double x, const Interval& ci) {
  return num(x) + " [" + num(ci.lo) + ", " + num(ci.hi) + "]";
}

}  // namespace

int cmd_sensitivity(int argc, char** argv, int argc0, char** argv0) {
  po::options_description desc(
      "usage: quadmc sensitivity STUDY.ini [--metric M]... [--samples N] [--threads T]\n"
      "                          [--seed S] [--out FILE] [--set section.key=value]...\n"
      "                          [--resume | --force] [--quiet]\n"
      "\nSobol sensitivity indices of the study's [sample] parameters (one per entry; a\n"
      "per-axis list key is one parameter): Saltelli's design of N base points (A, B "
      "and\n"
      "AB_i from a 2d-dimensional Sobol sequence), so N (k + 2) simulations per variant\n"
      "for k parameters, written as a complete study with study.sampler = saltelli plus\n"
      "/sensitivity/<variant>/<metric>; Jansen's first-order (S1) and total (ST) "
      "indices\n"
      "with percentile-bootstrap 95% CIs per variant for every metric and the failure\n"
      "indicator. Prints one row per (variant, metric, parameter).\n\noptions");
  StudyRequest rq;
  RunOptions o;
  o.cmd = "sensitivity";
  std::vector<std::string> metrics;
  long base = 128, threads = 0;
  std::string seed;
  bool resume = false, force = false;
  desc.add_options()("help,h", "show this help")(
      "metric,m", po::value(&metrics)->composing(),
      "metric to print (repeatable; default pos_rms and pos_tail_max; the failure "
      "indicator is always printed; the file holds every metric)")(
      "samples,n", po::value(&base)->default_value(128),
      "base points N (a power of 2 keeps the Sobol net balanced)")(
      "threads,j", po::value(&threads), "OpenMP threads (default: all cores)")(
      "seed", po::value(&seed), "master seed (overrides study.seed)")(
      "out,o", po::value(&rq.out),
      "output HDF5 file (default results/<study.name>_sensitivity.h5)")(
      "set", po::value(&rq.sets)->composing(),
      "override a config key: section.key=value")(
      "resume", po::bool_switch(&resume), "finish an interrupted sensitivity study")(
      "force", po::bool_switch(&force), "overwrite FILE if it exists")(
      "quiet,q", po::bool_switch(&o.quiet), "no progress display");
  po::options_description hidden;
  hidden.add_options()("config", po::value(&rq.config))(
      "debug-stop-after", po::value(&rq.stop_after),
      "testing aid: act as if interrupted after this many simulations");
  po::variables_map vm;
  if (!parse_args(argc, argv, desc, hidden, {{"config", 1}}, "sensitivity", vm))
    return kExitOk;
  if (rq.config.empty()) throw CliError{kExitInvalid, "STUDY.ini is required"};
  if (resume && force)
    throw CliError{kExitInvalid, "--resume and --force exclude each other"};
  if (base < 2 || base > (1L << 30))
    throw CliError{kExitInvalid, "--samples " + std::to_string(base) +
                                     " must be in [2, 2^30] (base points N)"};
  if (vm.count("threads") && (threads < 1 || threads > 1024))
    throw CliError{kExitInvalid,
                   "--threads " + std::to_string(threads) + " must be in [1, 1024]"};
  if (vm.count("seed")) rq.seed = seed;
  rq.threads = static_cast<int>(threads);
  rq.mode = resume  ? StudyRequest::Mode::kResume
            : force ? StudyRequest::Mode::kForce
                    : StudyRequest::Mode::kCreate;
  const bool out_given = vm.count("out") > 0;

  // The parameters of the study as configured: one per [sample] entry.
  const Config cfg = load_config(rq.config, rq.sets);
  if (cfg.design.active())
    throw CliError{kExitInvalid,
                   "the study reads [sample] design = '" + cfg.design.path +
                       "': quadmc sensitivity draws its own Saltelli design; remove "
                       "the design entry"};
  const StudyPlan plan0 = make_plan(cfg);
  if (plan0.sweep.active())
    throw CliError{kExitInvalid,
                   "the study has a [sweep]: quadmc sensitivity analyses one point; fix "
                   "the swept keys with --set and run it per point"};
  const std::vector<ParamGroup> groups = plan0.groups();
  if (groups.empty())
    throw CliError{kExitInvalid, "the study has no [sample] parameter to analyse"};
  // Metrics to print, checked before anything runs.
  std::vector<std::string> shown;
  std::vector<std::string> named;  // --metric failure alone prints the indicator only
  for (const auto& m : metrics)
    if (m != "failure") named.push_back(m);
  if (metrics.empty() || !named.empty())
    for (const auto& c : resolve_metric_columns(cfg.scenario.plant, named))
      shown.push_back(c.name);
  shown.push_back("failure");
  const std::uint64_t n = static_cast<std::uint64_t>(base);
  const std::uint64_t per_variant = n * (groups.size() + 2);
  rq.sets.push_back("study.sampler=saltelli");
  rq.sets.push_back("study.samples=" + std::to_string(per_variant));
  if (!out_given) rq.out = "results/" + cfg.study.name + "_sensitivity.h5";
  std::string names;
  for (const auto& g : groups) names += (names.empty() ? "" : ", ") + g.name;
  if (!o.quiet)
    std::fprintf(stderr,
                 "quadmc sensitivity: k = %zu parameters (%s), N = %llu base points: "
                 "N (k + 2) = %llu simulations per variant, %llu in all\n",
                 groups.size(), names.c_str(), static_cast<unsigned long long>(n),
                 static_cast<unsigned long long>(per_variant),
                 static_cast<unsigned long long>(per_variant * plan0.variants.size()));

  StudyReport report;
  const int code = run_study(rq, o, argc0, argv0, out_given, &report);
  if (!report.complete) return code;
  StudySensitivity s;
  try {
    s = read_sensitivity(report.out);
  } catch (const std::exception& e) {
    throw CliError{kExitOutput, e.what()};
  }
  if (s.tables.empty())
    throw CliError{kExitOutput, "'" + report.out + "' has no /sensitivity group"};
  std::printf(
      "\nSobol indices (Jansen estimators, 95%% bootstrap CI over the base rows), N = "
      "%llu base points, k = %zu parameters, %llu simulations per variant\n",
      static_cast<unsigned long long>(s.base_samples), s.parameters.size(),
      static_cast<unsigned long long>(per_variant));
  std::printf("%-14s %-14s %-34s %5s   %-26s %-26s\n", "variant", "metric", "parameter",
              "rows", "S1 [95% CI]", "ST [95% CI]");
  for (const auto& t : s.tables) {
    if (std::find(shown.begin(), shown.end(), t.metric) == shown.end()) continue;
    bool defined = false;
    for (const SobolIndex& x : t.index) defined = defined || !std::isnan(x.st);
    if (!defined) {
      std::printf("%-14s %-14s %-34s %5llu   %s\n", t.variant.c_str(), t.metric.c_str(),
                  "(every parameter)", static_cast<unsigned long long>(t.n_rows),
                  t.metric == "failure" ? "- (no run failed: no variance)"
                                        : "- (no variance or fewer than 2 rows)");
      continue;
    }
    for (std::size_t g = 0; g < t.index.size() && g < s.parameters.size(); ++g) {
      const SobolIndex& x = t.index[g];
      std::printf("%-14s %-14s %-34s %5llu   %-26s %-26s\n", t.variant.c_str(),
                  t.metric.c_str(), s.parameters[g].c_str(),
                  static_cast<unsigned long long>(t.n_rows),
                  with_ci(x.s1, x.s1_ci).c_str(), with_ci(x.st, x.st_ci).c_str());
    }
  }
  std::printf(
      "\nS1: share of the metric's variance due to the parameter alone; ST: including "
      "its interactions (0 <= S1 <= ST in theory; estimates outside are sampling error). "
      "rows: base rows whose k + 2 runs all ended ok (a metric) or were valid (failure); "
      "'-': undefined (no variance, e.g. no failure at all). An interval containing 0 is "
      "not distinguishable from 0; a larger --samples narrows them.\nFile: %s\n",
      report.out.c_str());
  return code;
}

}  // namespace quadmc::cli
