// quadmc list: plants, trajectories, variants, metrics, presets and config keys.

#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/study/parameters.hpp"

namespace quadmc::cli {

int cmd_list(int argc, char** argv) {
  if (argc > 1 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << "usage: quadmc list\n\nPrints plants, trajectories, variants, metrics, "
                 "vehicle presets and every config key with its default.\n";
    return kExitOk;
  }
  std::cout << "plants and their variants:\n";
  for (const auto& p : plant_names()) {
    std::cout << "  " << p << ":";
    for (const auto& v : variant_names(parse_plant(p))) std::cout << " " << v;
    std::cout << "\n";
  }
  std::cout << "\ntrajectories:";
  for (const auto& t : trajectory_names()) std::cout << " " << t;
  std::cout << "\nvehicle presets:";
  for (const auto& p : vehicle_preset_names()) std::cout << " " << p;
  std::cout << "\n\nmetrics:\n";
  for (int i = 0; i < kMetricCount; ++i) {
    const MetricInfo& m = metric_info(static_cast<Metric>(i));
    std::printf("  %-16s %-10s %s%s\n", m.name, m.unit, m.doc,
                m.width == 3 ? " (3 values)" : "");
  }
  std::cout << "\nconfig keys (default value; lists take 1 or 3 values):\n";
  const Scenario def;
  for (const auto& d : scenario_params()) {
    std::string val;
    if (d.kind == ParamKind::kReal) {
      val = format_real(*d.element(const_cast<Scenario&>(def), 0));
    } else if (d.kind == ParamKind::kVector) {
      for (int i = 0; i < 3; ++i)
        val += (i ? ", " : "") + format_real(*d.element(const_cast<Scenario&>(def), i));
    } else {
      val = d.get_text(def);
    }
    std::string extra;
    if (!d.choices.empty()) {
      extra = " [";
      for (std::size_t i = 0; i < d.choices.size(); ++i)
        extra += (i ? "|" : "") + d.choices[i];
      extra += "]";
    }
    std::printf("  %-38s = %-22s %s%s%s\n", d.key().c_str(), val.c_str(), d.doc.c_str(),
                d.unit.empty() ? "" : (" [" + d.unit + "]").c_str(), extra.c_str());
  }
  return kExitOk;
}

}  // namespace quadmc::cli
