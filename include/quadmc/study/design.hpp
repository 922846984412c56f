#pragma once
/// @file
/// Externally generated designs (`[sample] design = FILE.csv`; contract: docs/design.md,
/// "Study configuration"): a CSV file whose header row holds parameter keys as
/// `[sample]` accepts them (`vehicle.mass`, one element `disturbance.force.amplitude_z`)
/// and whose data rows hold, per sample, the absolute value of each parameter. Sample i
/// takes data row i + 1 (the first data row is sample 0) exactly: the cells are parsed
/// with std::from_chars, so a design from SALib, Dakota or OpenTURNS is evaluated as
/// written, bit for bit.
///
/// CSV rules: cells are separated by ','; surrounding spaces and a trailing '\r' are
/// ignored; a header cell may be double-quoted; blank lines and a UTF-8 byte order mark
/// are skipped. Every data cell is a finite decimal number (a leading '+' is allowed).

#include <cstddef>
#include <string>
#include <vector>

#include "quadmc/study/parameters.hpp"

namespace quadmc {

/// Where a design comes from: the `[sample] design` entry of a config.
struct DesignSource {
  /// Absolute path of the CSV file (a relative entry is resolved against the directory
  /// of the INI file holding it, or the current directory for `--set`); empty: the
  /// study has no design.
  std::string path;
  std::string origin;  ///< where the entry was given, e.g. "study.ini:12" or "--set"
  bool active() const { return !path.empty(); }
  /// Throws ConfigError naming `sample.design` unless the path is empty or absolute and
  /// can be written back into an INI file (no line break, no ';' or '#' after a space).
  void validate() const;
};

/// One column of a design: the parameter (or element) its header cell names.
struct DesignColumn {
  ParamRef param;   ///< the key; element -1 for a whole list key (fills every entry)
  std::string key;  ///< the header cell as written (trimmed, unquoted)
};

/// A design read from its file. Immutable after read_design(): concurrent const use from
/// any number of threads is safe.
struct Design {
  std::string path;                   ///< absolute path of the file
  std::vector<DesignColumn> columns;  ///< in header order
  std::vector<double> values;         ///< row-major: rows() x columns.size()
  std::string sha1;                   ///< hex SHA-1 of the file's bytes (40 characters)

  std::size_t rows() const {
    return columns.empty() ? 0 : values.size() / columns.size();
  }
  /// Cell (row, column), 0-based (row 0 is the first data row). Precondition: in range.
  double value(std::size_t row, std::size_t column) const {
    return values[row * columns.size() + column];
  }
  /// Throws ConfigError naming the file: no column, no data row, a size that is not
  /// rows x columns, a non-finite value, a non-numeric key, or two columns writing the
  /// same value (the same key twice, a list key and its element, `K` and `K_x`).
  void validate() const;
};

/// Parses the design text `text` of the file `path` (named in messages). Throws
/// ConfigError whose message names the file and, for a cell, the data row (1-based) with
/// its file line and the column key: an empty file, an unknown header key (with the
/// nearest keys suggested), a non-numeric key, an empty header cell, a duplicate
/// column, a row with the wrong number of cells, an empty or non-numeric cell, a
/// non-finite value, no data row. `sha1` is left empty.
Design parse_design(const std::string& text, const std::string& path);

/// Reads and parses the design file `path` and hashes its bytes. Throws ConfigError for
/// an unreadable file, a directory or another non-regular file, and as parse_design().
Design read_design(const std::string& path);

/// Lower-case hex SHA-1 of `bytes` (src/study/sha1.hpp: quadmc's own FIPS 180-4 SHA-1).
std::string sha1_hex(const std::string& bytes);

/// The absolute, lexically normal path of a `[sample] design` value: `value` itself
/// when absolute, else `base_dir / value` (`base_dir` empty or relative: against the
/// current directory). Throws ConfigError naming `sample.design` when the current
/// directory cannot be determined.
std::string resolve_design_path(const std::string& value, const std::string& base_dir);

}  // namespace quadmc
