// The README's config reference documents every key the registry accepts, so the docs
// cannot silently fall behind the code.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "quadmc/study/parameters.hpp"

namespace quadmc {
namespace {

TEST(ReadmeKeys, EveryConfigKeyIsDocumented) {
  std::ifstream in(std::string(QUADMC_SOURCE_DIR) + "/README.md");
  ASSERT_TRUE(in) << "README.md not found";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string readme = ss.str();
  const auto at = readme.find("## Config reference");
  ASSERT_NE(at, std::string::npos);
  const std::string ref = readme.substr(at);
  for (const auto& d : scenario_params()) {
    // The per-axis translational overrides are documented as the range `M_x` ... `K_z`.
    const bool per_axis = d.section == "gains.translational" && d.name.size() == 3 &&
                          d.name[1] == '_';
    if (per_axis) continue;
    EXPECT_NE(ref.find("`" + d.name + "`"), std::string::npos)
        << d.key() << " is not in the README's config reference";
  }
  EXPECT_NE(ref.find("`M_x` … `K_z`"), std::string::npos);
}

}  // namespace
}  // namespace quadmc
