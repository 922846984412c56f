#include "quadmc/workflow/output_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include "quadmc/workflow/errors.hpp"

namespace quadmc {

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
    throw OutputError("cannot write '" + path + "': directory '" + dir +
                      "' does not exist");
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw OutputError("cannot write '" + path + "': directory '" + dir +
                      "' is not writable");
  }
  if (file_exists(path) && ::access(path.c_str(), W_OK) != 0) {
    throw OutputError("cannot write '" + path + "': file is not writable");
  }
}

std::string default_output_path(const std::string& stem) {
  ::mkdir("results", 0755);
  return "results/" + stem + ".h5";
}

}  // namespace quadmc
