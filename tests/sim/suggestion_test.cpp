// Did-you-mean suggestions: edit distance, last-component matches, formatting.
#include "quadmc/sim/suggestion.hpp"

#include <gtest/gtest.h>

namespace quadmc {
namespace {

TEST(Suggestion, EditDistanceCountsInsertionsDeletionsSubstitutions) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("mass", "mas"), 1u);
  EXPECT_EQ(edit_distance("flaw", "lawn"), 2u);
  EXPECT_EQ(edit_distance("ab", "ba"), 2u);  // no transpositions
}

TEST(Suggestion, NearestRespectsTheClosenessLimit) {
  const std::vector<std::string> c{"random", "lhs", "sobol"};
  EXPECT_EQ(nearest("sobel", c), "sobol");
  EXPECT_EQ(nearest("quasi", c), "");  // 4 > max(3, 5 / 3) edits from the closest
  EXPECT_EQ(nearest_all("lsh", c), std::vector<std::string>{"lhs"});
  EXPECT_EQ(nearest_all("rteel+asbs3", {"rteel+asbs1", "teel+asbs3x", "rteel+asbs2"}),
            (std::vector<std::string>{"rteel+asbs1", "rteel+asbs2"}));
}

TEST(Suggestion, SameLastComponentBeatsTheNearestWholeKey) {
  const std::vector<std::string> keys{"scenario.plant", "scenario.duration_s",
                                      "vehicle.mass", "nominal.mass", "vehicle.arm"};
  EXPECT_EQ(suggest_keys("scenario.mass", keys),
            (std::vector<std::string>{"vehicle.mass", "nominal.mass"}));
  EXPECT_EQ(suggest_keys("mass", keys),
            (std::vector<std::string>{"vehicle.mass", "nominal.mass"}));
  EXPECT_EQ(suggest_keys("vehicle.duration_s", keys),
            std::vector<std::string>{"scenario.duration_s"});
  EXPECT_EQ(suggest_keys("vehicle.mas", keys), std::vector<std::string>{"vehicle.mass"});
  // Last resort: the nearest last component in another section.
  EXPECT_EQ(suggest_keys("output.duraton_s", keys),
            std::vector<std::string>{"scenario.duration_s"});
  EXPECT_TRUE(suggest_keys("study.zzzzzz", keys).empty());
}

TEST(Suggestion, DidYouMeanFormatsZeroOneTwoAndThree) {
  EXPECT_EQ(did_you_mean({}), "");
  EXPECT_EQ(did_you_mean({"a"}), "; did you mean 'a'?");
  EXPECT_EQ(did_you_mean({"a", "b"}, "s."), "; did you mean 's.a' or 's.b'?");
  EXPECT_EQ(did_you_mean({"a", "b", "c"}), "; did you mean 'a', 'b' or 'c'?");
}

}  // namespace
}  // namespace quadmc
