#pragma once
/// @file
/// The failures a front end (CLI, Python) tells apart, besides ConfigError (invalid
/// command line or config: exit code 2, study/parameters.hpp).

#include <stdexcept>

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

}  // namespace quadmc
