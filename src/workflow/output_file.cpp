#include "quadmc/workflow/output_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "quadmc/study/parameters.hpp"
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

std::string partial_path(const std::string& path) { return path + ".partial"; }

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec) && !ec;
}

long lock_holder(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return 0;
  // Lines "1: FLOCK  ADVISORY  WRITE 1234 08:01:5678 0 EOF": pid, major:minor:inode.
  std::ifstream in("/proc/locks");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string id, kind, mode, access, dev;
    long pid = 0;
    if (!(ls >> id >> kind)) continue;
    if (kind == "->") ls >> kind;  // a waiting lock
    if (!(ls >> mode >> access >> pid >> dev) || kind != "FLOCK") continue;
    unsigned maj = 0, min = 0;
    unsigned long ino = 0;
    if (std::sscanf(dev.c_str(), "%x:%x:%lu", &maj, &min, &ino) != 3) continue;
    if (ino == st.st_ino && maj == major(st.st_dev) && min == minor(st.st_dev))
      return pid;
  }
  return 0;
}

OutputLock::OutputLock(const std::string& path) {
  created_ = !file_exists(path);
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError("cannot write '" + path + "': " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK)
      throw OutputError("cannot lock '" + path + "': " + std::strerror(err));
    const long pid = lock_holder(path);
    throw OutputError("'" + path + "' is in use" +
                      (pid > 0 ? " by pid " + std::to_string(pid) : std::string()) +
                      ": another quadmc process is writing it");
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

void check_not_being_written(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // the reader will say what is wrong
  const bool locked = ::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  ::close(fd);
  if (!locked) return;
  const long pid = lock_holder(path);
  throw ConfigError("'" + path + "' is in use" +
                    (pid > 0 ? " by pid " + std::to_string(pid) : std::string()) +
                    ": the study is still being written; wait for it to finish");
}

}  // namespace quadmc
