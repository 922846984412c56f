// quadmc simulate: one closed-loop simulation written to HDF5.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "quadmc/io/simulation_writer.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/study/runner.hpp"

namespace quadmc::cli {

namespace {

// Tracking error at the last trace row: |p - p_d| (quadrotor), |x1| (small plants),
// |euler - euler_ref| (attitude plant).
double final_error(const Trace& tr) {
  auto last = [&](const char* name) -> const double* {
    const TraceColumn* c = tr.find(name);
    return c && !c->data.empty() ? c->data.data() + c->data.size() - c->width : nullptr;
  };
  if (const double* p = last("position")) {
    const double* r = last("position_ref");
    return std::sqrt(std::pow(p[0] - r[0], 2) + std::pow(p[1] - r[1], 2) +
                     std::pow(p[2] - r[2], 2));
  }
  if (const double* x = last("x")) return std::fabs(x[0]);
  if (const double* e = last("euler")) {
    const double* r = last("euler_ref");
    return std::sqrt(std::pow(e[0] - r[0], 2) + std::pow(e[1] - r[1], 2) +
                     std::pow(e[2] - r[2], 2));
  }
  return NAN;
}

}  // namespace

int cmd_simulate(int argc, char** argv, int argc0, char** argv0) {
  po::options_description desc(
      "usage: quadmc simulate [CONFIG.ini] --variant V [--set section.key=value]... "
      "--out FILE\n"
      "\nRuns one closed-loop simulation with the nominal values of CONFIG (defaults "
      "without\n"
      "CONFIG) and writes /trace/*, /metrics/*, /status to FILE (overwritten if "
      "present).\n"
      "\noptions");
  std::string config, variant, out;
  long sample = -1, point = 0;
  std::vector<std::string> sets;
  bool quiet = false;
  desc.add_options()                                                          //
      ("help,h", "show this help")                                            //
      ("variant,v", po::value(&variant), "controller variant, e.g. teel+bs")  //
      ("set", po::value(&sets)->composing(),
       "override a config key: section.key=value")               //
      ("out,o", po::value(&out), "output HDF5 file (required)")  //
      ("sample,s", po::value(&sample),
       "replay sample i of the study CONFIG exactly (same sampled values as in run)")  //
      ("point,p", po::value(&point), "with --sample: the sweep point (default 0)")     //
      ("quiet,q", po::bool_switch(&quiet), "no result line on stdout");
  po::options_description hidden;
  hidden.add_options()("config", po::value(&config));
  po::variables_map vm;
  if (!parse_args(argc, argv, desc, hidden, {{"config", 1}}, "simulate", vm))
    return kExitOk;
  if (out.empty()) throw CliError{kExitInvalid, "--out FILE is required"};

  Config cfg;
  try {
    cfg = load_config(config, sets);
  } catch (const ConfigError& e) {
    throw CliError{kExitInvalid, e.what()};
  }
  if (variant.empty()) {
    variant = cfg.study.variants.empty() ? default_variant(cfg.scenario.plant)
                                         : cfg.study.variants.front();
  }
  Variant v;
  try {
    v = parse_variant(cfg.scenario.plant, variant);
  } catch (const std::invalid_argument& e) {
    throw CliError{kExitInvalid, std::string("--variant: ") + e.what()};
  }
  check_writable(out);

  Trace trace;
  trace.stride = cfg.scenario.sim.trace_stride;
  const auto t0 = std::chrono::steady_clock::now();
  SimulationResult r;
  if (vm.count("point") && !vm.count("sample")) {
    throw CliError{kExitInvalid,
                   "--point needs --sample (it picks the sweep point of a study sample)"};
  }
  if (vm.count("sample")) {
    // Replay: the scenario of sample i is a pure function of (config, seed, i, sampler).
    StudyPlan plan;
    try {
      if (cfg.study.variants.empty()) cfg.study.variants = {v.name};
      plan = make_plan(cfg);
    } catch (const std::invalid_argument& e) {
      throw CliError{kExitInvalid, e.what()};
    }
    if (sample < 0 || static_cast<std::uint64_t>(sample) >= plan.n_samples) {
      throw CliError{kExitInvalid,
                     "--sample " + std::to_string(sample) + " is outside [0, " +
                         std::to_string(plan.n_samples) + ") (study.samples)"};
    }
    if (point < 0 || static_cast<std::uint64_t>(point) >= plan.n_points()) {
      throw CliError{kExitInvalid,
                     "--point " + std::to_string(point) + " is outside [0, " +
                         std::to_string(plan.n_points()) + ") (sweep points)"};
    }
    const SampleGenerator gen(plan);
    r = run_sample(gen, static_cast<std::uint64_t>(sample),
                   static_cast<std::uint64_t>(point), v, &trace);
  } else {
    r = simulate(cfg.scenario, v, &trace);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  Provenance prov{joined_command_line(argc0, argv0), cfg.resolved_ini()};
  try {
    write_simulation(out, prov, cfg.scenario.plant, v.name, r, trace);
  } catch (const std::exception& e) {
    throw CliError{kExitOutput, e.what()};
  }
  if (!quiet) {
    const MetricValues& m = r.metrics;
    const double final_err = final_error(trace);
    std::printf(
        "%s on %s: status %s%s%s, pos_rms %.4g, pos_tail_max %.4g, final error %.3g; "
        "%llu steps in %.3f s -> %s\n",
        v.name.c_str(), plant_name(cfg.scenario.plant).c_str(), status_name(r.status),
        r.message.empty() ? "" : " (", r.message.empty() ? "" : (r.message + ")").c_str(),
        m[metric_offset(Metric::kPosRms)], m[metric_offset(Metric::kPosTailMax)],
        final_err, static_cast<unsigned long long>(r.steps), wall, out.c_str());
  }
  return r.status == Status::kError ? kExitSimError : kExitOk;
}

}  // namespace quadmc::cli
