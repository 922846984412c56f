// The README's config reference documents every key the registry accepts, in its own
// section, so the docs cannot silently fall behind the code.

#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "quadmc/study/parameters.hpp"

namespace quadmc {
namespace {

// "section.key" of every key in the README's config reference table: the first column
// names the section (empty: as the row above), the second lists the keys in backticks.
std::set<std::string> documented_keys(const std::string& readme) {
  const auto at = readme.find("## Config reference");
  EXPECT_NE(at, std::string::npos);
  const auto end = readme.find("\n## ", at + 1);
  std::istringstream in(readme.substr(at, end - at));
  std::set<std::string> keys;
  std::string line, section;
  const std::regex tick("`([^`]+)`");
  while (std::getline(in, line)) {
    if (line.rfind("| ", 0) != 0) continue;
    const auto c1 = line.find('|', 1), c2 = line.find('|', c1 + 1);
    if (c1 == std::string::npos || c2 == std::string::npos) continue;
    const std::string first = line.substr(1, c1 - 1),
                      second = line.substr(c1 + 1, c2 - c1 - 1);
    std::smatch m;
    if (std::regex_search(first, m, tick)) section = m[1];
    for (auto it = std::sregex_iterator(second.begin(), second.end(), tick);
         it != std::sregex_iterator(); ++it)
      keys.insert(section + "." + (*it)[1].str());
  }
  return keys;
}

TEST(ReadmeKeys, EveryConfigKeyIsDocumentedInItsSection) {
  std::ifstream in(std::string(QUADMC_SOURCE_DIR) + "/README.md");
  ASSERT_TRUE(in) << "README.md not found";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::set<std::string> keys = documented_keys(ss.str());
  ASSERT_GT(keys.size(), 30u);
  for (const auto& d : scenario_params()) {
    // The per-axis translational overrides are documented as the range `M_x` ... `K_z`.
    const bool per_axis =
        d.section == "gains.translational" && d.name.size() == 3 && d.name[1] == '_';
    const std::string key = per_axis ? "gains.translational.M_x" : d.key();
    EXPECT_TRUE(keys.count(key)) << key << " is not in the README's config reference";
  }
  EXPECT_TRUE(keys.count("gains.translational.K_z"));
  // And nothing documented that the reader would refuse.
  for (const auto& k : keys) {
    if (k == "gains.translational.K_z") continue;
    EXPECT_TRUE(find_param(k).has_value()) << k << " is documented but not a key";
  }
}

std::string read_source(const std::string& rel) {
  std::ifstream in(std::string(QUADMC_SOURCE_DIR) + "/" + rel);
  EXPECT_TRUE(in) << rel << " not found";
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The README's set-up section lists exactly the packages scripts/setup_env.sh installs,
// group by group (build and main job, tests, checks).
TEST(ReadmeKeys, SetUpSectionListsEveryInstalledPackage) {
  const std::string env = read_source("scripts/setup_env.sh");
  const std::string readme = read_source("README.md");
  std::set<std::string> all;
  for (const std::string group : {"BUILD", "TEST", "CHECKS"}) {
    const std::string head = "QUADMC_PACKAGES_" + group + "=(";
    const auto a = env.find(head);
    ASSERT_NE(a, std::string::npos) << head;
    std::istringstream in(env.substr(a + head.size(), env.find(')', a) - a - head.size()));
    std::set<std::string> installed, listed;
    for (std::string w; in >> w;) installed.insert(w);
    ASSERT_FALSE(installed.empty()) << group;
    std::string lower = group;
    for (char& c : lower) c = static_cast<char>(std::tolower(c));
    const auto m = readme.find("<!-- packages:" + lower + " ");
    ASSERT_NE(m, std::string::npos) << lower;
    const auto open = readme.find('`', m), close = readme.find('`', open + 1);
    std::istringstream list(readme.substr(open + 1, close - open - 1));
    for (std::string w; list >> w;) listed.insert(w);
    EXPECT_EQ(listed, installed) << group;
    all.insert(installed.begin(), installed.end());
  }
  // The main job needs none of the test tools: demo.sh installs the build group alone.
  EXPECT_NE(read_source("scripts/demo.sh").find("quadmc_install_deps build"),
            std::string::npos);
  EXPECT_GT(all.size(), 25u);
}

// The demo's time is quoted in the README and in experiments/default.ini; both say the
// same (scripts/demo.sh prints the measured time).
TEST(ReadmeKeys, DemoTimeAgreesBetweenReadmeAndStudyFile) {
  const std::regex readme_time(
      "about\\s+(\\d+) s on 2 cores \\(`scripts/demo.sh` prints");
  const std::regex ini_time("About (\\d+) s on 2 cores\\n; \\(scripts/demo.sh prints");
  std::smatch a, b;
  const std::string readme = read_source("README.md");
  const std::string ini = read_source("experiments/default.ini");
  ASSERT_TRUE(std::regex_search(readme, a, readme_time));
  ASSERT_TRUE(std::regex_search(ini, b, ini_time));
  EXPECT_EQ(a[1].str(), b[1].str());
}

}  // namespace
}  // namespace quadmc
