#pragma once
/// "Did you mean" suggestions for names a user typed: config keys, variants, plants,
/// distributions (docs/design.md, "Errors and messages").

#include <cstddef>
#include <string>
#include <vector>

namespace quadmc {

/// Levenshtein distance (insertions, deletions, substitutions) between two strings.
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The candidate closest to `name` by edit distance, or "" when none is within
/// max(3, |name| / 3) edits.
std::string nearest(const std::string& name, const std::vector<std::string>& candidates);

/// Every candidate at the smallest edit distance from `name` (at most 3, in candidate
/// order), under the same closeness limit as nearest().
std::vector<std::string> nearest_all(const std::string& name,
                                     const std::vector<std::string>& candidates);

/// Suggestions for a mistyped dotted key, best first (at most 3):
/// 0. candidates that are the key plus a unit suffix (`wind.w20` -> `wind.w20_m_s`);
/// 1. candidates whose last component equals the key's (the right key in the wrong
///    section: `scenario.mass` -> `vehicle.mass`, `nominal.mass`);
/// 2. otherwise the nearest whole key (`vehicle.mas` -> `vehicle.mass`);
/// 3. otherwise candidates whose last component is nearest to the key's.
std::vector<std::string> suggest_keys(const std::string& key,
                                      const std::vector<std::string>& candidates);

/// "; did you mean 'a'?", "; did you mean 'a' or 'b'?", "; did you mean 'a', 'b' or 'c'?"
/// or "" for no suggestion; each suggestion is prefixed with `prefix`.
std::string did_you_mean(const std::vector<std::string>& suggestions,
                         const std::string& prefix = "");

}  // namespace quadmc
