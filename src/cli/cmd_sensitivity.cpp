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

/// Replicates R of `--interval replicates` when --replicates is not given.
constexpr std::uint64_t kDefaultReplicates = 10;

std::string num(double v, const char* f = "%.3f") {
  if (std::isnan(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string with_ci(double x, const Interval& ci) {
  return num(x) + " [" + num(ci.lo) + ", " + num(ci.hi) + "]";
}

/// Largest number of simulations per variant (study.samples' upper bound).
constexpr std::uint64_t kMaxPerVariant = 100000000;

/// The replicates R of the design from --interval and --replicates (given: whether
/// --replicates was on the command line), checked before anything runs: replicates
/// needs R in [2, 1000] (default kDefaultReplicates), bootstrap R = 1 (its default).
std::uint64_t checked_replicates(const std::string& interval, long replicates,
                                 bool given) {
  if (interval == "replicates") {
    if (!given) return kDefaultReplicates;
    if (replicates < 2 || replicates > 1000)
      throw CliError{kExitInvalid, "--replicates " + std::to_string(replicates) +
                                       " must be in [2, 1000] with --interval "
                                       "replicates (independent designs whose spread "
                                       "gives the interval)"};
    return static_cast<std::uint64_t>(replicates);
  }
  if (interval == "bootstrap") {
    if (given && replicates != 1)
      throw CliError{kExitInvalid, "--replicates " + std::to_string(replicates) +
                                       " with --interval bootstrap: the bootstrap "
                                       "resamples the rows of one design (give "
                                       "--replicates 1 or leave it out)"};
    return 1;
  }
  throw CliError{kExitInvalid, "--interval '" + interval +
                                   "' is not an interval method (replicates or "
                                   "bootstrap)"};
}

/// The table's title: estimators, interval method, N, R, k and the cost.
void print_title(const StudySensitivity& s, std::uint64_t per_variant) {
  if (s.replicates >= 2) {
    std::printf(
        "\nSobol indices (Jansen estimators; 95%% CI from R = %llu independently "
        "shifted Sobol replicates: pooled estimate +- t(%llu, 0.975) sd/sqrt(R) of the "
        "replicates), N = %llu base points per replicate, k = %zu parameters, R N "
        "(k + 2) = %llu simulations per variant\n",
        static_cast<unsigned long long>(s.replicates),
        static_cast<unsigned long long>(s.replicates - 1),
        static_cast<unsigned long long>(s.base_samples), s.parameters.size(),
        static_cast<unsigned long long>(per_variant));
    return;
  }
  std::printf(
      "\nSobol indices (Jansen estimators, 95%% bootstrap CI over the base rows), N = "
      "%llu base points, k = %zu parameters, %llu simulations per variant\n",
      static_cast<unsigned long long>(s.base_samples), s.parameters.size(),
      static_cast<unsigned long long>(per_variant));
}

/// One row per (variant, metric, parameter) of the metrics `shown`.
void print_table(const StudySensitivity& s, const std::vector<std::string>& shown) {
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
}

/// What check_study() finds in the configured study.
struct CheckedStudy {
  std::string name;                ///< study.name
  std::vector<ParamGroup> groups;  ///< the parameters: one per [sample] entry
  std::size_t n_variants{0};       ///< variants run on every sample
  std::vector<std::string> shown;  ///< metrics to print (the failure indicator last)
};

/// The study as configured, refused (CliError, exit 2) before anything runs when it
/// reads a design, has a sweep, no [sample] parameter or an unknown --metric.
CheckedStudy check_study(const StudyRequest& rq, const std::vector<std::string>& metrics) {
  CheckedStudy out;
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
  out.groups = plan0.groups();
  if (out.groups.empty())
    throw CliError{kExitInvalid, "the study has no [sample] parameter to analyse"};
  // Metrics to print, checked before anything runs.
  std::vector<std::string> named;  // --metric failure alone prints the indicator only
  for (const auto& m : metrics)
    if (m != "failure") named.push_back(m);
  if (metrics.empty() || !named.empty())
    for (const auto& c : resolve_metric_columns(cfg.scenario.plant, named))
      out.shown.push_back(c.name);
  out.shown.push_back("failure");
  out.name = cfg.study.name;
  out.n_variants = plan0.variants.size();
  return out;
}

/// The design and its cost on stderr before the run.
void announce(const std::vector<ParamGroup>& groups, std::uint64_t n, std::uint64_t reps,
              std::size_t n_variants) {
  const std::uint64_t per_variant = reps * n * (groups.size() + 2);
  std::string names;
  for (const auto& g : groups) names += (names.empty() ? "" : ", ") + g.name;
  const auto all = static_cast<unsigned long long>(per_variant * n_variants);
  if (reps >= 2)
    std::fprintf(stderr,
                 "quadmc sensitivity: k = %zu parameters (%s), N = %llu base points x "
                 "R = %llu replicates: R N (k + 2) = %llu simulations per variant, %llu "
                 "in all; 95%% intervals from the replicates' spread\n",
                 groups.size(), names.c_str(), static_cast<unsigned long long>(n),
                 static_cast<unsigned long long>(reps),
                 static_cast<unsigned long long>(per_variant), all);
  else
    std::fprintf(stderr,
                 "quadmc sensitivity: k = %zu parameters (%s), N = %llu base points: "
                 "N (k + 2) = %llu simulations per variant, %llu in all; 95%% "
                 "intervals by bootstrap over the base rows\n",
                 groups.size(), names.c_str(), static_cast<unsigned long long>(n),
                 static_cast<unsigned long long>(per_variant), all);
}

const char* const kUsage =
    "usage: quadmc sensitivity STUDY.ini [--metric M]... [--samples N] [--threads T]\n"
    "                          [--interval replicates|bootstrap] [--replicates R]\n"
    "                          [--seed S] [--out FILE] [--set section.key=value]...\n"
    "                          [--resume | --force] [--quiet]\n"
    "\nSobol sensitivity indices of the study's [sample] parameters (one per entry; a\n"
    "per-axis list key is one parameter): Saltelli's design of N base points (A, B "
    "and\n"
    "AB_i from a 2d-dimensional Sobol sequence), repeated R times with independent\n"
    "digital shifts, so R N (k + 2) simulations per variant for k parameters (N is\n"
    "per replicate: the default R = 10, N = 128 costs 1280 (k + 2)), written as a\n"
    "complete study with study.sampler = saltelli, study.replicates = R plus\n"
    "/sensitivity/<variant>/<metric>; Jansen's first-order (S1) and total (ST) "
    "indices\n"
    "of all R N rows pooled, with 95% CIs per variant for every metric and the "
    "failure\n"
    "indicator: from the spread of the R replicates' own estimates (pooled +-\n"
    "t(R-1, 0.975) sd/sqrt(R)), or with --interval bootstrap from a percentile\n"
    "bootstrap over the base rows of one design (R = 1, N (k + 2) simulations; it\n"
    "treats the Sobol rows as independent draws: far too wide on smooth metrics).\n"
    "Prints one row per (variant, metric, parameter).\n\noptions";

// The tables of a complete sensitivity study file and the reading notes.
void print_results(const std::string& out, std::uint64_t per_variant,
                   const std::vector<std::string>& shown) {
  StudySensitivity s;
  try {
    s = read_sensitivity(out);
  } catch (const std::exception& e) {
    throw CliError{kExitOutput, e.what()};
  }
  if (s.tables.empty())
    throw CliError{kExitOutput, "'" + out + "' has no /sensitivity group"};
  print_title(s, per_variant);
  print_table(s, shown);
  std::printf(
      "\nS1: share of the metric's variance due to the parameter alone; ST: including "
      "its interactions (0 <= S1 <= ST in theory; estimates outside are sampling error). "
      "rows: base rows (of all replicates) whose k + 2 runs all ended ok (a metric) or "
      "were valid (failure); "
      "'-': undefined (no variance, e.g. no failure at all). An interval containing 0 is "
      "not distinguishable from 0; a larger --samples%s narrows them.\nFile: %s\n",
      s.replicates >= 2 ? " (or --replicates)" : "", out.c_str());
}

}  // namespace

int cmd_sensitivity(int argc, char** argv, int argc0, char** argv0) {
  po::options_description desc(kUsage);
  StudyRequest rq;
  RunOptions o;
  o.cmd = "sensitivity";
  std::vector<std::string> metrics;
  long base = 128, threads = 0, replicates = 0;
  std::string seed, interval = "replicates";
  bool resume = false, force = false;
  desc.add_options()("help,h", "show this help")(
      "metric,m", po::value(&metrics)->composing(),
      "metric to print (repeatable; default pos_rms and pos_tail_max; the failure "
      "indicator is always printed; the file holds every metric)")(
      "samples,n", po::value(&base)->default_value(128),
      "base points N per replicate (a power of 2 keeps the Sobol net balanced)")(
      "interval", po::value(&interval)->default_value("replicates"),
      "95% intervals: replicates (the spread of R independently shifted designs) or "
      "bootstrap (percentile bootstrap over the rows of one design)")(
      "replicates,r", po::value(&replicates),
      "replicates R of the design for --interval replicates, in [2, 1000] (default "
      "10); the cost is R N (k + 2) simulations per variant")(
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
  const std::uint64_t reps = checked_replicates(interval, replicates,
                                                vm.count("replicates") > 0);
  if (vm.count("threads") && (threads < 1 || threads > 1024))
    throw CliError{kExitInvalid,
                   "--threads " + std::to_string(threads) + " must be in [1, 1024]"};
  if (vm.count("seed")) rq.seed = seed;
  rq.threads = static_cast<int>(threads);
  rq.mode = resume  ? StudyRequest::Mode::kResume
            : force ? StudyRequest::Mode::kForce
                    : StudyRequest::Mode::kCreate;
  const bool out_given = vm.count("out") > 0;

  const CheckedStudy st = check_study(rq, metrics);
  const std::vector<ParamGroup>& groups = st.groups;
  const std::uint64_t n = static_cast<std::uint64_t>(base);
  const std::uint64_t per_variant = reps * n * (groups.size() + 2);
  if (per_variant > kMaxPerVariant)
    throw CliError{kExitInvalid, "--samples " + std::to_string(n) + " with --replicates " +
                                     std::to_string(reps) + " and k = " +
                                     std::to_string(groups.size()) +
                                     " parameters is R N (k + 2) = " +
                                     std::to_string(per_variant) +
                                     " simulations per variant, more than the " +
                                     std::to_string(kMaxPerVariant) + " of a study"};
  rq.sets.push_back("study.sampler=saltelli");
  rq.sets.push_back("study.replicates=" + std::to_string(reps));
  rq.sets.push_back("study.samples=" + std::to_string(per_variant));
  if (!out_given) rq.out = "results/" + st.name + "_sensitivity.h5";
  if (!o.quiet) announce(groups, n, reps, st.n_variants);

  StudyReport report;
  const int code = run_study(rq, o, argc0, argv0, out_given, &report);
  if (!report.complete) return code;
  print_results(report.out, per_variant, st.shown);
  return code;
}

}  // namespace quadmc::cli
