#include "cli_args.hpp"

#include <cstring>
#include <iostream>

#include "cli_common.hpp"
#include "quadmc/sim/suggestion.hpp"

namespace quadmc::cli {

bool parse_args(int argc, char** argv, const po::options_description& desc,
                const po::options_description& hidden,
                const std::vector<std::pair<const char*, int>>& positional,
                const char* cmd, po::variables_map& vm) {
  po::options_description all;
  all.add(desc).add(hidden);
  po::positional_options_description pos;
  for (const auto& [name, count] : positional) pos.add(name, count);
  const std::string see = std::string(" (see quadmc ") + cmd + " --help)";
  try {
    // No abbreviations: `--sample 10` must not silently become `--samples 10`.
    const int style = po::command_line_style::default_style &
                      ~po::command_line_style::allow_guessing;
    po::store(po::command_line_parser(argc, argv)
                  .options(all)
                  .positional(pos)
                  .style(style)
                  .run(),
              vm);
    po::notify(vm);
  } catch (const po::too_many_positional_options_error&) {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      const std::string prev = i > 1 ? argv[i - 1] : "";
      const bool after_option = i > 1 && argv[i - 1][0] == '-' &&
                                prev.find('=') == std::string::npos;
      // The Hydra habit: `quadmc run STUDY.ini scenario.duration_s=1`.
      if (!a.empty() && a[0] != '-' && a.find('=') != std::string::npos &&
          !after_option) {
        throw CliError{kExitInvalid, "'" + a + "' is not a file: settings are given as " +
                                         "--set " + a + see};
      }
      // `--set wind.w20_m_s 8`: the value was taken for a file.
      if (i > 2 && !a.empty() && a[0] != '-' && std::string(argv[i - 2]) == "--set" &&
          prev.find('=') == std::string::npos) {
        throw CliError{kExitInvalid, "--set takes KEY=VALUE in one argument: write --set " +
                                         prev + "=" + a + see};
      }
    }
    throw CliError{kExitInvalid,
                   "too many positional arguments (files) on the command line" + see};
  } catch (const po::unknown_option& e) {
    // An abbreviation or a typo: name the option(s) meant.
    std::string opt = e.get_option_name();
    if (const auto eq = opt.find('='); eq != std::string::npos) opt.resize(eq);
    const std::string bare = opt.rfind("--", 0) == 0 ? opt.substr(2) : opt;
    std::vector<std::string> names, prefixed;
    for (const auto& d : all.options()) {
      if (d->long_name().empty()) continue;
      names.push_back(d->long_name());
      if (!bare.empty() && d->long_name().rfind(bare, 0) == 0)
        prefixed.push_back(d->long_name());
    }
    std::string msg = "unknown option '" + opt + "'";
    if (!prefixed.empty()) {
      msg += did_you_mean(prefixed, "--") + " (options are not abbreviated)";
    } else {
      msg += did_you_mean(nearest_all(bare, names), "--");
    }
    throw CliError{kExitInvalid, msg + see};
  } catch (const po::error_with_option_name& e) {
    // Boost expands "%canonical_option%"-style placeholders in its message in a loop that
    // never ends when the user's text contains one; do not call what() then.
    for (int i = 1; i < argc; ++i) {
      if (std::strchr(argv[i], '%') != nullptr) {
        throw CliError{kExitInvalid, "invalid option or value for '" +
                                         e.get_option_name() + "' (at argument '" +
                                         argv[i] + "')" + see};
      }
    }
    throw CliError{kExitInvalid, std::string(e.what()) + see};
  } catch (const po::error& e) {
    throw CliError{kExitInvalid, std::string(e.what()) + see};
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
