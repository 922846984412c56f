#include "quadmc/study/design.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "input_file.hpp"
#include "sha1.hpp"

namespace quadmc {

namespace {

std::string file_label(const std::string& path) { return "design file '" + path + "'"; }

// "data row 3 (line 4)": rows are 1-based data rows, lines 1-based lines of the file.
std::string row_label(std::size_t row, std::size_t line) {
  return "data row " + std::to_string(row) + " (line " + std::to_string(line) + ")";
}

// Splits one line at ',' and trims each cell (spaces, tabs, a trailing '\r').
std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(trim(line.substr(
        start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

// A header cell without its surrounding double quotes (OpenTURNS quotes its
// descriptions).
std::string unquote(const std::string& cell) {
  if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"')
    return trim(cell.substr(1, cell.size() - 2));
  return cell;
}

// Whether two columns write a common value; -1 = the whole key.
bool columns_overlap(const DesignColumn& a, const DesignColumn& b) {
  return params_overlap(*a.param.def, a.param.element, *b.param.def, b.param.element);
}

bool sampleable(const ParamDef& d) { return d.numeric() || d.kind == ParamKind::kOmega; }

// Every column a sampleable key, no two writing the same value.
void check_columns(const std::vector<DesignColumn>& columns, const std::string& f) {
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const DesignColumn& col = columns[c];
    if (!col.param.def) throw ConfigError(f + ": column '" + col.key + "' has no key");
    if (!sampleable(*col.param.def))
      throw ConfigError(f + ": column '" + col.key +
                        "' is not numeric and cannot be sampled");
    for (std::size_t o = 0; o < c; ++o) {
      if (!columns_overlap(columns[o], col)) continue;
      const bool same = columns[o].param.def == col.param.def &&
                        columns[o].param.element == col.param.element;
      throw ConfigError(
          f + ": header column " + std::to_string(c + 1) + " '" + col.key +
          (same ? "' duplicates column " : "' writes the same value as column ") +
          std::to_string(o + 1) + " '" + columns[o].key + "'" +
          (same ? "" : " (a list key and its element, or K and K_x)"));
    }
  }
}

}  // namespace

void DesignSource::validate() const {
  if (path.empty()) return;
  const std::string where = origin.empty() ? "" : " (" + origin + ")";
  if (!std::filesystem::path(path).is_absolute())
    throw ConfigError("config key 'sample.design' = '" + path + "'" + where +
                      ": the resolved path must be absolute");
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    const bool comment =
        (c == ';' || c == '#') && i > 0 && (path[i - 1] == ' ' || path[i - 1] == '\t');
    if (c == '\n' || c == '\r' || comment)
      throw ConfigError("config key 'sample.design' = '" + path + "'" + where +
                        ": a design path with a line break or a ';' or '#' after a "
                        "space cannot be recorded in the resolved INI config; rename "
                        "the file");
  }
}

void Design::validate() const {
  const std::string f = file_label(path);
  if (columns.empty()) throw ConfigError(f + " has no columns");
  if (values.empty()) throw ConfigError(f + " has no data rows");
  if (values.size() % columns.size() != 0)
    throw ConfigError(f + ": " + std::to_string(values.size()) +
                      " values are not whole rows of " + std::to_string(columns.size()) +
                      " columns");
  check_columns(columns, f);
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k]))
      throw ConfigError(f + ": data row " + std::to_string(k / columns.size() + 1) +
                        ", column '" + columns[k % columns.size()].key +
                        "' is not a finite number");
  }
}

Design parse_design(const std::string& raw, const std::string& path) {
  const std::string f = file_label(path);
  std::string text = raw;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // UTF-8 BOM
  if (const auto nul = text.find('\0'); nul != std::string::npos) {
    const auto line =
        1 + std::count(text.begin(), text.begin() + static_cast<long>(nul), '\n');
    throw ConfigError(f + " has a NUL byte (\\0) on line " + std::to_string(line) +
                      ": not a CSV text file?");
  }
  Design d;
  d.path = path;
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0, data_rows = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    std::vector<std::string> cells = split_cells(line);
    if (!header) {
      header = true;
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const std::string key = unquote(cells[c]);
        const std::string at = "header (line " + std::to_string(line_no) + "), column " +
                               std::to_string(c + 1);
        if (key.empty())
          throw ConfigError(f + ": " + at +
                            " is empty: every header cell names a parameter key");
        const auto ref = find_param(key);
        if (!ref) {
          throw ConfigError(f + ": unknown parameter key '" + key + "' in the " + at +
                            did_you_mean(suggest_keys(key, all_param_spellings())));
        }
        if (!sampleable(*ref->def))
          throw ConfigError(f + ": " + at + " '" + key +
                            "' is not numeric and cannot be sampled");
        d.columns.push_back({*ref, key});
      }
      // Duplicate and overlapping columns, before any data row is read.
      check_columns(d.columns, f);
      continue;
    }
    ++data_rows;
    const std::string at = row_label(data_rows, line_no);
    if (cells.size() != d.columns.size()) {
      throw ConfigError(f + ": " + at + " has " + std::to_string(cells.size()) + " cell" +
                        (cells.size() == 1 ? "" : "s") + ", the header has " +
                        std::to_string(d.columns.size()) + " column" +
                        (d.columns.size() == 1 ? "" : "s"));
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string& cell = cells[c];
      const std::string where = f + ": " + at + ", column '" + d.columns[c].key + "'";
      if (cell.empty()) throw ConfigError(where + ": empty cell, expected a number");
      const char* b = cell.data();
      const char* e = cell.data() + cell.size();
      if (*b == '+' && e - b > 1 && b[1] != '-' && b[1] != '+') ++b;
      double v = 0.0;
      const auto r = std::from_chars(b, e, v);
      if (r.ec == std::errc::invalid_argument || r.ptr != e)
        throw ConfigError(where + ": '" + cell + "' is not a number");
      if (r.ec == std::errc::result_out_of_range)
        throw ConfigError(where + ": '" + cell + "' is outside the range of a double");
      if (!std::isfinite(v))
        throw ConfigError(where + ": '" + cell + "' is not a finite number");
      d.values.push_back(v);
    }
  }
  if (!header)
    throw ConfigError(f +
                      " is empty: expected a header row of parameter keys "
                      "(e.g. vehicle.mass,vehicle.inertia_xx) and one row per sample");
  if (data_rows == 0)
    throw ConfigError(f + " has a header but no data rows (one row per sample)");
  d.validate();
  return d;
}

Design read_design(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw ConfigError("cannot read " + file_label(path) + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw ConfigError(file_label(path) + " is " +
                      (S_ISDIR(st.st_mode) ? "a directory" : "not a regular file") +
                      ", not a CSV file");
  // A regular file (resume and merge read it again to compare its hash), at most
  // kMaxDesignBytes.
  const std::string bytes = read_input_file(path, file_label(path), kMaxDesignBytes);
  Design d = parse_design(bytes, path);
  d.sha1 = sha1_hex(bytes);
  return d;
}

std::string sha1_hex(const std::string& bytes) { return sha1_hex(bytes.data(), bytes.size()); }

std::string resolve_design_path(const std::string& value, const std::string& base_dir) {
  std::filesystem::path p(value);
  if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
  try {
    return std::filesystem::absolute(p).lexically_normal().string();
  } catch (const std::filesystem::filesystem_error& e) {  // e.g. no current directory
    throw ConfigError("config key 'sample.design' = '" + value +
                      "': cannot make the path absolute: " + e.code().message());
  }
}

}  // namespace quadmc
