// quadmc check: validate a config and report the theory conditions its gains violate.

#include <iostream>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "quadmc/sim/theory_checks.hpp"
#include "quadmc/sim/variant.hpp"
#include "quadmc/study/design.hpp"
#include "quadmc/study/study_plan.hpp"

namespace quadmc::cli {

int cmd_check(int argc, char** argv) {
  po::options_description desc(
      "usage: quadmc check CONFIG.ini [--set section.key=value]...\n"
      "\nValidates CONFIG (exit 2 naming the key and value if invalid) and reports, as\n"
      "warnings with the numbers involved, each theory condition the gains violate:\n"
      "Teel's L_i < M_i and M_i < L_{i+1}/2, the robust law's magnitude conditions with "
      "the\n"
      "configured disturbance bound, and the no-overturn proposition on the actual\n"
      "reference. Exit 0 when the config is valid, warnings or not.\n\noptions");
  std::string config;
  std::vector<std::string> sets;
  bool quiet = false;
  desc.add_options()("help,h", "show this help")(
      "set", po::value(&sets)->composing(), "override a config key: section.key=value")(
      "quiet,q", po::bool_switch(&quiet), "print warnings only");
  po::options_description hidden;
  hidden.add_options()("config", po::value(&config));
  po::variables_map vm;
  if (!parse_args(argc, argv, desc, hidden, {{"config", 1}}, "check", vm)) return kExitOk;
  if (config.empty()) throw CliError{kExitInvalid, "CONFIG.ini is required"};
  Config cfg;
  try {
    cfg = load_config(config, sets);
    // The study parts too: what `run` would refuse, `check` refuses.
    if (cfg.has_variants) {
      for (const auto& w : make_plan(cfg).warnings)
        std::cerr << "quadmc check: warning: " << w << "\n";
    } else {
      for (const auto& e : cfg.samples)
        parse_distribution("sample." + e.param.name(), e.distribution);
      if (cfg.design.active()) (void)read_design(cfg.design.path);
      const SweepPlan sweep = make_sweep(cfg);
      for (std::uint64_t p = 0; p < sweep.points.size(); ++p)
        apply_sweep_point(cfg.scenario, sweep, p).validate();
    }
  } catch (const std::invalid_argument& e) {
    throw CliError{kExitInvalid, e.what()};
  }
  const auto checks = check_theory(cfg.scenario);
  int warnings = 0;
  std::cout << "config valid: " << config << " (plant " << plant_name(cfg.scenario.plant)
            << ")\n";
  if (!checks.empty() && !quiet)
    std::cout << "theory conditions (warnings do not make a config invalid):\n";
  for (const auto& c : checks) {
    if (!c.ok) ++warnings;
    if (quiet && c.ok) continue;
    std::cout << (c.ok ? "  ok       " : "  warning  ") << "[" << c.group << "] "
              << c.message << "\n";
  }
  std::cout << warnings << " warning" << (warnings == 1 ? "" : "s") << "\n";
  return kExitOk;
}

}  // namespace quadmc::cli
