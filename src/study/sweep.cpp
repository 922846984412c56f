#include "quadmc/study/sweep.hpp"

#include <cctype>
#include <cstdio>
#include <cmath>
#include <set>

namespace quadmc {

namespace {

// Parses "name(a, b, n)"; returns false if text is not of that form.
bool parse_call(const std::string& key, const std::string& text, const std::string& name,
                double& a, double& b, long& n) {
  const std::string t = trim(text);
  if (t.rfind(name + "(", 0) != 0) return false;
  if (t.back() != ')') {
    throw ConfigError("config key '" + key + "': '" + t +
                      "' lacks a closing parenthesis");
  }
  const auto args = split_list(t.substr(name.size() + 1, t.size() - name.size() - 2));
  if (args.size() != 3) {
    throw ConfigError("config key '" + key + "': '" + t + "' needs 3 arguments (" + name +
                      "(a, b, n))");
  }
  a = parse_real(key, args[0]);
  b = parse_real(key, args[1]);
  const double nd = parse_real(key, args[2]);
  if (nd != std::floor(nd) || nd < 2 || nd > 100000) {
    throw ConfigError("config key '" + key + "': '" + t +
                      "': n must be an integer in [2, 100000]");
  }
  n = static_cast<long>(nd);
  return true;
}

}  // namespace

std::vector<double> parse_sweep_values(const std::string& key, const std::string& text) {
  const std::string t = trim(text);
  if (t.empty()) throw ConfigError("config key '" + key + "': empty value list");
  double a = 0, b = 0;
  long n = 0;
  std::vector<double> v;
  if (parse_call(key, t, "linspace", a, b, n)) {
    for (long k = 0; k < n; ++k) v.push_back(k == n - 1 ? b : a + (b - a) * k / (n - 1));
    return v;
  }
  if (parse_call(key, t, "logspace", a, b, n)) {
    if (!(a > 0 && b > 0)) {
      throw ConfigError(
          "config key '" + key + "': '" + t +
          "': logspace endpoints must be > 0 (they are values, not exponents)");
    }
    const double la = std::log(a), lb = std::log(b);
    for (long k = 0; k < n; ++k) {
      v.push_back(k == 0 ? a : (k == n - 1 ? b : std::exp(la + (lb - la) * k / (n - 1))));
    }
    return v;
  }
  // A call other than linspace/logspace: most likely a distribution put under [sweep].
  if (const auto open = t.find('('); open != std::string::npos && open > 0 &&
                                     std::isalpha(static_cast<unsigned char>(t[0]))) {
    const std::string name = trim(t.substr(0, open));
    throw ConfigError(
        "config key '" + key + "': '" + t +
        "' is not a sweep value: a [sweep] key takes a list of numbers "
        "'a, b, c', linspace(a, b, n) or logspace(a, b, n)" +
        (name == "linspace" || name == "logspace"
             ? std::string()
             : "; to draw '" + name + "(...)' per sample, put it in [sample]"));
  }
  for (const auto& item : split_list(t)) {
    if (item.empty()) {
      throw ConfigError("config key '" + key + "': '" + t + "' has an empty entry");
    }
    v.push_back(parse_real(key, item));
  }
  return v;
}

SweepPlan make_sweep(const Config& cfg) {
  SweepPlan sp;
  sp.mode = cfg.sweep_mode;
  std::set<std::string> seen;
  for (const SweepEntry& e : cfg.sweep) {
    const std::string key = "sweep." + e.param.name();
    SweepAxis ax{e.param, e.param.name(), parse_sweep_values(key, e.values)};
    if (!seen.insert(ax.name).second) {
      throw ConfigError("config key '" + key + "' is swept twice");
    }
    // A whole list key and one of its elements would fight over the same value.
    for (const auto& other : sp.axes) {
      if (params_overlap(*other.param.def, other.param.element, *e.param.def,
                         e.param.element)) {
        throw ConfigError("config key '" + key + "' overlaps 'sweep." + other.name + "'");
      }
    }
    sp.axes.push_back(std::move(ax));
  }
  if (sp.axes.empty()) return sp;
  if (sp.mode == "zip") {
    const std::size_t n = sp.axes.front().values.size();
    for (const auto& ax : sp.axes) {
      if (ax.values.size() != n) {
        throw ConfigError("sweep.mode = zip needs equally long lists: 'sweep." +
                          sp.axes.front().name + "' has " + std::to_string(n) +
                          " values, 'sweep." + ax.name + "' has " +
                          std::to_string(ax.values.size()));
      }
    }
    for (std::size_t p = 0; p < n; ++p) {
      std::vector<double> pt;
      for (const auto& ax : sp.axes) pt.push_back(ax.values[p]);
      sp.points.push_back(pt);
    }
  } else {
    double total = 1;
    for (const auto& ax : sp.axes) total *= static_cast<double>(ax.values.size());
    if (total > 100000) {
      char n[32];  // a double: the product of the axes' lengths can exceed any integer
      std::snprintf(n, sizeof n, total < 1e15 ? "%.0f" : "%.3g", total);
      throw ConfigError(std::string("the [sweep] grid has ") + n +
                        " points (more than 100000)");
    }
    std::vector<std::size_t> idx(sp.axes.size(), 0);
    while (true) {
      std::vector<double> pt;
      for (std::size_t a = 0; a < sp.axes.size(); ++a)
        pt.push_back(sp.axes[a].values[idx[a]]);
      sp.points.push_back(pt);
      // Odometer: the last axis varies fastest.
      std::size_t a = sp.axes.size();
      while (a > 0) {
        --a;
        if (++idx[a] < sp.axes[a].values.size()) break;
        idx[a] = 0;
        if (a == 0) return sp;
      }
    }
  }
  return sp;
}

}  // namespace quadmc
