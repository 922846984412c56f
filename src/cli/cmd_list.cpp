// quadmc list: plants, trajectories, variants, metrics, presets and config keys.

#include <iostream>

#include "cli_common.hpp"
#include "commands.hpp"
#include "quadmc/math/simd.hpp"
#include "quadmc/sim/batched.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/sim/variant.hpp"
#include "quadmc/study/config.hpp"
#include "quadmc/study/distribution.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/study/sampler.hpp"

namespace quadmc::cli {

int cmd_list(int argc, char** argv) {
  if (argc > 1 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::cout << "usage: quadmc list\n\nPrints plants, trajectories, variants, metrics, "
                 "vehicle presets, samplers, distributions and every config key with its "
                 "default.\n";
    return kExitOk;
  }
  std::cout << "plants and their variants (* : runs on the batched engine, " << batch_width()
            << " lanes on this machine's " << simd::path_name(simd::path())
            << " path; the others run on the scalar engine):\n";
  for (const auto& p : plant_names()) {
    std::cout << "  " << p << ":";
    for (const auto& v : variant_names(parse_plant(p)))
      std::cout << " " << v << (batched_variant(parse_variant(parse_plant(p), v)) ? "*" : "");
    std::cout << "\n";
  }
  std::cout << "\ntrajectories:";
  for (const auto& t : trajectory_names()) std::cout << " " << t;
  std::cout << "\nvehicle presets:";
  for (const auto& p : vehicle_preset_names()) std::cout << " " << p;
  std::cout << "\n\nmetrics (better: the direction comparisons, win and criteria use; a "
               "failed run ranks worst in it):\n";
  std::printf("  %-16s %-10s %-7s %s\n", "name", "unit", "better", "definition");
  for (int i = 0; i < kMetricCount; ++i) {
    const MetricInfo& m = metric_info(static_cast<Metric>(i));
    std::printf("  %-16s %-10s %-7s %s%s\n", m.name, m.unit, direction_name(m.direction),
                m.doc, m.width == 3 ? " (3 values)" : "");
  }
  std::cout << "\nsamplers:";
  for (const auto& n : sampler_names()) std::cout << " " << n;
  std::cout
      << "\ndistributions ([sample] values; each also as scale_NAME(...), a factor on "
         "the key's value):\n ";
  for (const auto& d : distribution_signatures()) std::cout << " " << d;
  std::cout << "\n\n[study] and [sweep] settings (default value):\n";
  for (const SettingKey& k : setting_keys()) {
    std::printf("  %-38s = %-22s  %s\n", k.key.c_str(), k.default_value.c_str(),
                k.doc.c_str());
  }
  std::cout
      << "\n[sample] KEY = DISTRIBUTION   draws any numeric key below (or one element, "
         "KEY_x) per sample\n"
         "[sample] design = FILE.csv    an external design: header row of keys, one row "
         "of absolute values per sample (study.samples defaults to the row count)\n"
         "[sweep]  KEY = VALUES         a list 'a, b, c', linspace(a, b, n) or "
         "logspace(a, b, n) of any numeric key below (or element)\n"
         "[criteria] VARIANT = EXPR, ...  robustness criteria (* = every variant): "
         "failure_rate <= x, pNN|median|mean|min|max(METRIC) OP x,\n"
         "                               median_diff(METRIC, OTHER) OP x, "
         "win_rate(METRIC, OTHER) OP x\n";
  std::cout << "\nconfig keys (default value; lists take 1 or 3 values, one element is "
               "KEY_x, KEY_y, KEY_z or KEY_1, KEY_2, KEY_3):\n";
  for (const auto& d : scenario_params()) {
    const std::string val = default_text(d);
    std::string extra;
    if (!d.choices.empty()) {
      extra = " [";
      for (std::size_t i = 0; i < d.choices.size(); ++i)
        extra += (i ? "|" : "") + d.choices[i];
      extra += "]";
    }
    std::printf("  %-38s = %-22s  %s%s%s\n", d.key().c_str(), val.c_str(), d.doc.c_str(),
                d.unit.empty() ? "" : (" [" + d.unit + "]").c_str(), extra.c_str());
  }
  return kExitOk;
}

}  // namespace quadmc::cli
