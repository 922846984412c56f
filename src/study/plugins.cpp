#include "quadmc/study/plugins.hpp"

#include <dlfcn.h>
#include <limits.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <mutex>
#include <set>
#include <sstream>

#include "quadmc/plugin.h"
#include "quadmc/sim/variant.hpp"
#include "quadmc/study/config.hpp"
#include "quadmc/study/parameters.hpp"
#include "sha256.hpp"

namespace quadmc {

namespace {

std::recursive_mutex& load_mutex() {
  static std::recursive_mutex m;
  return m;
}

bool valid_name(const char* s, bool variant) {
  if (s == nullptr || *s == '\0') return false;
  for (const char* c = s; *c != '\0'; ++c) {
    const unsigned char u = static_cast<unsigned char>(*c);
    const bool ok = std::islower(u) || std::isdigit(u) || u == '_' ||
                    (variant ? u == '-' : std::isupper(u) != 0);
    if (!ok) return false;
  }
  return std::strlen(s) <= 64;
}

std::string text(const char* s) { return s == nullptr ? std::string() : std::string(s); }

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

const PluginInfo& load_plugin(const std::string& path, const std::string& origin) {
  const std::lock_guard<std::recursive_mutex> lock(load_mutex());
  const std::string where = origin.empty() ? "" : " (" + origin + ")";
  const auto fail = [&](const std::string& what) -> ConfigError {
    return ConfigError("plug-in '" + path + "'" + where + ": " + what);
  };
  // A controller registered from Python (register_plugin_table) by its label.
  for (const PluginInfo* p : registered_plugins())
    if (p->path == path) return *p;
  if (path.rfind("python:", 0) == 0)
    throw fail("a Python controller: register it in this process first "
               "(quadmc.register_cfunc)");
  char resolved[PATH_MAX];
  if (::realpath(path.c_str(), resolved) == nullptr)
    throw fail(std::string("cannot open: ") + std::strerror(errno));
  const std::string abs = resolved;
  struct stat st {};
  if (::stat(abs.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw fail("not a regular file");
  for (const PluginInfo* p : registered_plugins())
    if (p->path == abs) return *p;
  std::string sha;
  try {
    sha = sha256_file(abs);
  } catch (const std::exception& e) {
    throw fail(e.what());
  }
  void* handle = ::dlopen(abs.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) throw fail(std::string("cannot load: ") + text(::dlerror()));
  // The handle stays open for the process's life: the table and its functions live in it.
  void* sym = ::dlsym(handle, QUADMC_PLUGIN_ENTRY);
  if (sym == nullptr)
    throw fail("no symbol '" QUADMC_PLUGIN_ENTRY "' (a quadmc plug-in exports it: "
               "include/quadmc/plugin.h)");
  quadmc_controller_entry_fn entry = nullptr;
  std::memcpy(&entry, &sym, sizeof entry);
  const quadmc_controller* t = entry();
  if (t == nullptr) throw fail(QUADMC_PLUGIN_ENTRY "() returned no table");
  return register_plugin_table(t, abs, sha, "'" + path + "'" + where);
}

const PluginInfo& register_plugin_table(const quadmc_controller* t, const std::string& abs,
                                        const std::string& sha, const std::string& label) {
  const std::lock_guard<std::recursive_mutex> lock(load_mutex());
  const auto fail = [&](const std::string& what) -> ConfigError {
    return ConfigError("plug-in " + label + ": " + what);
  };
  for (const PluginInfo* p : registered_plugins())
    if (p->path == abs) return *p;
  if (t->abi_version != QUADMC_PLUGIN_ABI_VERSION)
    throw fail("ABI version " + std::to_string(t->abi_version) + "; this quadmc loads " +
               std::to_string(QUADMC_PLUGIN_ABI_VERSION));
  if (!valid_name(t->name, true))
    throw fail("invalid controller name '" + text(t->name) +
               "' (1 to 64 of a-z, 0-9, '_', '-')");
  if (t->compute == nullptr) throw fail("the table has no compute function");
  if (t->param_count > 0 && t->params == nullptr)
    throw fail("param_count " + std::to_string(t->param_count) + " but no params");
  if (t->state_size > (std::size_t{1} << 30))
    throw fail("state_size " + std::to_string(t->state_size) + " bytes (at most 1 GiB)");
  const std::string name = t->name;
  for (const PluginInfo* p : registered_plugins())
    if (p->name == name)
      throw fail("controller name '" + name + "' is taken by plug-in " + p->path);
  for (const std::string& v : variant_names(PlantKind::kQuadrotor))
    if (v == name)
      throw fail("controller name '" + name + "' is taken by a built-in variant");
  PluginInfo info;
  info.name = name;
  info.description = text(t->description);
  info.path = abs;
  info.sha256 = sha;
  info.abi_version = t->abi_version;
  info.table = t;
  std::set<std::string> seen;
  for (std::uint32_t i = 0; i < t->param_count; ++i) {
    const quadmc_param& q = t->params[i];
    if (!valid_name(q.name, false))
      throw fail("parameter " + std::to_string(i) + ": invalid name '" + text(q.name) +
                 "' (1 to 64 of A-Z, a-z, 0-9, '_')");
    if (!seen.insert(q.name).second)
      throw fail("parameter '" + text(q.name) + "' declared twice");
    const std::string key = "gains." + name + "." + q.name;
    if (!(std::isfinite(q.min_value) && std::isfinite(q.max_value) &&
          q.min_value <= q.max_value))
      throw fail(key + ": invalid range [" + format_real(q.min_value) + ", " +
                 format_real(q.max_value) + "]");
    if (!(q.default_value >= q.min_value && q.default_value <= q.max_value))
      throw fail(key + ": default " + format_real(q.default_value) +
                 " outside its range [" + format_real(q.min_value) + ", " +
                 format_real(q.max_value) + "]");
    info.params.push_back({q.name, text(q.unit), text(q.doc), q.default_value,
                           q.min_value, q.max_value});
  }
  try {
    const PluginInfo& reg = register_plugin(std::move(info));
    add_plugin_params(reg);
    return reg;
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw fail(e.what());
  }
}

std::string plugins_ini() {
  const std::vector<const PluginInfo*> ps = registered_plugins();
  if (ps.empty()) return "";
  std::vector<std::string> paths, shas, abis;
  for (const PluginInfo* p : ps) {
    paths.push_back(p->path);
    shas.push_back(p->sha256);
    abis.push_back(std::to_string(p->abi_version));
  }
  return "[plugins]\npaths = " + join(paths) + "\nsha256 = " + join(shas) +
         "\nabi = " + join(abis) + "\n";
}

void apply_plugin_entries(const std::vector<ConfigEntry>& entries) {
  for (const ConfigEntry& e : entries) {
    if (e.key == "plugins.paths") {
      for (const std::string& p : split_list(e.value))
        if (!p.empty()) load_plugin(p, e.origin);
    } else if (e.key != "plugins.sha256" && e.key != "plugins.abi" &&
               e.key.rfind("plugins.", 0) == 0) {
      throw ConfigError("unknown config key '" + e.key + "' (" + e.origin +
                        "); [plugins] has paths (sha256 and abi are written by quadmc)");
    }
  }
}

}  // namespace quadmc
