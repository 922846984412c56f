#pragma once
/// @file
/// Checks on output paths shared by every command that writes a file.

#include <string>

namespace quadmc {

/// True if a file (or anything else) exists at path.
bool file_exists(const std::string& path);

/// Checks that `path` can be created (its directory exists and is writable, an existing
/// file is writable) without leaving anything behind; throws OutputError naming it.
void check_writable(const std::string& path);

/// `results/<stem>.h5`, the default output of the study commands; creates the
/// `results` folder if needed.
std::string default_output_path(const std::string& stem);

}  // namespace quadmc
