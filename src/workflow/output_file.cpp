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
  // What is there is replaced only if it is a regular file: a directory would be found
  // only at the final rename, after all the work; a link or a device node would be
  // replaced by a regular file (issue 38.6, 38.13).
  struct stat lt {};
  if (::lstat(path.c_str(), &lt) == 0) {
    if (S_ISDIR(lt.st_mode))
      throw OutputError("cannot write '" + path + "': it is a directory");
    if (S_ISLNK(lt.st_mode))
      throw OutputError("cannot write '" + path +
                        "': it is a symbolic link (give the file it points to)");
    if (!S_ISREG(lt.st_mode))
      throw OutputError("cannot write '" + path +
                        "': it is not a regular file (a device, FIFO or socket)");
  }
  if (file_exists(path) && ::access(path.c_str(), W_OK) != 0) {
    throw OutputError("cannot write '" + path + "': file is not writable");
  }
}

void check_output_apart(const std::string& option, const std::string& path,
                        const std::vector<NamedPath>& others) {
  if (path.empty()) return;
  std::error_code ec;
  const auto norm = [&](const std::string& p) {
    const auto c = std::filesystem::weakly_canonical(p, ec);
    return ec ? std::filesystem::path(p).lexically_normal() : c;
  };
  const std::string tmp = partial_path(path);
  for (const NamedPath& o : others) {
    if (o.path.empty()) continue;
    if (same_file(path, o.path) || norm(path) == norm(o.path))
      throw ConfigError(option + " '" + path + "' is " + o.what + " '" + o.path +
                        "': give another file name");
    if (same_file(tmp, o.path) || norm(tmp) == norm(o.path))
      throw ConfigError(option + " '" + path + "' is written through its temporary '" +
                        tmp + "', which is " + o.what + " '" + o.path +
                        "': give another file name");
  }
  check_writable(path);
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
  // Created exclusively when new; an existing one is opened without following a link
  // and must be a regular file of one name: a symbolic or hard link planted under this
  // name would make quadmc write another file (issue 38.1, 38.2).
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ >= 0) {
    created_ = true;
  } else if (errno == EEXIST) {
    fd_ = ::open(path.c_str(), O_RDWR | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0 && errno == ELOOP)
      throw OutputError("'" + path +
                        "' is a symbolic link, not a file quadmc made: quadmc does not "
                        "write through a link; remove it");
  }
  if (fd_ < 0) throw OutputError("cannot write '" + path + "': " + std::strerror(errno));
  struct stat st {};
  std::string refused;
  if (::fstat(fd_, &st) != 0) {
    refused = std::string("cannot check it: ") + std::strerror(errno);
  } else if (!S_ISREG(st.st_mode)) {
    refused = "it is not a regular file (a device, FIFO, socket or directory)";
  } else if (st.st_nlink != 1) {
    refused = "it has " + std::to_string(st.st_nlink) +
              " hard links: writing it would change the other names too; remove it";
  }
  if (!refused.empty()) {
    ::close(fd_);
    fd_ = -1;
    throw OutputError("'" + path + "' is not a file quadmc can write: " + refused);
  }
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
