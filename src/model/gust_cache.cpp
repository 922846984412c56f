#include "quadmc/model/gust_cache.hpp"

#include <array>
#include <bit>
#include <deque>
#include <exception>
#include <future>
#include <mutex>
#include <optional>

namespace quadmc {
namespace {

/// Everything wind_gusts reads, as bits (NaN-safe, -0 distinct from 0).
using Key = std::array<std::uint64_t, 14>;

Key key_of(const WindParams& w, double h, std::size_t n, std::uint64_t seed) {
  const auto b = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  return {seed,           static_cast<std::uint64_t>(n),
          b(h),           b(w.mean_m_s[0]),
          b(w.mean_m_s[1]), b(w.mean_m_s[2]),
          b(w.w20_m_s),   b(w.altitude_m),
          b(w.sigma_m_s[0]), b(w.sigma_m_s[1]),
          b(w.sigma_m_s[2]), b(w.length_m[0]),
          b(w.length_m[1]), b(w.length_m[2])};
}

struct Entry {
  Key key;
  std::shared_future<GustSeries> series;
  std::size_t bytes;
};

constexpr std::size_t kBudgetBytes = std::size_t{256} << 20;

struct Cache {
  std::mutex mu;
  std::deque<Entry> entries;  // oldest first
  std::size_t bytes{0};
  GustCacheCounts counts;
};

Cache& cache() {
  static Cache c;
  return c;
}

}  // namespace

GustSeries shared_wind_gusts(const WindParams& wind, double h, std::size_t n,
                             std::uint64_t seed) {
  // Without turbulence: a static empty series, not owned (no allocation, ever).
  static const std::vector<Eigen::Vector3d> kNone;
  if (!wind.turbulence()) return GustSeries(std::shared_ptr<void>(), &kNone);
  const Key key = key_of(wind, h, n, seed);
  const std::size_t bytes = n * sizeof(Eigen::Vector3d);
  Cache& c = cache();
  std::optional<std::promise<GustSeries>> mine;  // when this call generates
  std::shared_future<GustSeries> found;
  bool owner = false;
  {
    const std::lock_guard<std::mutex> lock(c.mu);
    for (const Entry& e : c.entries)
      if (e.key == key) {
        found = e.series;
        break;
      }
    if (found.valid()) {
      ++c.counts.shared;
    } else {
      ++c.counts.generated;
      owner = true;
      mine.emplace();
      if (bytes <= kBudgetBytes) {
        // Holders of a dropped entry keep their series; only the cache lets go.
        while (!c.entries.empty() && c.bytes + bytes > kBudgetBytes) {
          c.bytes -= c.entries.front().bytes;
          c.entries.pop_front();
        }
        c.entries.push_back({key, mine->get_future().share(), bytes});
        c.bytes += bytes;
      }
    }
  }
  if (!owner) return found.get();  // waits while the owner generates; its exception
  try {
    GustSeries s =
        std::make_shared<const std::vector<Eigen::Vector3d>>(wind_gusts(wind, h, n, seed));
    mine->set_value(s);
    return s;
  } catch (...) {
    mine->set_exception(std::current_exception());
    const std::lock_guard<std::mutex> lock(c.mu);  // not kept: the next caller retries
    for (auto it = c.entries.begin(); it != c.entries.end(); ++it)
      if (it->key == key) {
        c.bytes -= it->bytes;
        c.entries.erase(it);
        break;
      }
    throw;
  }
}

GustCacheCounts gust_cache_counts() {
  Cache& c = cache();
  const std::lock_guard<std::mutex> lock(c.mu);
  return c.counts;
}

}  // namespace quadmc
