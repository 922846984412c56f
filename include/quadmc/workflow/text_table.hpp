#pragma once
/// @file
/// Plain-text tables for front ends: columns as wide as their widest cell, and the
/// 4-significant-digit number format of the printed tables.

#include <string>
#include <vector>

namespace quadmc {

/// `v` with 4 significant digits ("%.4g"; "inf", "-inf", "nan" spelled out).
std::string format_g4(double v);

/// The rows as lines, each column padded to its widest cell and separated by `gap`
/// spaces; the columns flagged in `right` are right-aligned. Trailing spaces are cut.
std::string text_table(const std::vector<std::vector<std::string>>& rows,
                       const std::vector<bool>& right = {}, std::size_t gap = 2);

}  // namespace quadmc
