#pragma once
/// @file
/// Reading configs: INI files (`;` and `#` start comments, `[section]` headers, one
/// `key = value` per line, no key twice) and `--set section.key=value` overrides, into a
/// validated Config. Every front end (CLI, Python) reads configs through here.

#include <string>
#include <vector>

#include "quadmc/study/config.hpp"

namespace quadmc {

/// Reads an INI file into entries (keys `section.key`). Throws ConfigError for a
/// missing/unreadable file, bad syntax or a repeated key; messages carry file:line.
std::vector<ConfigEntry> read_ini_file(const std::string& path);

/// Parses INI text (e.g. the resolved config stored in a result file); `origin` names it
/// in messages. Same rules as read_ini_file.
std::vector<ConfigEntry> read_ini_text(const std::string& text,
                                       const std::string& origin);

/// Loads CONFIG (optional: empty = defaults) plus `--set` overrides (applied in order,
/// after the file) into a Config. Throws ConfigError naming the key and value.
Config load_config(const std::string& path, const std::vector<std::string>& sets);

}  // namespace quadmc
