#include "cli_args.hpp"

#include <iostream>

#include "cli_common.hpp"

namespace quadmc::cli {

bool parse_args(int argc, char** argv, const po::options_description& desc,
                const po::options_description& hidden,
                const std::vector<std::pair<const char*, int>>& positional,
                const char* cmd, po::variables_map& vm) {
  po::options_description all;
  all.add(desc).add(hidden);
  po::positional_options_description pos;
  for (const auto& [name, count] : positional) pos.add(name, count);
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw CliError{kExitInvalid,
                   std::string(e.what()) + " (see quadmc " + cmd + " --help)"};
  }
  // An empty --out (e.g. an unset shell variable) is a mistake, not "the default".
  if (vm.count("out") && vm["out"].as<std::string>().empty())
    throw CliError{kExitInvalid, "--out '' is empty: give the output file name"};
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return false;
  }
  return true;
}

}  // namespace quadmc::cli
