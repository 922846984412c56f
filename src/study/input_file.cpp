#include "input_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "quadmc/study/parameters.hpp"

namespace quadmc {

std::string read_input_file(const std::string& path, const std::string& label,
                            std::size_t limit) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw ConfigError(label + " is a directory, not a file");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw ConfigError("cannot read " + label + ": " + std::strerror(errno));
  std::string bytes;
  char buf[65536];
  std::size_t got = 0;
  bool too_large = false;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) {
    if (bytes.size() + got > limit) {
      too_large = true;
      break;
    }
    bytes.append(buf, got);
  }
  const bool bad = !too_large && std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (too_large)
    throw ConfigError(label + " is larger than " + std::to_string(limit >> 20) +
                      " MiB, the most quadmc reads of such a file: not a " +
                      (limit == kMaxConfigBytes ? "config" : "design") + " file?");
  if (bad) throw ConfigError("cannot read " + label + ": " + std::strerror(err));
  return bytes;
}

}  // namespace quadmc
