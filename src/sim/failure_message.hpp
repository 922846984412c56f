#pragma once
/// @file
/// Human-readable failure details stored with a failed simulation (built only when a run
/// fails, never in the time-step loop of a successful one).

#include <cstdio>
#include <string>

namespace quadmc {

/// "what = value <relation> limit at t = T s" with printf-style formatting.
template <class... Args>
std::string failure_message(const char* fmt, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

}  // namespace quadmc
