#pragma once
/// @file
/// Root attributes every quadmc result file carries: version, commit, vector-math path
/// (`vector_math`, math/simd.hpp), creation time,
/// command line and the full resolved configuration text (and, for samples taken from
/// a `[sample] design` file, its SHA-1).

#include <string>

namespace quadmc {

/// Provenance of a result file.
struct Provenance {
  std::string command_line;  ///< the invoking command line
  std::string config;        ///< full resolved INI text
  /// Hex SHA-1 of the `[sample] design` file the samples came from (root attribute
  /// `design_sha1`); empty: no design, no attribute.
  std::string design_sha1{};
};

/// Current UTC time as ISO 8601 (e.g. 2026-12-12T16:20:00Z).
std::string utc_now_iso8601();

}  // namespace quadmc
