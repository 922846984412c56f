#pragma once
/// @file
/// Plain-text tables for front ends: columns as wide as their widest cell, the
/// 4-significant-digit number format of the printed tables, and commands printed for a
/// shell (resume and replay hints).

#include <string>
#include <vector>

namespace quadmc {

/// `v` with 4 significant digits ("%.4g"; "inf", "-inf", "nan" spelled out).
std::string format_g4(double v);

/// The rows as lines, each column padded to its widest cell and separated by `gap`
/// spaces; the columns flagged in `right` are right-aligned. Trailing spaces are cut.
std::string text_table(const std::vector<std::vector<std::string>>& rows,
                       const std::vector<bool>& right = {}, std::size_t gap = 2);

/// `a` as one POSIX shell word: as is when it holds only characters no shell treats
/// specially, else in single quotes (a ' inside as '\'').
std::string shell_quoted(const std::string& a);

}  // namespace quadmc
