#pragma once
/// @file
/// Registry of every scenario configuration key (contract: docs/design.md, "Study
/// configuration"). One table drives INI parsing, `--set` overrides, sampling
/// (`[sample]`), sweeps, the resolved config text stored in result files, and `quadmc
/// list`.
///
/// A key is `section.name` (e.g. `vehicle.mass`, `gains.translational.M`). List keys hold
/// three values (a scalar fills every entry); an element is addressed by a suffix:
/// `_x`, `_y`, `_z` for axes, `_1`, `_2`, `_3` for levels and channels.

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadmc/sim/scenario.hpp"
#include "quadmc/sim/suggestion.hpp"

namespace quadmc {

/// Invalid user configuration (exit code 2). The message names the key and the value.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Value type of a key.
enum class ParamKind {
  kReal,    ///< one real number
  kVector,  ///< three real numbers
  kInt,     ///< one integer
  kBool,    ///< true/false
  kChoice,  ///< one of `choices`
  kOmega,   ///< `zero`, `reference` or three numbers (initial.omega)
};

/// Definition of one key.
struct ParamDef {
  std::string section;  ///< e.g. "gains.translational"
  std::string name;     ///< e.g. "M"
  ParamKind kind{ParamKind::kReal};
  char suffix{'x'};  ///< element suffix family of vectors: 'x' (x,y,z) or '1' (1,2,3)
  bool pad{false};   ///< vector accepting 2 values (the rest 0), e.g. initial.x
  std::string unit;  ///< unit (documentation)
  std::string doc;   ///< one-line description
  std::vector<std::string> choices;  ///< kChoice
  /// Numeric element i (0 for scalars) of the scenario; null for non-numeric kinds.
  std::function<double*(Scenario&, int)> element;
  /// Text setter/getter for kInt, kBool, kChoice, kOmega.
  std::function<void(Scenario&, const std::string&)> set_text;
  std::function<std::string(const Scenario&)> get_text;
  /// When set and false, the key is omitted from the resolved config text.
  std::function<bool(const Scenario&)> print_if;

  std::string key() const { return section + "." + name; }
  int width() const { return kind == ParamKind::kVector ? 3 : 1; }
  bool numeric() const { return kind == ParamKind::kReal || kind == ParamKind::kVector; }
};

/// All scenario keys in application order (vehicle.preset first), the loaded plug-ins'
/// `gains.<plug-in>.<param>` last.
const std::vector<ParamDef>& scenario_params();

/// Adds a registered plug-in's parameters as keys `gains.<plug-in>.<param>` (real
/// numbers; quadmc/study/plugins.hpp calls it). Call before configs are read
/// concurrently; ParamRefs already made stay valid.
void add_plugin_params(const PluginInfo& plugin);

/// The default value of a key as `quadmc list` prints it ("1, 2, 3" for a vector).
std::string default_text(const ParamDef& d);

/// A resolved reference to a key or one element of it.
struct ParamRef {
  const ParamDef* def{nullptr};
  int element{-1};  ///< -1: the whole key; 0..2: one element of a vector
  /// Canonical spelling (`key` or `key_<suffix>`).
  std::string name() const;
};

/// Resolves `section.name[_suffix]`; std::nullopt if no such key.
std::optional<ParamRef> find_param(const std::string& key);

/// Whether two keys (or elements; -1 = whole key) write a common value. Besides a key and
/// its own elements, the shared translational gains M, L, K overlap their per-axis
/// overrides M_x ... K_z level by level.
bool params_overlap(const ParamDef& a, int element_a, const ParamDef& b, int element_b);

/// Every valid spelling (keys and element keys), for suggestions and `quadmc list`.
std::vector<std::string> all_param_spellings();

/// Sets a key from config text; throws ConfigError naming key and value.
void set_param(Scenario& sc, const ParamRef& ref, const std::string& value);

/// Numeric value of one element (element 0 for scalars). Precondition: def->numeric().
double get_param(const Scenario& sc, const ParamRef& ref, int element);
/// Sets one numeric element.
void set_param_value(Scenario& sc, const ParamRef& ref, int element, double v);

/// The resolved scenario as INI text (every key, round-trips through the parser).
std::string scenario_to_ini(const Scenario& sc);

/// Formats a double so that it parses back to the same value (%.17g, trimmed).
std::string format_real(double v);
/// Parses a real number, the whole string; throws ConfigError naming `key`.
double parse_real(const std::string& key, const std::string& text);
/// Splits a comma-separated list at the commas outside parentheses and trims each item.
std::vector<std::string> split_list(const std::string& text);
/// Trims ASCII whitespace.
std::string trim(const std::string& s);

}  // namespace quadmc
