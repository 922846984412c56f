#include "quadmc/workflow/simulation_case.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "io/h5.hpp"
#include "quadmc/io/simulation_writer.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/study/config_file.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/study/runner.hpp"
#include "quadmc/study/study_plan.hpp"
#include "quadmc/workflow/errors.hpp"
#include "quadmc/workflow/output_file.hpp"

namespace quadmc {

SimulationCase::SimulationCase(const SimulationRequest& rq) : request_(rq) {
  config_ = load_config(rq.config, rq.sets);
  std::string name = rq.variant;
  if (name.empty()) {
    name = config_.study.variants.empty() ? default_variant(config_.scenario.plant)
                                          : config_.study.variants.front();
  }
  try {
    variant_ = parse_variant(config_.scenario.plant, name);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("--variant: ") + e.what());
  }
  if (rq.point && !rq.sample)
    throw ConfigError(
        "--point needs --sample (it picks the sweep point of a study sample)");
  scenario_ = config_.scenario;
  if (rq.sample) {
    // Replay: the scenario of sample i is a pure function of (config, seed, i, sampler).
    Config cfg = config_;
    if (cfg.study.variants.empty()) cfg.study.variants = {variant_.name};
    StudyPlan plan;
    try {
      plan = make_plan(cfg);
    } catch (const ConfigError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      throw ConfigError(e.what());
    }
    const long i = *rq.sample, p = rq.point.value_or(0);
    if (i < 0 || static_cast<std::uint64_t>(i) >= plan.n_samples)
      throw ConfigError("--sample " + std::to_string(i) + " is outside [0, " +
                        std::to_string(plan.n_samples) + ") (study.samples)");
    if (p < 0 || static_cast<std::uint64_t>(p) >= plan.n_points())
      throw ConfigError("--point " + std::to_string(p) + " is outside [0, " +
                        std::to_string(plan.n_points()) + ") (sweep points)");
    const SampleGenerator gen(plan);
    if (plan.design) {
      design_sha1_ = plan.design->sha1;
      design_path_ = plan.design->path;
    }
    scenario_ =
        gen.scenario(static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(p));
  }
}

void SimulationCase::run() {
  trace_ = Trace{};
  trace_.stride = config_.scenario.sim.trace_stride;
  const auto t0 = std::chrono::steady_clock::now();
  result_ = request_.sample ? simulate_sampled(scenario_, variant_, &trace_)
                            : simulate(scenario_, variant_, &trace_);
  wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double SimulationCase::final_error() const {
  auto last = [&](const char* name) -> const double* {
    const TraceColumn* c = trace_.find(name);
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

void SimulationCase::claim_output(const std::string& path, bool force) {
  check_output_apart("--out", path,
                     {{"the config file", request_.config}, {"the design file", design_path_}});
  if (file_exists(path) && !force) {
    // An earlier simulate output (root attributes variant and plant, a /trace group and
    // no /variants) is replaced as before; anything else only with --force.
    bool simulation = false;
    try {
      h5::File f = h5::File::open(path, false);
      const H5::Group root = f.root();
      simulation = h5::has_attr(root, "variant") && h5::has_attr(root, "plant") &&
                   !h5::exists(root, "variants");
    } catch (...) {
      simulation = false;
    }
    if (!simulation)
      throw OutputError("'" + path +
                        "' exists and is not a quadmc simulate output (a study, a config "
                        "or another file); use --force to replace it");
  }
  lock_ = std::make_unique<OutputLock>(partial_path(path));
}

void SimulationCase::write(const std::string& path) const {
  try {
    write_simulation(
        path, Provenance{request_.command_line, config_.resolved_ini(), design_sha1_},
        config_.scenario.plant, variant_.name, result_, trace_);
  } catch (...) {
    // e.g. a full disk: no empty or half-written temporary is left behind
    std::remove(partial_path(path).c_str());
    throw OutputError(h5::current_exception_message());
  }
}

}  // namespace quadmc
