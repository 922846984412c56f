#pragma once
/// @file
/// Loading controller plug-ins (include/quadmc/plugin.h; docs/plugins.md): a shared
/// object's table is checked, its controller registered as a quadrotor variant and its
/// parameters as config keys `gains.<name>.<param>`.

#include <string>
#include <vector>

#include "quadmc/sim/plugin.hpp"

namespace quadmc {

/// Loads the plug-in at `path` (relative: to the current directory) once per process:
/// a second load of the same file returns the first. Throws ConfigError (exit 2) naming
/// the file and the problem: not a readable regular file, not loadable, no
/// `quadmc_controller_entry`, another ABI version, a missing function, an invalid or
/// taken name, an invalid parameter (name, range, default outside its range), or another
/// file of the same name. `origin` says where the path came from (messages).
const PluginInfo& load_plugin(const std::string& path, const std::string& origin = "");

/// Checks and registers a plug-in table that is not a shared object's (a numba cfunc's
/// from Python): `path` labels it in configs (e.g. `python:cfunc:<name>`; the same label
/// again returns the first registration), `sha256` is the hex SHA-256 of what identifies
/// its code; `label` names it in messages (quoted as it should appear). The table must outlive the process. Throws
/// ConfigError as load_plugin.
const PluginInfo& register_plugin_table(const quadmc_controller* table,
                                        const std::string& path, const std::string& sha256,
                                        const std::string& label);

/// The loaded plug-ins as a config section (`[plugins]`: paths, sha256, abi; each a list
/// in load order) for resolved config texts; empty without plug-ins.
std::string plugins_ini();

/// Applies the `plugins.*` entries of a config: `paths` (a comma-separated list) loads
/// each file. `sha256` and `abi` (what plugins_ini() records of the files a result was
/// made with) are accepted and not compared: a resolved config is always written from
/// the files loaded now, and --resume and merge compare those texts (a changed plug-in
/// differs there); diff may compare results of two versions of a plug-in.
struct ConfigEntry;
void apply_plugin_entries(const std::vector<ConfigEntry>& entries);

}  // namespace quadmc
