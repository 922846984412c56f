#include "quadmc/study/config.hpp"

#include "quadmc/study/plugins.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <map>
#include <sstream>

#include "quadmc/study/sampler.hpp"

namespace quadmc {

const std::vector<SettingKey>& setting_keys() {
  static const std::vector<SettingKey> k = [] {
    const StudySettings d;
    std::string samplers;
    for (const auto& n : sampler_names()) samplers += (samplers.empty() ? "" : "|") + n;
    return std::vector<SettingKey>{
        {"study.name", d.name,
         "study name; default output results/<name>.h5 [letters, digits, - _ .]"},
        {"study.samples", std::to_string(d.samples), "number of sampled cases N"},
        {"study.seed", std::to_string(d.seed), "master seed (non-negative integer)"},
        {"study.sampler", d.sampler, "sampler of the [sample] keys [" + samplers + "]"},
        {"study.replicates", std::to_string(d.replicates),
         "saltelli only: independently shifted Sobol replicates R of the design "
         "(study.samples = R N (k + 2); quadmc sensitivity sets it)"},
        {"study.variants", "(required)", "comma-separated variants run on every sample"},
        {"study.reference", "(first variant)", "baseline of the paired comparisons"},
        {"study.traces", std::to_string(d.traces),
         "samples whose full time series are stored (at most study.samples)"},
        {"sweep.mode", "grid",
         "grid: every combination of the [sweep] lists; zip: the lists in step"},
    };
  }();
  return k;
}

const std::vector<std::string>& study_keys() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> names;
    for (const auto& s : setting_keys())
      if (s.key.rfind("study.", 0) == 0) names.push_back(s.key);
    return names;
  }();
  return k;
}

namespace {

long parse_count(const ConfigEntry& e, long lo, long hi) {
  const std::string t = trim(e.value);
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE || v < lo || v > hi) {
    std::ostringstream os;
    os << "config key '" << e.key << "' = '" << t << "' must be an integer in [" << lo
       << ", " << hi << "] (" << e.origin << ")";
    throw ConfigError(os.str());
  }
  return v;
}

void apply_study(StudySettings& st, bool& has_variants, const ConfigEntry& e) {
  const std::string k = e.key.substr(6);
  if (k == "name") {
    const std::string t = trim(e.value);
    const bool ok = !t.empty() && std::all_of(t.begin(), t.end(), [](unsigned char c) {
      return std::isalnum(c) || c == '-' || c == '_' || c == '.';
    });
    if (!ok) {
      throw ConfigError(
          "config key 'study.name' = '" + t +
          "' must be non-empty and use only letters, digits, '-', '_', '.'");
    }
    st.name = t;
  } else if (k == "samples") {
    st.samples = parse_count(e, 1, 100000000);
  } else if (k == "seed") {
    const std::string t = trim(e.value);
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(t.c_str(), &end, 10);
    if (t.empty() || t[0] == '-' || end != t.c_str() + t.size() || errno == ERANGE) {
      throw ConfigError("config key 'study.seed' = '" + t +
                        "' must be a non-negative integer");
    }
    st.seed = v;
  } else if (k == "sampler") {
    st.sampler = sampler_name(parse_sampler(e.value));
  } else if (k == "variants") {
    st.variants.clear();
    has_variants = false;
    if (trim(e.value).empty()) return;
    for (const auto& v : split_list(e.value)) {
      if (v.empty()) {
        throw ConfigError("config key 'study.variants' = '" + trim(e.value) +
                          "': empty entry in the list");
      }
      // Names are identifiers: anything else is a typo (and would not print back as
      // the same list; found by tests/fuzz/fuzz_config).
      const bool name_ok = std::all_of(v.begin(), v.end(), [](unsigned char c) {
        return std::isalnum(c) || c == '+' || c == '_' || c == '-' || c == '.';
      });
      if (!name_ok) {
        throw ConfigError("config key 'study.variants': '" + v +
                          "' is not a variant name (letters, digits, + _ - .)");
      }
      if (std::find(st.variants.begin(), st.variants.end(), v) != st.variants.end()) {
        throw ConfigError("config key 'study.variants': variant '" + v +
                          "' listed twice");
      }
      st.variants.push_back(v);
    }
    has_variants = true;
  } else if (k == "reference") {
    st.reference = trim(e.value);
  } else if (k == "traces") {
    st.traces = parse_count(e, 0, 1000);
  } else if (k == "replicates") {
    st.replicates = parse_count(e, 1, 1000);
  }
}

