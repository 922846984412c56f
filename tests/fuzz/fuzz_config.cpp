// Fuzz harness of the INI/config reader: any input is either refused with ConfigError
// (std::invalid_argument) or gives a Config whose resolved INI text reads back to the
// same Config (the text stored in every result file must round-trip); a study config
// then builds its plan and, when small, the first sample's scenario.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "quadmc/study/config_file.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/study/study_plan.hpp"

using namespace quadmc;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Config cfg;
  try {
    cfg = build_config(read_ini_text(text, "fuzz.ini"));
  } catch (const std::invalid_argument&) {
    return 0;  // refused with a message: fine
  }
  const std::string ini = cfg.resolved_ini();
  try {
    const Config again = build_config(read_ini_text(ini, "resolved"));
    if (again.resolved_ini() != ini) {
      std::fprintf(stderr, "resolved config does not round-trip:\n%s\n---\n%s\n",
                   ini.c_str(), again.resolved_ini().c_str());
      std::abort();
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "resolved config refused: %s\n%s\n", e.what(), ini.c_str());
    std::abort();
  }
  if (!cfg.has_variants) return 0;
  try {
    const StudyPlan plan = make_plan(cfg);
    if (plan.n_samples <= 1000 && plan.n_points() <= 100) {
      const SampleGenerator gen(plan);
      (void)gen.scenario(0, 0);
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
