#pragma once
// Command-line parsing shared by the subcommands (Boost.Program_options).

#include <boost/program_options.hpp>
#include <string>
#include <utility>
#include <vector>

namespace quadmc::cli {

namespace po = boost::program_options;

/// Parses argv with the visible options `desc`, the `hidden` ones and the positional
/// arguments (name, count; -1 = any number). Throws CliError{kExitInvalid} with the
/// parser's message and a pointer to `quadmc <cmd> --help`. Returns false after printing
/// the help text when --help was given.
bool parse_args(int argc, char** argv, const po::options_description& desc,
                const po::options_description& hidden,
                const std::vector<std::pair<const char*, int>>& positional,
                const char* cmd, po::variables_map& vm);

}  // namespace quadmc::cli
