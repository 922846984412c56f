#include "quadmc/study/shard.hpp"

#include <cerrno>
#include <cstdlib>

#include "quadmc/study/parameters.hpp"

namespace quadmc {

Shard make_shard(std::uint64_t k, std::uint64_t n, std::uint64_t n_samples) {
  Shard s;
  s.index = k;
  s.count = n;
  // Exact integer arithmetic: k N / n may exceed 64 bits for huge studies.
  s.begin =
      static_cast<std::uint64_t>((static_cast<unsigned __int128>(k) * n_samples) / n);
  s.end =
      static_cast<std::uint64_t>((static_cast<unsigned __int128>(k + 1) * n_samples) / n);
  return s;
}

Shard parse_shard(const std::string& text, std::uint64_t n_samples) {
  const std::string t = trim(text);
  const auto slash = t.find('/');
  auto num = [&](const std::string& x, std::uint64_t& out) {
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(x.c_str(), &end, 10);
    if (x.empty() || x[0] == '-' || end != x.c_str() + x.size() || errno == ERANGE)
      return false;
    out = v;
    return true;
  };
  std::uint64_t k = 0, n = 0;
  if (slash == std::string::npos || !num(t.substr(0, slash), k) ||
      !num(t.substr(slash + 1), n) || n < 1 || n > 100000 || k >= n) {
    throw ConfigError("--shard '" + t +
                      "' must be k/n with 0 <= k < n <= 100000 (e.g. 0/4)");
  }
  if (n > n_samples) {
    throw ConfigError("--shard '" + t + "': " + std::to_string(n) + " shards for only " +
                      std::to_string(n_samples) + " samples (study.samples)");
  }
  return make_shard(k, n, n_samples);
}

}  // namespace quadmc
