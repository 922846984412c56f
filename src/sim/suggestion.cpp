#include "quadmc/sim/suggestion.hpp"

#include <algorithm>

namespace quadmc {

namespace {

std::string last_component(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

constexpr std::size_t kMaxSuggestions = 3;

}  // namespace

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string nearest(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t bd = static_cast<std::size_t>(-1);
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(name, c);
    if (d < bd) {
      bd = d;
      best = c;
    }
  }
  if (bd > std::max<std::size_t>(3, name.size() / 3)) return "";
  return best;
}

std::vector<std::string> nearest_all(const std::string& name,
                                     const std::vector<std::string>& candidates) {
  std::size_t bd = static_cast<std::size_t>(-1);
  for (const auto& c : candidates) bd = std::min(bd, edit_distance(name, c));
  std::vector<std::string> out;
  if (bd > std::max<std::size_t>(3, name.size() / 3)) return out;
  for (const auto& c : candidates) {
    if (edit_distance(name, c) == bd && out.size() < kMaxSuggestions) out.push_back(c);
  }
  return out;
}

std::vector<std::string> suggest_keys(const std::string& key,
                                      const std::vector<std::string>& candidates) {
  std::vector<std::string> out;
  // The key without its unit suffix (`wind.w20` -> `wind.w20_m_s`).
  for (const auto& c : candidates) {
    if (c.size() > key.size() + 1 && c.compare(0, key.size(), key) == 0 &&
        c[key.size()] == '_' && std::find(out.begin(), out.end(), c) == out.end()) {
      out.push_back(c);
      if (out.size() == kMaxSuggestions) break;
    }
  }
  if (!out.empty()) return out;
  const std::string last = last_component(key);
  for (const auto& c : candidates) {
    if (c != key && last_component(c) == last &&
        std::find(out.begin(), out.end(), c) == out.end()) {
      out.push_back(c);
      if (out.size() == kMaxSuggestions) break;
    }
  }
  if (!out.empty()) return out;
  if (auto s = nearest_all(key, candidates); !s.empty()) return s;
  // The nearest last components (ties all kept, in candidate order).
  std::size_t bd = static_cast<std::size_t>(-1);
  for (const auto& c : candidates)
    bd = std::min(bd, edit_distance(last, last_component(c)));
  if (last.size() < 3 || bd > std::max<std::size_t>(1, last.size() / 4)) return {};
  for (const auto& c : candidates) {
    if (edit_distance(last, last_component(c)) == bd) {
      out.push_back(c);
      if (out.size() == kMaxSuggestions) break;
    }
  }
  return out;
}

std::string did_you_mean(const std::vector<std::string>& suggestions,
                         const std::string& prefix) {
  if (suggestions.empty()) return "";
  std::string s = "; did you mean ";
  for (std::size_t i = 0; i < suggestions.size(); ++i) {
    if (i > 0) s += i + 1 == suggestions.size() ? " or " : ", ";
    s += "'" + prefix + suggestions[i] + "'";
  }
  return s + "?";
}

}  // namespace quadmc
