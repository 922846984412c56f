#pragma once
/// @file
/// Builds a validated configuration (scenario + study settings + sampled parameters) from
/// key/value entries read from an INI file and `--set` overrides.

#include <cstdint>
#include <string>
#include <vector>

#include "quadmc/sim/scenario.hpp"
#include "quadmc/study/design.hpp"
#include "quadmc/study/parameters.hpp"

namespace quadmc {

/// One `section.key = value` entry and where it came from (for messages).
struct ConfigEntry {
  std::string key;
  std::string value;
  std::string origin;  ///< e.g. "study.ini:12" or "--set"
};

/// `[study]` settings (contract; docs/design.md, "Study configuration").
struct StudySettings {
  std::string name{"study"};          ///< study name (default output results/<name>.h5)
  long samples{100};                  ///< number of sampled cases N
  std::uint64_t seed{1};              ///< master seed
  std::string sampler{"random"};      ///< random | lhs | sobol | saltelli
  /// `saltelli` only: independently shifted replicates R of the whole Saltelli design
  /// (docs/design.md, "Sensitivity indices"); study.samples = R N (k + 2). 1 otherwise.
  long replicates{1};
  std::vector<std::string> variants;  ///< variants run on every sample
  std::string reference;              ///< baseline of paired comparisons (default: first)
  long traces{0};                     ///< samples whose full time series are stored
};

/// A `[sample]` entry: parameter (or one element) and its distribution text.
struct SampleEntry {
  ParamRef param;
  std::string distribution;
  std::string origin;
};

/// A `[sweep]` entry: parameter (or one element) and its value list text.
struct SweepEntry {
  ParamRef param;
  std::string values;
  std::string origin;
};

/// The resolved configuration.
/// A `[criteria]` entry (`VARIANT = EXPR, ...`, `*` for every variant) or a
/// `--require 'VARIANT: EXPR'` (docs/design.md, "Criteria").
struct CriteriaEntry {
  std::string variant;  ///< variant name or "*"
  std::string exprs;    ///< comma-separated expressions (commas in parentheses kept)
  std::string origin;
};

struct Config {
  Scenario scenario;         ///< nominal scenario (validated)
  StudySettings study;       ///< study settings (defaults if no [study] section)
  bool has_variants{false};  ///< study.variants was given
  std::vector<SampleEntry> samples;
  /// `[sample] design = FILE.csv`: an external design (docs/design.md, "Study
  /// configuration"); read by make_plan(), which also sets study.samples to its row count
  /// unless `samples_given`.
  DesignSource design;
  /// study.samples was given (file, --set or --samples), not defaulted.
  bool samples_given{false};
  std::vector<SweepEntry> sweep;
  std::string sweep_mode{"grid"};
  /// Scenario keys given explicitly (file or --set), with their origin, for warnings.
  std::vector<std::pair<ParamRef, std::string>> explicit_params;
  /// Robustness criteria, in order (file first, then --require).
  std::vector<CriteriaEntry> criteria;
  /// Full resolved INI text: [study], every scenario key, [sample] (the design's absolute
  /// path first), [sweep] and, when `with_criteria`, [criteria] (the results do not
  /// depend on it: resume and merge compare configs without it).
  std::string resolved_ini(bool with_criteria = true) const;
};

/// Adds `--require 'VARIANT: EXPR[, EXPR...]'` to the criteria; throws ConfigError when
/// the text has no ':' or an empty side.
void add_requirement(Config& cfg, const std::string& arg);

/// `ini` without its `[section]` block (for comparing configs without [criteria]).
std::string without_section(const std::string& ini, const std::string& section);

/// Builds the configuration. Later entries override earlier ones (so `--set` overrides
/// the file). Throws ConfigError naming the key and value on any invalid entry.
Config build_config(const std::vector<ConfigEntry>& entries);

/// Parses `key=value` of a `--set` argument; throws ConfigError.
ConfigEntry parse_set_argument(const std::string& arg);

/// The first line where two texts differ, as "'line a' vs 'line b'" (for messages about
/// result files written by a different config).
std::string first_differing_line(const std::string& a, const std::string& b);

/// A setting the reader accepts besides the scenario parameters: a `[study]` key or
/// `sweep.mode`, with its default and documentation (`quadmc list`).
struct SettingKey {
  std::string key;            ///< e.g. "study.samples"
  std::string default_value;  ///< as `quadmc list` prints it
  std::string doc;
};

/// Every `[study]` key and `sweep.mode`, in documentation order; build_config() refuses
/// any other `study.*` key.
const std::vector<SettingKey>& setting_keys();

/// The `study.*` names of setting_keys() (for suggestions).
const std::vector<std::string>& study_keys();

}  // namespace quadmc
