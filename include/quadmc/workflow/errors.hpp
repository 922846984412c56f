#pragma once
/// @file
/// The failures a front end (CLI, Python) tells apart, besides ConfigError (invalid
/// command line or config: exit code 2, study/parameters.hpp).

#include <stdexcept>
#include <string>

namespace quadmc {

/// The output cannot be written (CLI exit code 3). The message names the file.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A stop request (SIGINT/SIGTERM, KeyboardInterrupt) ended the work before it was done
/// (CLI exit code 130). What was finished is kept where the operation says so.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A message with every single-quoted part longer than `max_chars` (a user's value or
/// key echoed back) shortened to its beginning, "...(N characters)..." and its end, so an
/// error about a huge value stays readable.
std::string shorten_quoted(const std::string& message, std::size_t max_chars = 200);

}  // namespace quadmc
