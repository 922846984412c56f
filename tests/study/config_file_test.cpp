// The INI reader: line-numbered errors for lines that are neither key = value, a
// [section] nor a comment, and no hang on text that looks like Boost's message
// placeholders.
#include "quadmc/study/config_file.hpp"

#include <gtest/gtest.h>

#include <string>

#include "quadmc/study/config.hpp"
#include "quadmc/study/parameters.hpp"

namespace quadmc {
namespace {

std::string error_of(const std::string& text) {
  try {
    read_ini_text(text, "t.ini");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigFile, LineWithoutEqualsNamesFileLineAndText) {
  const std::string e = error_of("[study]\nsamples = 4\nseed 7\n");
  EXPECT_NE(e.find("t.ini:3"), std::string::npos) << e;
  EXPECT_NE(e.find("'seed 7'"), std::string::npos) << e;
  EXPECT_NE(e.find("key = value"), std::string::npos) << e;
}

// Found by tests/fuzz/fuzz_config: Boost's error text replaces "%invalid_line%" by the
// line in a loop, so a line containing the placeholder never terminated. ctest's time
// limit fails this test if that comes back.
TEST(ConfigFile, PlaceholderTextInABadLineIsEchoedNotExpanded) {
  for (const char* bad : {"%invalid_line%", "x %invalid_line% y", "%canonical_option%",
                          "%prefix_option% %value%"}) {
    const std::string e = error_of(std::string("[study]\n") + bad + "\n");
    EXPECT_NE(e.find(std::string("'") + bad + "'"), std::string::npos) << e;
    EXPECT_NE(e.find("t.ini:2"), std::string::npos) << e;
  }
}

TEST(ConfigFile, EmptyKeyIsRefused) {
  const std::string e = error_of("[study]\n = 4\n");
  EXPECT_NE(e.find("no key before '='"), std::string::npos) << e;
}

TEST(ConfigFile, CommentsSectionsAndBlankLinesStillRead) {
  const auto entries = read_ini_text(
      "; top\n\n[study]   # note\nsamples = 4  ; inline\n[sample]\n"
      "vehicle.mass = uniform(0.9, 1.1)\n",
      "t.ini");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].key, "study.samples");
  EXPECT_EQ(entries[0].value, "4");
  EXPECT_EQ(entries[0].origin, "t.ini:4");
  EXPECT_EQ(entries[1].key, "sample.vehicle.mass");
  EXPECT_EQ(entries[1].value, "uniform(0.9, 1.1)");
}

// Found by tests/fuzz/fuzz_config: "key =; text" kept "; text" as the value, which the
// resolved config printed as "key = ; text" and so read back as an empty value.
TEST(ConfigFile, SemicolonRightAfterEqualsStartsAComment) {
  const auto a = read_ini_text("[sweep]\nvehicle.mass =; note\n", "t.ini");
  const auto b = read_ini_text("[sweep]\nvehicle.mass = ; note\n", "t.ini");
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[0].value, "");
  EXPECT_EQ(b[0].value, "");
  // Inside a value a ';' without a space before it is kept (and refused later with a
  // hint).
  EXPECT_EQ(read_ini_text("[sample]\nvehicle.mass = uniform(1;2)\n", "t.ini")[0].value,
            "uniform(1;2)");
}

// Found by tests/fuzz/fuzz_config: "a, b,; c" made a variant named "; c", which the
// resolved config printed as "a, b, ; c", i.e. "a, b," and a comment.
TEST(ConfigFile, VariantNamesAreIdentifiers) {
  EXPECT_THROW(build_config(read_ini_text("[study]\nvariants = teel+bs,; x\n", "t.ini")),
               ConfigError);
  EXPECT_NO_THROW(
      build_config(read_ini_text("[study]\nvariants = teel+bs, rteel+bs\n", "t.ini")));
}

}  // namespace
}  // namespace quadmc
