#pragma once
/// @file
/// Root attributes every quadmc result file carries: version, commit, creation time,
/// command line and the full resolved configuration text.

#include <string>

namespace quadmc {

/// Provenance of a result file.
struct Provenance {
  std::string command_line;  ///< the invoking command line
  std::string config;        ///< full resolved INI text
};

/// Current UTC time as ISO 8601 (e.g. 2026-12-12T16:20:00Z).
std::string utc_now_iso8601();

}  // namespace quadmc
