#pragma once
// Test helper: runs a shell command, capturing exit code, stdout and stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/test_paths.hpp"

namespace quadmc::test {

struct CommandResult {
  int code{-1};
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `cmd` through /bin/sh in `dir`.
inline CommandResult run_command(const std::string& cmd, const std::string& dir) {
  const std::string o = dir + "/.stdout", e = dir + "/.stderr";
  const std::string full = "cd '" + dir + "' && " + cmd + " >'" + o + "' 2>'" + e + "'";
  const int st = std::system(full.c_str());
  CommandResult r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = slurp(o);
  r.err = slurp(e);
  std::filesystem::remove(o);
  std::filesystem::remove(e);
  return r;
}

/// A fresh temporary directory removed at scope exit.
struct TempDir {
  std::string path;
  TempDir() {
    char tmpl[] = "/tmp/quadmc_test_XXXXXX";
    path = ::mkdtemp(tmpl);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string file(const std::string& name) const { return path + "/" + name; }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name)) << text;
  }
};

/// Whether `text` contains `what`.
inline bool contains(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

/// The resume command `quadmc run` printed after "finish with:" on stderr ("" if none).
inline std::string printed_resume_command(const std::string& err) {
  const std::string mark = "finish with:\n  ";
  const auto pos = err.find(mark);
  if (pos == std::string::npos) return "";
  const std::string rest = err.substr(pos + mark.size());
  return rest.substr(0, rest.find('\n'));
}

inline std::string exe() { return std::string("'") + QUADMC_EXE + "'"; }

/// experiments/ci_smoke.ini: its path, and quoted for a command line.
inline const std::string kSmoke =
    std::string(QUADMC_SOURCE_DIR) + "/experiments/ci_smoke.ini";
inline std::string smoke() { return "'" + kSmoke + "'"; }

/// Whether this build (and so the quadmc binary it tests) runs under AddressSanitizer,
/// 10-30 times slower: tests that interrupt a run mid-way use smaller studies there.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

}  // namespace quadmc::test
