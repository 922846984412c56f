#pragma once
// The `meaning` attribute of the status datasets: every status code with its name, in
// code order ("0 ok, 1 diverged, ..., 255 not_run"), from kAllStatuses.

#include <string>

#include "quadmc/sim/status.hpp"

namespace quadmc {

inline std::string status_codes_meaning() {
  std::string s;
  for (Status st : kAllStatuses) {
    if (!s.empty()) s += ", ";
    s += std::to_string(static_cast<unsigned>(st)) + " " + status_name(st);
  }
  return s;
}

}  // namespace quadmc
