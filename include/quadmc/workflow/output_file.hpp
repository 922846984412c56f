#pragma once
/// @file
/// Checks on output paths shared by every command that writes a file.

#include <string>

namespace quadmc {

/// True if a file (or anything else) exists at path.
bool file_exists(const std::string& path);

/// Checks that `path` can be created (its directory exists and is writable, an existing
/// file is writable) without leaving anything behind; throws OutputError naming it.
void check_writable(const std::string& path);

/// `results/<stem>.h5`, the default output of the study commands; creates the
/// `results` folder if needed.
std::string default_output_path(const std::string& stem);

/// The name an output is written under until it is complete: `<path>.partial`.
std::string partial_path(const std::string& path);

/// True when the two paths name the same existing file (links and `./` included).
bool same_file(const std::string& a, const std::string& b);

/// An exclusive advisory lock (flock) on an output being written: opens `path` (creating
/// an empty file if there is none) and locks it without waiting. A second writer gets
/// OutputError "'path' is in use by pid N". Released at destruction. HDF5's own file
/// locking is disabled in this process (it would conflict with this lock); readers use
/// check_not_being_written().
class OutputLock {
 public:
  explicit OutputLock(const std::string& path);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  /// Whether the constructor created the (empty) file.
  bool created() const { return created_; }

 private:
  int fd_{-1};
  bool created_{false};
};

/// Pid of the process holding a flock on `path` (from /proc/locks), 0 when none.
long lock_holder(const std::string& path);

/// Throws ConfigError when a writer holds the lock on `path` ("... is in use by pid N:
/// the study is still being written").
void check_not_being_written(const std::string& path);

}  // namespace quadmc
