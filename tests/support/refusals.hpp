#pragma once
// Test helper: a command's bad inputs are exit 2 with a message naming what is wrong,
// before any work: no progress line, nothing on stdout, no output file or temporary.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/run_command.hpp"

namespace quadmc::test {

/// One bad input: the arguments after the command and a part of the expected message.
struct Refusal {
  std::string args, message;
};

/// Runs `quadmc <command> <args> --out o.h5` in `dir` for every refusal and expects exit
/// 2, the message, no line starting with "  " on stderr (progress), an empty stdout and
/// neither o.h5 nor o.h5.partial.
inline void expect_refused_before_any_work(const std::string& command,
                                           const std::vector<Refusal>& refusals,
                                           const TempDir& dir) {
  for (const auto& c : refusals) {
    const auto r =
        run_command(exe() + " " + command + " " + c.args + " --out o.h5", dir.path);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, c.message)) << c.args << "\n" << r.err;
    const bool progress = contains(r.err, "\n  ") || r.err.rfind("  ", 0) == 0;
    EXPECT_FALSE(progress) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << "\n" << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir.file("o.h5"))) << c.args;
    EXPECT_FALSE(std::filesystem::exists(dir.file("o.h5.partial"))) << c.args;
  }
}

}  // namespace quadmc::test
