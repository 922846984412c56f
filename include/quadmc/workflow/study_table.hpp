#pragma once
/// @file
/// The tidy long table of a study file (docs/design.md, "Tidy table"): one row per
/// (variant, sweep point, sample) that ran, with the sweep values, every sampled
/// parameter, every metric column, the status and the message. `quadmc export` writes it
/// as CSV; the Python module builds its `Study.samples()` DataFrame from it, so both
/// give the same table.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace quadmc {

/// One column of a StudyTable: text or numbers (exactly one of the two vectors is
/// filled, with one entry per row).
struct TableColumn {
  std::string name;  ///< e.g. "variant", "vehicle.mass", "pos_rms"
  enum class Kind { kText, kInteger, kReal } kind{Kind::kReal};
  std::string unit;  ///< the file's `units` attribute ("" for text and indices)
  std::vector<std::string> text;  ///< kText
  std::vector<double> number;     ///< kInteger (exact integers) and kReal
};

/// A table in long format: columns of equal length.
struct StudyTable {
  std::vector<TableColumn> columns;
  std::size_t rows{0};
  bool complete{false};      ///< the file's `complete` attribute
  std::uint64_t not_run{0};  ///< (variant, point, sample) rows left out: not run yet
  /// Column by name, nullptr if absent.
  const TableColumn* find(const std::string& name) const;
};

/// Reads the tidy table of a `quadmc run` file (complete or interrupted). Columns, in
/// order: `variant`, `point`, one per swept key (named by the key; `sweep:KEY` when a
/// sampled column has the same name), `sample`, one per /samples/<parameter> dataset
/// (the value of that row's point when it depends on the point), one per metric column
/// of the plant (`gain_final_x`, ...), `status` (its name) and `message`. Rows are
/// ordered by variant (study order), point, sample; rows with status not_run are left
/// out and counted in `not_run`. Throws ConfigError when `path` is not a readable study
/// file or is being written (message names the file).
StudyTable read_study_table(const std::string& path);

/// Checks what read_study_table() checks first (the file exists, is not being written and
/// is a run file) without reading its rows; throws ConfigError likewise.
void check_readable_study(const std::string& path);

/// Writes the table as CSV with RFC 4180 quoting (text quoted when it holds a comma, a
/// quote or a line break; quotes doubled) and LF line ends: one header line, integer
/// columns as integers, real ones in the shortest form that reads back to the same
/// double (std::to_chars), NaN as `NaN`, infinities as `Inf` and `-Inf` (read as numbers
/// by pandas and R). Throws OutputError naming `what` when the stream fails.
void write_csv(const StudyTable& table, std::ostream& out, const std::string& what);

}  // namespace quadmc
