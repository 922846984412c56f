#pragma once
/// @file
/// Controller plug-ins in the simulation layer (docs/plugins.md): a loaded plug-in's
/// description and the quadrotor variant that runs it. Loading (the shared object, its
/// checks, its config keys) is the study layer's (quadmc/study/plugins.hpp); this layer
/// keeps the registered plug-ins, their parameter values' place in Scenario and the
/// closed loop under a plug-in's controller (scalar engine only: one call through the
/// table per control period).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

// The C ABI's table (include/quadmc/plugin.h), declared only: Scenario includes this
// header, and a change of the ABI header should not rebuild every unit.
struct quadmc_controller;

namespace quadmc {

struct Scenario;

/// One declared parameter of a plug-in (from its quadmc_param).
struct PluginParam {
  std::string name, unit, doc;
  double default_value{0.0}, min_value{0.0}, max_value{0.0};
};

/// A loaded plug-in.
struct PluginInfo {
  std::string name;         ///< its variant's name
  std::string description;  ///< one line
  std::string path;         ///< absolute path of the shared object
  std::string sha256;       ///< hex SHA-256 of the shared object's bytes
  std::uint32_t abi_version{0};
  const quadmc_controller* table{nullptr};  ///< lives as long as the process
  std::vector<PluginParam> params;
  /// Index of params[0] in Scenario::plugin_params (the plug-ins' values follow one
  /// another in load order).
  std::size_t param_offset{0};
};

/// Registers a checked plug-in: its parameters get their place (defaults) in every
/// Scenario made from now on, and its controller a quadrotor variant of its name (a
/// name already taken: std::invalid_argument). Returns the registered description, valid
/// for the process's life. Call before simulations run concurrently.
const PluginInfo& register_plugin(PluginInfo info);

/// The registered plug-ins in load order (stable pointers).
std::vector<const PluginInfo*> registered_plugins();

/// The registered plug-ins' parameter defaults, in Scenario::plugin_params order.
std::vector<double> plugin_param_defaults();

/// Value i of sc.plugin_params (its default if sc was made before the plug-in loaded).
double plugin_param(const Scenario& sc, std::size_t i);

/// Throws std::invalid_argument naming `gains.<plug-in>.<param>` when a value of sc lies
/// outside its declared range or is not finite.
void validate_plugin_params(const Scenario& sc);

}  // namespace quadmc
