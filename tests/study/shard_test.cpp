#include "quadmc/study/shard.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "quadmc/study/parameters.hpp"

namespace quadmc {
namespace {

TEST(Shard, EverySampleInExactlyOneShard) {
  for (std::uint64_t N : {1u, 7u, 12u, 100u, 1001u}) {
    for (std::uint64_t n = 1; n <= 7; ++n) {
      if (n > N) continue;
      std::vector<int> owner(N, 0);
      std::uint64_t prev_end = 0;
      for (std::uint64_t k = 0; k < n; ++k) {
        const Shard s = make_shard(k, n, N);
        EXPECT_EQ(s.begin, prev_end) << N << " " << n << " " << k;  // contiguous
        EXPECT_LE(s.end - s.begin, N / n + 1);                      // balanced
        EXPECT_GE(s.end - s.begin, N / n);
        for (std::uint64_t i = s.begin; i < s.end; ++i) ++owner[i];
        prev_end = s.end;
      }
      EXPECT_EQ(prev_end, N);
      for (std::uint64_t i = 0; i < N; ++i) EXPECT_EQ(owner[i], 1) << "sample " << i;
    }
  }
}

TEST(Shard, ParsesAndRefuses) {
  const Shard s = parse_shard("2/4", 100);
  EXPECT_EQ(s.begin, 50u);
  EXPECT_EQ(s.end, 75u);
  EXPECT_EQ(s.label(), "2/4");
  for (const char* bad : {"4/4", "-1/4", "1/0", "1", "a/b", "1/4/2", "", "5/200000"})
    EXPECT_THROW(parse_shard(bad, 100), ConfigError) << bad;
  EXPECT_THROW(parse_shard("0/20", 10), ConfigError);  // more shards than samples
}

}  // namespace
}  // namespace quadmc
