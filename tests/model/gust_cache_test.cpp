// The shared gust series (model/gust_cache.hpp): the cache hands out wind_gusts' series
// bit for bit, one series for every caller with the same arguments (also when they ask
// at the same time), another for any argument that changes the series, and nothing
// without turbulence.

#include "quadmc/model/gust_cache.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

namespace quadmc {
namespace {

WindParams turbulent() {
  WindParams w;
  w.mean_m_s = {5.0, 0.0, 0.0};
  w.w20_m_s = 8.0;
  w.drag_kg_s = {0.25, 0.25, 0.1};
  return w;
}

TEST(GustCache, IsWindGustsBitForBitAndSharedBetweenEqualCalls) {
  const WindParams w = turbulent();
  const GustCacheCounts c0 = gust_cache_counts();
  const GustSeries a = shared_wind_gusts(w, 0.001, 5000, 0x1234);
  const GustSeries b = shared_wind_gusts(w, 0.001, 5000, 0x1234);
  const GustCacheCounts c1 = gust_cache_counts();
  EXPECT_EQ(a.get(), b.get());  // one series, handed out twice
  EXPECT_EQ(c1.generated - c0.generated, 1u);
  EXPECT_EQ(c1.shared - c0.shared, 1u);
  const std::vector<Eigen::Vector3d> direct = wind_gusts(w, 0.001, 5000, 0x1234);
  ASSERT_EQ(a->size(), direct.size());
  for (std::size_t k = 0; k < direct.size(); ++k)
    for (int i = 0; i < 3; ++i) ASSERT_EQ((*a)[k][i], direct[k][i]) << k;
}

TEST(GustCache, EveryArgumentOfTheSeriesIsPartOfItsKey) {
  const WindParams w = turbulent();
  const GustSeries base = shared_wind_gusts(w, 0.001, 3000, 77);
  WindParams stronger = w, higher = w, turned = w;
  stronger.w20_m_s = 8.5;
  higher.altitude_m = 12.0;
  turned.mean_m_s = {0.0, 5.0, 0.0};
  // A longer series: its own, with the same first values.
  const GustSeries longer = shared_wind_gusts(w, 0.001, 3001, 77);
  EXPECT_NE(longer.get(), base.get());
  EXPECT_EQ(longer->size(), 3001u);
  EXPECT_EQ((*longer)[5], (*base)[5]);
  for (const GustSeries& other :
       {shared_wind_gusts(w, 0.001, 3000, 78), shared_wind_gusts(w, 0.002, 3000, 77),
        shared_wind_gusts(stronger, 0.001, 3000, 77),
        shared_wind_gusts(higher, 0.001, 3000, 77),
        shared_wind_gusts(turned, 0.001, 3000, 77)}) {
    EXPECT_NE(other.get(), base.get());
    EXPECT_NE((*other)[5], (*base)[5]);
  }
}

TEST(GustCache, CallersAtTheSameTimeGetOneSeriesGeneratedOnce) {
  const WindParams w = turbulent();
  const GustCacheCounts c0 = gust_cache_counts();
  std::vector<GustSeries> got(4);
  std::vector<std::thread> ts;
  for (int t = 0; t < 4; ++t)
    ts.emplace_back([&, t] { got[t] = shared_wind_gusts(w, 0.001, 200000, 0xfeed); });
  for (auto& t : ts) t.join();
  const GustCacheCounts c1 = gust_cache_counts();
  EXPECT_EQ(c1.generated - c0.generated, 1u);
  EXPECT_EQ(c1.shared - c0.shared, 3u);
  for (const GustSeries& g : got) EXPECT_EQ(g.get(), got[0].get());
}

TEST(GustCache, NoTurbulenceNoSeries) {
  WindParams calm = turbulent();
  calm.w20_m_s = 0.0;
  const GustSeries g = shared_wind_gusts(calm, 0.001, 1000, 1);
  ASSERT_NE(g, nullptr);
  EXPECT_TRUE(g->empty());
}

}  // namespace
}  // namespace quadmc
