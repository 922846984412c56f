#include "cli_common.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>


namespace quadmc::cli {

std::string joined_command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    if (i) s += ' ';
    const std::string a = argv[i];
    const bool quote = a.find_first_of(" \t\"'") != std::string::npos || a.empty();
    s += quote ? "'" + a + "'" : a;
  }
  return s;
}

bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

void check_writable(const std::string& path) {
  std::string dir = ".";
  const auto slash = path.rfind('/');
  if (slash != std::string::npos) dir = slash == 0 ? "/" : path.substr(0, slash);
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw CliError{kExitOutput,
                   "cannot write '" + path + "': directory '" + dir + "' does not exist"};
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw CliError{kExitOutput, "cannot write '" + path + "': directory '" + dir +
                                    "' is not writable"};
  }
  if (file_exists(path) && ::access(path.c_str(), W_OK) != 0) {
    throw CliError{kExitOutput, "cannot write '" + path + "': file is not writable"};
  }
}

void print_error(const std::string& cmd, const std::string& msg) {
  std::cerr << "quadmc " << cmd << ": error: " << msg << std::endl;
}

}  // namespace quadmc::cli
