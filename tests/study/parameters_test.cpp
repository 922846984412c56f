#include "quadmc/study/parameters.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "quadmc/study/config.hpp"

namespace quadmc {
namespace {

std::vector<ConfigEntry> entries(
    std::initializer_list<std::pair<const char*, const char*>> kv) {
  std::vector<ConfigEntry> out;
  for (const auto& [k, v] : kv) out.push_back({k, v, "test"});
  return out;
}

TEST(Parameters, ScalarFillsListAndSuffixAddressesElement) {
  const Config c = build_config(entries({{"disturbance.force.amplitude", "0.5"},
                                         {"disturbance.force.amplitude_z", "2"},
                                         {"gains.translational.K", "0.1, 0.2, 0.3"},
                                         {"gains.translational.K_z", "1, 1, 2"},
                                         {"gains.attitude.lambda1_2", "7"}}));
  EXPECT_DOUBLE_EQ(c.scenario.disturbance.force.amplitude.x(), 0.5);
  EXPECT_DOUBLE_EQ(c.scenario.disturbance.force.amplitude.z(), 2.0);
  EXPECT_DOUBLE_EQ(c.scenario.translational.axis[1].k[2], 0.3);
  EXPECT_DOUBLE_EQ(c.scenario.translational.axis[2].k[2], 2.0);
  EXPECT_DOUBLE_EQ(c.scenario.attitude.lambda1.y(), 7.0);
  EXPECT_DOUBLE_EQ(c.scenario.attitude.lambda1.x(), 3.0);
}

TEST(Parameters, PresetAppliesBeforeExplicitValuesRegardlessOfOrder) {
  const Config c =
      build_config(entries({{"vehicle.mass", "0.9"}, {"vehicle.preset", "hummingbird"}}));
  EXPECT_DOUBLE_EQ(c.scenario.vehicle.mass_kg, 0.9);
  EXPECT_DOUBLE_EQ(c.scenario.nominal.mass_kg, 0.5);  // nominal stays the preset's
  EXPECT_DOUBLE_EQ(c.scenario.vehicle.inertia_kgm2.x(), 3.65e-3);
}

TEST(Parameters, LaterEntryOverridesEarlier) {
  const Config c = build_config(
      entries({{"scenario.duration_s", "10"}, {"scenario.duration_s", "12.5"}}));
  EXPECT_DOUBLE_EQ(c.scenario.sim.duration_s, 12.5);
}

TEST(Parameters, ResolvedIniRoundTripsExactly) {
  const Config c = build_config(entries({{"vehicle.preset", "crazyflie"},
                                         {"vehicle.inertia_xx", "1.2345678901234567e-5"},
                                         {"gains.translational.M_y", "2, 2.5, 3.1"},
                                         {"initial.omega", "reference"},
                                         {"gains.attitude.switching", "sat"},
                                         {"vehicle.mixer", "true"}}));
  const std::string ini = scenario_to_ini(c.scenario);
  // Parse the text back through the same builder (a tiny INI reader for the test).
  std::vector<ConfigEntry> back;
  std::string section, line;
  std::istringstream in(ini);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line.front() == '[') {
      section = line.substr(1, line.size() - 2);
      continue;
    }
    const auto eq = line.find(" = ");
    back.push_back({section + "." + line.substr(0, eq), line.substr(eq + 3), "ini"});
  }
  const Config d = build_config(back);
  EXPECT_EQ(scenario_to_ini(d.scenario), ini);
  EXPECT_DOUBLE_EQ(d.scenario.vehicle.inertia_kgm2.x(), 1.2345678901234567e-5);
  EXPECT_DOUBLE_EQ(d.scenario.translational.axis[1].level[1].M, 2.5);
  EXPECT_DOUBLE_EQ(d.scenario.translational.axis[0].level[1].M, 3.0);
  EXPECT_EQ(d.scenario.initial.omega_mode, OmegaInit::kReference);
  EXPECT_TRUE(d.scenario.vehicle.mixer);
}

TEST(Parameters, ErrorsNameKeyAndValue) {
  auto message = [](std::initializer_list<std::pair<const char*, const char*>> kv) {
    try {
      build_config(entries(kv));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"vehicle.mas", "1"}}).find("did you mean 'vehicle.mass'"),
            std::string::npos);
  EXPECT_NE(message({{"vehicle.mass", "abc"}}).find("'abc' is not a number"),
            std::string::npos);
  EXPECT_NE(message({{"vehicle.mass", "-2"}}).find("vehicle.mass"), std::string::npos);
  EXPECT_NE(message({{"initial.position", "1, 2"}}).find("initial.position"),
            std::string::npos);
  EXPECT_NE(message({{"scenario.plant", "boat"}}).find("boat"), std::string::npos);
  EXPECT_NE(message({{"gains.attitude.model_compensation", "maybe"}}).find("maybe"),
            std::string::npos);
  EXPECT_NE(message({{"scenario.substeps", "2.5"}}).find("scenario.substeps"),
            std::string::npos);
  EXPECT_NE(message({{"sample.vehicle.preset", "uniform(0,1)"}}).find("not numeric"),
            std::string::npos);
}

TEST(Parameters, FindParamElementSpellings) {
  ASSERT_TRUE(find_param("gains.translational.K_x_3"));
  EXPECT_EQ(find_param("gains.translational.K_x_3")->element, 2);
  EXPECT_EQ(find_param("gains.translational.K_x_3")->def->name, "K_x");
  EXPECT_EQ(find_param("disturbance.torque.bias_y")->element, 1);
  EXPECT_FALSE(find_param("gains.attitude.K_x"));
  EXPECT_FALSE(find_param("vehicle.mass_x"));
}

}  // namespace
}  // namespace quadmc