std::vector<std::string> config_key_candidates() {
  std::vector<std::string> cands = all_param_spellings();
  cands.insert(cands.end(), study_keys().begin(), study_keys().end());
  cands.emplace_back("sweep.mode");
  return cands;
}

std::string unknown_key_message(const std::string& key, const std::string& origin) {
  const std::vector<std::string> cands = config_key_candidates();
  std::string msg = "unknown config key '" + key + "'";
  if (!origin.empty()) msg += " (" + origin + ")";
  return msg + did_you_mean(suggest_keys(key, cands));
}

ParamRef resolve_numeric(const std::string& section, const ConfigEntry& e) {
  const std::string pkey = e.key.substr(section.size() + 1);
  const auto ref = find_param(pkey);
  if (!ref) {
    std::string msg = "config key '" + e.key + "': '" + pkey + "' is not a parameter";
    std::vector<std::string> cands = all_param_spellings();
    if (section == "sample") cands.emplace_back("design");
    msg += did_you_mean(suggest_keys(pkey, cands), section + ".");
    throw ConfigError(msg + " (" + e.origin + ")");
  }
  const bool numeric = ref->def->numeric() || (ref->def->kind == ParamKind::kOmega);
  if (!numeric) {
    throw ConfigError("config key '" + e.key + "': '" + pkey +
                      "' is not numeric and cannot be " +
                      (section == "sample" ? "sampled" : "swept"));
  }
  return *ref;
}

}  // namespace

std::string first_differing_line(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    const std::size_t ea = a.find('\n', i), eb = b.find('\n', j);
    const std::string la =
        a.substr(i, ea == std::string::npos ? std::string::npos : ea - i);
    const std::string lb =
        b.substr(j, eb == std::string::npos ? std::string::npos : eb - j);
    if (la != lb) return "'" + la + "' vs '" + lb + "'";
    i = ea == std::string::npos ? a.size() : ea + 1;
    j = eb == std::string::npos ? b.size() : eb + 1;
  }
  return "(identical)";
}

ConfigEntry parse_set_argument(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set '" + arg + "': expected section.key=value");
  }
  ConfigEntry e{trim(arg.substr(0, eq)), trim(arg.substr(eq + 1)), "--set"};
  if (e.key.find('.') == std::string::npos) {
    // A bare key (`w20_m_s=8`): name the section.key(s) it is the last part of.
    throw ConfigError("--set '" + arg + "': key '" + e.key + "' must be section.key" +
                      did_you_mean(suggest_keys(e.key, config_key_candidates())));
  }
  return e;
}

Config build_config(const std::vector<ConfigEntry>& entries) {
  // Plug-ins first: they add variants and the keys gains.<plug-in>.<param>.
  apply_plugin_entries(entries);
  Config cfg;
  // Last entry of a key wins (a --set overrides the file).
  std::map<std::string, const ConfigEntry*> last;
  std::vector<std::string> order;
  for (const auto& e : entries) {
    if (!last.count(e.key)) order.push_back(e.key);
    last[e.key] = &e;
  }
  struct Pending {
    std::size_t def_index;
    int element;
    const ConfigEntry* entry;
    ParamRef ref;
  };
  std::vector<Pending> scenario_entries;
  const auto& defs = scenario_params();
  for (const auto& key : order) {
    const ConfigEntry& e = *last[key];
    if (key.rfind("study.", 0) == 0) {
      if (std::find(study_keys().begin(), study_keys().end(), key) ==
          study_keys().end()) {
        throw ConfigError(unknown_key_message(key, e.origin));
      }
      apply_study(cfg.study, cfg.has_variants, e);
      if (key == "study.samples") cfg.samples_given = true;
      continue;
    }
    if (key == "sample.design") {
      // A relative path from an INI file was resolved against its directory by
      // read_ini_file(); here the rest (--set, INI text) against the current directory.
      const std::string v = trim(e.value);
      cfg.design = {v.empty() ? std::string() : resolve_design_path(v, ""), e.origin};
      cfg.design.validate();
      continue;
    }
    if (key.rfind("sample.", 0) == 0) {
      cfg.samples.push_back({resolve_numeric("sample", e), trim(e.value), e.origin});
      continue;
    }
    if (key == "sweep.mode") {
      const std::string m = trim(e.value);
      if (m != "grid" && m != "zip") {
        throw ConfigError("config key 'sweep.mode': unknown mode '" + m +
                          "' (valid: grid, zip)");
      }
      cfg.sweep_mode = m;
      continue;
    }
    if (key.rfind("sweep.", 0) == 0) {
      cfg.sweep.push_back({resolve_numeric("sweep", e), trim(e.value), e.origin});
      continue;
    }
    if (key.rfind("plugins.", 0) == 0) continue;  // apply_plugin_entries()
    if (key.rfind("criteria.", 0) == 0) {
      cfg.criteria.push_back({key.substr(9), trim(e.value), e.origin});
      continue;
    }
    const auto ref = find_param(key);
    if (!ref) throw ConfigError(unknown_key_message(key, e.origin));
    const std::size_t idx = static_cast<std::size_t>(ref->def - defs.data());
    scenario_entries.push_back({idx, ref->element, &e, *ref});
  }
  // Registry order: presets before explicit values, whole keys before their elements.
  std::stable_sort(scenario_entries.begin(), scenario_entries.end(),
                   [](const Pending& a, const Pending& b) {
                     const bool pa = a.ref.def->key() == "vehicle.preset";
                     const bool pb = b.ref.def->key() == "vehicle.preset";
                     if (pa != pb) return pa;
                     return a.def_index != b.def_index ? a.def_index < b.def_index
                                                       : a.element < b.element;
                   });
  for (const auto& p : scenario_entries) {
    cfg.explicit_params.emplace_back(p.ref, p.entry->origin);
    try {
      set_param(cfg.scenario, p.ref, p.entry->value);
    } catch (const ConfigError& err) {
      throw ConfigError(std::string(err.what()) + " (" + p.entry->origin + ")");
    }
  }
  try {
    cfg.scenario.validate();
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& err) {
    throw ConfigError(err.what());
  }
  return cfg;
}

