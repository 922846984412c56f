#include "quadmc/study/config_file.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "input_file.hpp"
#include "quadmc/study/design.hpp"
#include "quadmc/study/parameters.hpp"

namespace po = boost::program_options;

namespace quadmc {

namespace {

// Strips `;`/`#` comments (at line start, after whitespace or right after the '=') so
// that inline comments as in the documented examples work; Boost's parser only knows '#'
// comments. "key =; note" is key with an empty value, as "key = ; note" (which is how the
// resolved config would print it back; found by tests/fuzz/fuzz_config).
std::string strip_comments(const std::string& line) {
  for (std::size_t i = 0; i < line.size(); ++i) {
    if ((line[i] == ';' || line[i] == '#') &&
        (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t' || line[i - 1] == '=')) {
      return line.substr(0, i);
    }
  }
  return line;
}

}  // namespace

std::vector<ConfigEntry> read_ini_file(const std::string& path) {
  // A file or a stream (`quadmc run <(...)`), at most kMaxConfigBytes.
  std::vector<ConfigEntry> entries = read_ini_text(
      read_input_file(path, "config file '" + path + "'", kMaxConfigBytes), path);
  // A relative `[sample] design` is relative to the INI file that names it.
  for (ConfigEntry& e : entries) {
    const std::string v = trim(e.value);
    if (e.key == "sample.design" && !v.empty() && std::filesystem::path(v).is_relative())
      e.value =
          resolve_design_path(v, std::filesystem::path(path).parent_path().string());
    // So are `[plugins] paths`.
    if (e.key == "plugins.paths") {
      std::string joined;
      for (const std::string& item : split_list(v)) {
        std::filesystem::path f(item);
        if (!item.empty() && f.is_relative())
          f = std::filesystem::path(path).parent_path() / f;
        joined += (joined.empty() ? "" : ", ") + f.string();
      }
      e.value = joined;
    }
  }
  return entries;
}

std::vector<ConfigEntry> read_ini_text(const std::string& raw, const std::string& path) {
  if (const auto nul = raw.find('\0'); nul != std::string::npos) {
    const auto line =
        1 + std::count(raw.begin(), raw.begin() + static_cast<long>(nul), '\n');
    const auto bol = raw.rfind('\n', nul);
    const auto col = nul - (bol == std::string::npos ? 0 : bol + 1) + 1;
    throw ConfigError("config file '" + path + ":" + std::to_string(line) +
                      "' has a NUL byte (\\0) at column " + std::to_string(col) +
                      ": not a text file?");
  }
  std::istringstream in(raw);
  std::ostringstream cleaned;
  std::string line, sec;
  int line_no = 0;
  // The line of each "section.key", for messages; a key given twice is refused at its
  // second line, before the rest of the file is read.
  std::map<std::string, int> line_of;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string kept = strip_comments(line);
    // Every line is blank, a [section] or key = value. Checked here, with the line
    // number, before Boost sees the text: Boost's own message substitutes the offending
    // line into a "%invalid_line%" template in a loop, which never ends when the line
    // itself contains that placeholder (found by tests/fuzz/fuzz_config).
    const std::string t = trim(kept);
    const bool section = t.size() >= 2 && t.front() == '[' && t.back() == ']';
    if (!t.empty() && !section && t.find('=') == std::string::npos) {
      throw ConfigError("config file '" + path + ":" + std::to_string(line_no) +
                        "': line '" + t +
                        "' is not 'key = value', a [section] or a comment");
    }
    if (!t.empty() && !section && trim(t.substr(0, t.find('='))).empty()) {
      throw ConfigError("config file '" + path + ":" + std::to_string(line_no) +
                        "': line '" + t + "' has no key before '='");
    }
    if (section) {
      sec = trim(t.substr(1, t.size() - 2));
    } else if (!t.empty()) {
      const std::string k = (sec.empty() ? "" : sec + ".") + trim(t.substr(0, t.find('=')));
      const auto [it, fresh] = line_of.emplace(k, line_no);
      if (!fresh && k.find('.') != std::string::npos) {
        throw ConfigError("config file '" + path + "': key '" + k + "' is given twice (lines " +
                          std::to_string(it->second) + " and " + std::to_string(line_no) +
                          ")");
      }
    }
    cleaned << kept << "\n";
  }
  std::istringstream stream(cleaned.str());
  po::options_description none;
  po::parsed_options parsed(&none);
  try {
    parsed = po::parse_config_file(stream, none, /*allow_unregistered=*/true);
  } catch (const po::invalid_config_file_syntax& e) {
    // tokens() is the raw line; what() would expand placeholders (see above).
    throw ConfigError("config file '" + path + "': line '" + e.tokens() +
                      "' could not be read as 'key = value' or a [section]");
  } catch (const po::error&) {
    throw ConfigError("config file '" + path + "' could not be parsed as INI");
  }
  std::vector<ConfigEntry> out;
  std::map<std::string, int> seen;
  for (const auto& opt : parsed.options) {
    const std::string key = opt.string_key;
    const std::string value = opt.value.empty() ? std::string() : opt.value.front();
    const int ln = line_of.count(key) ? line_of[key] : 0;
    const std::string origin = path + ":" + std::to_string(ln);
    if (key.find('.') == std::string::npos) {
      throw ConfigError("config file '" + origin + "': key '" + key +
                        "' is outside any [section]");
    }
    if (seen.count(key)) {
      throw ConfigError("config file '" + path + "': key '" + key + "' is given twice");
    }
    seen[key] = ln;
    out.push_back({key, value, origin});
  }
  return out;
}

Config load_config(const std::string& path, const std::vector<std::string>& sets) {
  std::vector<ConfigEntry> entries;
  if (!path.empty()) entries = read_ini_file(path);
  for (const auto& s : sets) entries.push_back(parse_set_argument(s));
  return build_config(entries);
}

}  // namespace quadmc
