// quadmc margin: per variant, the largest parameter value at which a criterion holds.

#include <omp.h>
#include <sys/stat.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "quadmc/io/h5.hpp"
#include "quadmc/io/provenance.hpp"
#include "quadmc/study/margin.hpp"
#include "quadmc/study/runner.hpp"
#include "quadmc/study/study_plan.hpp"
#include "quadmc/study/study_summary.hpp"

namespace quadmc::cli {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_margin_signal(int) { g_stop.store(true); }

std::string g6(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string fr(const MarginEvaluation& e) {
  return g6(e.failure_rate()) + " [" + g6(e.failure_ci.lo) + ", " + g6(e.failure_ci.hi) +
         "]";
}

}  // namespace

int cmd_margin(int argc, char** argv, int argc0, char** argv0) {
  po::options_description desc(
      "usage: quadmc margin STUDY.ini --parameter KEY --range LO,HI --criterion EXPR\n"
      "                     [--tol T] [--samples N] [--threads T] [--out FILE]\n"
      "                     [--set section.key=value]... [--force] [--quiet]\n"
      "\nFor each study variant, finds the largest value of KEY in [LO, HI] at which "
      "the\n"
      "criterion holds, by bisection on the same (paired) samples at every value. "
      "Criteria:\n"
      "'failure_rate <= 0.05', 'p95(pos_tail_max) <= 0.2', 'median(pos_rms) < 0.1', ...\n"
      "(STAT = pNN | median | mean | min | max; failed samples count as the worst "
      "value).\n"
      "The criterion must hold below the margin and fail above it (monotone); a "
      "criterion\n"
      "met everywhere or nowhere in the range is reported as such.\n\noptions");
  std::string config, key, range, criterion, out;
  std::vector<std::string> sets;
  double tol = 0.0;
  long samples = -1, threads = 0;
  bool force = false, quiet = false;
  desc.add_options()("help,h", "show this help")(
      "parameter", po::value(&key),
      "numeric config key to vary, e.g. disturbance.force.amplitude")(
      "range", po::value(&range), "LO,HI")("criterion", po::value(&criterion),
                                           "criterion that must hold")(
      "tol", po::value(&tol), "bracket width to stop at (default (HI - LO) / 64)")(
      "samples,n", po::value(&samples),
      "samples per evaluation (overrides study.samples)")(
      "threads,j", po::value(&threads), "OpenMP threads (default: all cores)")(
      "out,o", po::value(&out), "output HDF5 file (default results/<name>_margin.h5)")(
      "set", po::value(&sets)->composing(), "override a config key: section.key=value")(
      "force", po::bool_switch(&force), "overwrite FILE if it exists")(
      "quiet,q", po::bool_switch(&quiet), "no per-evaluation progress lines");
  po::options_description hidden;
  hidden.add_options()("config", po::value(&config));
  po::variables_map vm;
  if (!parse_args(argc, argv, desc, hidden, {{"config", 1}}, "margin", vm))
    return kExitOk;
  if (config.empty()) throw CliError{kExitInvalid, "STUDY.ini is required"};
  if (key.empty()) throw CliError{kExitInvalid, "--parameter KEY is required"};
  if (range.empty()) throw CliError{kExitInvalid, "--range LO,HI is required"};
  if (criterion.empty()) throw CliError{kExitInvalid, "--criterion EXPR is required"};
  if (vm.count("samples")) {
    if (samples < 1)
      throw CliError{kExitInvalid,
                     "--samples " + std::to_string(samples) + " must be >= 1"};
    sets.push_back("study.samples=" + std::to_string(samples));
  }
  if (vm.count("threads") && (threads < 1 || threads > 1024)) {
    throw CliError{kExitInvalid,
                   "--threads " + std::to_string(threads) + " must be in [1, 1024]"};
  }
  const int n_threads = threads > 0 ? static_cast<int>(threads) : omp_get_num_procs();

  StudyPlan plan;
  Criterion crit;
  ParamRef ref;
  double lo = 0.0, hi = 0.0;
  try {
    plan = make_plan(load_config(config, sets));
    for (const auto& w : plan.warnings)
      std::fprintf(stderr, "quadmc margin: warning: %s\n", w.c_str());
    if (plan.sweep.active()) {
      throw ConfigError(
          "margin varies --parameter itself: remove the [sweep] section from '" + config +
          "'");
    }
    const auto r = find_param(key);
    if (!r) {
      const std::string s = nearest(key, all_param_spellings());
      throw ConfigError("--parameter '" + key + "' is not a config key" +
                        (s.empty() ? "" : "; did you mean '" + s + "'?"));
    }
    if (!r->def->numeric()) throw ConfigError("--parameter '" + key + "' is not numeric");
    ref = *r;
    const auto parts = split_list(range);
    if (parts.size() != 2) throw ConfigError("--range '" + range + "' must be LO,HI");
    lo = parse_real("--range", parts[0]);
    hi = parse_real("--range", parts[1]);
    if (!(lo < hi)) throw ConfigError("--range '" + range + "': LO must be below HI");
    if (vm.count("tol") && !(tol > 0.0))
      throw ConfigError("--tol " + g6(tol) + " must be > 0");
    if (!vm.count("tol")) tol = (hi - lo) / 64.0;
    crit = parse_criterion(criterion, plan.config.scenario.plant);
    for (const SampledParam& sp : plan.params) {
      if (params_overlap(*sp.ref.def,
                         sp.ref.def->kind == ParamKind::kReal ? -1 : sp.element, *ref.def,
                         ref.element) &&
          !sp.dist.is_scale()) {
        throw ConfigError("'sample." + sp.name + "' overrides --parameter " + key +
                          "; sample it only with a scale_* distribution");
      }
    }
    // Both range ends must give a valid scenario.
    for (double x : {lo, hi}) {
      Scenario sc = plan.config.scenario;
      if (ref.element >= 0 || ref.def->kind == ParamKind::kReal) {
        set_param_value(sc, ref, std::max(ref.element, 0), x);
      } else {
        for (int e = 0; e < 3; ++e) set_param_value(sc, ref, e, x);
      }
      try {
        sc.validate();
      } catch (const std::invalid_argument& e) {
        throw ConfigError("--range end " + g6(x) + " for " + key +
                          " is invalid: " + e.what());
      }
    }
  } catch (const std::invalid_argument& e) {
    throw CliError{kExitInvalid, e.what()};
  }
  if (out.empty()) {
    ::mkdir("results", 0755);
    out = "results/" + plan.config.study.name + "_margin.h5";
  }
  if (file_exists(out) && !force) {
    throw CliError{kExitOutput, "'" + out + "' exists; use --force to overwrite"};
  }
  check_writable(out);

  g_stop.store(false);
  std::signal(SIGINT, on_margin_signal);
  std::signal(SIGTERM, on_margin_signal);
  const std::uint64_t N = plan.n_samples;
  std::vector<MarginResult> results;
  std::uint64_t sims = 0;
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    StudyPlan ep = plan;
    ep.variants = {plan.variants[v]};
    ep.reference = 0;
    ep.config.study.traces = 0;
    auto eval = [&](double x) {
      ep.sweep = SweepPlan{};
      ep.sweep.axes.push_back({ref, ref.name(), {x}});
      ep.sweep.points = {{x}};
      const SampleGenerator gen(ep);
      StudyResults r;
      r.reset(1, N);
      RunnerOptions opt;
      opt.threads = n_threads;
      opt.cancel = &g_stop;
      if (!run_study(ep, gen, r, opt)) throw CliError{kExitInterrupted, "interrupted"};
      sims += r.simulations;
      MarginEvaluation e;
      e.value = x;
      const auto& vr = r.variants[0];
      e.statistic = criterion_statistic(crit, plan.config.scenario.plant,
                                        vr.status.data(), vr.metrics.data(), N);
      e.holds = crit.holds(e.statistic);
      const FailureStats f = failure_stats(vr.status.data(), N);
      e.n_run = f.n_run;
      e.n_failed = f.n_run - f.counts[0];
      e.failure_ci = f.ci;
      if (!quiet) {
        std::fprintf(stderr, "  %s: %s = %s -> %s = %s (%s)\n",
                     plan.variants[v].name.c_str(), key.c_str(), g6(x).c_str(),
                     crit.stat == Criterion::Stat::kFailureRate
                         ? "failure_rate"
                         : crit.text.substr(0, crit.text.find(' ')).c_str(),
                     g6(e.statistic).c_str(), e.holds ? "holds" : "fails");
      }
      return e;
    };
    results.push_back(bisect_margin(eval, lo, hi, tol));
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  std::printf(
      "margin of %s in [%s, %s] for criterion '%s' (%llu paired samples per evaluation, "
      "tol %s)\n",
      key.c_str(), g6(lo).c_str(), g6(hi).c_str(), crit.text.c_str(),
      static_cast<unsigned long long>(N), g6(tol).c_str());
  std::printf("%-14s %-34s %-22s %-30s %-30s %5s\n", "variant", "margin", "bracket",
              "failure rate at lo [95% CI]", "failure rate at hi [95% CI]", "evals");
  for (std::size_t v = 0; v < results.size(); ++v) {
    const MarginResult& m = results[v];
    std::string margin, bracket, at_lo, at_hi;
    switch (m.outcome) {
      case MarginResult::Outcome::kFound:
        margin = g6(m.margin);
        bracket = "[" + g6(m.lo.value) + ", " + g6(m.hi.value) + "]";
        at_lo = fr(m.lo);
        at_hi = fr(m.hi);
        break;
      case MarginResult::Outcome::kHoldsEverywhere:
        margin = ">= " + g6(hi) + " (holds in the whole range)";
        at_lo = fr(m.evaluations.front());
        at_hi = fr(m.lo);
        break;
      case MarginResult::Outcome::kFailsEverywhere:
        margin = "none (fails already at " + g6(lo) + ")";
        at_lo = fr(m.lo);
        break;
    }
    std::printf("%-14s %-34s %-22s %-30s %-30s %5zu\n", plan.variants[v].name.c_str(),
                margin.c_str(), bracket.c_str(), at_lo.c_str(), at_hi.c_str(),
                m.evaluations.size());
  }

  try {
    const std::string tmp = out + ".partial";
    {
      h5::File f = h5::File::create(tmp);
      H5::Group root = f.root();
      write_provenance(root, Provenance{joined_command_line(argc0, argv0),
                                        plan.config.resolved_ini()});
      h5::set_attr(root, "study_name", plan.config.study.name);
      h5::set_attr(root, "parameter", ref.name());
      h5::set_attr(root, "range_lo", lo);
      h5::set_attr(root, "range_hi", hi);
      h5::set_attr(root, "tol", tol);
      h5::set_attr(root, "criterion", crit.text);
      h5::set_attr(root, "n_samples", static_cast<std::uint64_t>(N));
      h5::set_attr(root, "simulations", sims);
      std::string vn;
      for (const auto& v : plan.variants) vn += (vn.empty() ? "" : ",") + v.name;
      h5::set_attr(root, "variants", vn);
      for (std::size_t v = 0; v < results.size(); ++v) {
        const MarginResult& m = results[v];
        H5::Group g = h5::ensure_group(root, "margin/" + plan.variants[v].name);
        h5::set_attr(g, "outcome", std::string(m.outcome_name()));
        h5::set_attr(g, "margin", m.margin);
        h5::set_attr(g, "bracket_lo",
                     m.outcome == MarginResult::Outcome::kFound ? m.lo.value : NAN);
        h5::set_attr(g, "bracket_hi",
                     m.outcome == MarginResult::Outcome::kFound ? m.hi.value : NAN);
        std::vector<double> val, stat, rate, clo, chi;
        std::vector<std::uint8_t> holds;
        std::vector<std::uint64_t> nrun;
        for (const auto& e : m.evaluations) {
          val.push_back(e.value);
          stat.push_back(e.statistic);
          holds.push_back(e.holds ? 1 : 0);
          rate.push_back(e.failure_rate());
          clo.push_back(e.failure_ci.lo);
          chi.push_back(e.failure_ci.hi);
          nrun.push_back(e.n_run);
        }
        h5::write_doubles(g, "value", val);
        h5::write_doubles(g, "statistic", stat);
        h5::write_uint8(g, "holds", holds);
        h5::write_doubles(g, "failure_rate", rate);
        h5::write_doubles(g, "failure_ci_lo", clo);
        h5::write_doubles(g, "failure_ci_hi", chi);
        h5::write_uint64(g, "n_run", nrun);
      }
      f.flush();
    }
    if (std::rename(tmp.c_str(), out.c_str()) != 0)
      throw std::runtime_error("cannot rename " + tmp);
  } catch (const std::exception& e) {
    throw CliError{kExitOutput, e.what()};
  }
  std::printf("-> %s\n", out.c_str());
  return kExitOk;
}

}  // namespace quadmc::cli