void add_requirement(Config& cfg, const std::string& arg) {
  const auto colon = arg.find(':');
  const std::string variant =
      colon == std::string::npos ? "" : trim(arg.substr(0, colon));
  const std::string exprs = colon == std::string::npos ? "" : trim(arg.substr(colon + 1));
  if (variant.empty() || exprs.empty()) {
    throw ConfigError("--require '" + arg +
                      "': expected 'VARIANT: EXPR' (VARIANT a study variant or *), e.g. "
                      "'*: failure_rate <= 0.05'");
  }
  cfg.criteria.push_back({variant, exprs, "--require"});
}

std::string without_section(const std::string& ini, const std::string& section) {
  std::istringstream in(ini);
  std::string out, line;
  bool skip = false;
  while (std::getline(in, line)) {
    const std::string t = trim(line);
    if (t.size() > 2 && t.front() == '[' && t.back() == ']') {
      skip = trim(t.substr(1, t.size() - 2)) == section;
      if (skip && !out.empty() && out.back() == '\n' && out.size() >= 2 &&
          out[out.size() - 2] == '\n')
        out.pop_back();  // the blank line before the section
    }
    if (!skip) out += line + "\n";
  }
  return out;
}

std::string Config::resolved_ini(bool with_criteria) const {
  std::ostringstream os;
  os << "[study]\nname = " << study.name << "\nsamples = " << study.samples
     << "\nseed = " << study.seed << "\nsampler = " << study.sampler;
  // Written only when it is not the default, so the resolved config (and every digest
  // of it) of a study without replicates is what it was before the key existed.
  if (study.replicates != 1) os << "\nreplicates = " << study.replicates;
  os << "\nvariants = ";
  for (std::size_t i = 0; i < study.variants.size(); ++i)
    os << (i ? ", " : "") << study.variants[i];
  os << "\nreference = " << study.reference << "\ntraces = " << study.traces << "\n\n";
  if (const std::string p = plugins_ini(); !p.empty()) os << p << "\n";
  os << scenario_to_ini(scenario);
  if (!samples.empty() || design.active()) {
    os << "\n[sample]\n";
    if (design.active()) os << "design = " << design.path << "\n";
    for (const auto& s : samples) os << s.param.name() << " = " << s.distribution << "\n";
  }
  if (!sweep.empty()) {
    os << "\n[sweep]\nmode = " << sweep_mode << "\n";
    for (const auto& s : sweep) os << s.param.name() << " = " << s.values << "\n";
  }
  if (with_criteria && !criteria.empty()) {
    // One line per variant (an INI key appears once): its expressions in order.
    std::vector<std::string> names;
    std::map<std::string, std::string> exprs;
    for (const auto& c : criteria) {
      if (!exprs.count(c.variant)) names.push_back(c.variant);
      std::string& e = exprs[c.variant];
      if (c.exprs.empty()) continue;
      e += (e.empty() ? "" : ", ") + c.exprs;
    }
    os << "\n[criteria]\n";
    for (const auto& n : names) os << n << " = " << exprs[n] << "\n";
  }
  return os.str();
}

}  // namespace quadmc
