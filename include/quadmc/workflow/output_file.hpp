#pragma once
/// @file
/// Checks on output paths shared by every command that writes a file.

#include <string>
#include <vector>

namespace quadmc {

/// True if a file (or anything else) exists at path.
bool file_exists(const std::string& path);

/// Checks that `path` can be created (its directory exists and is writable, an existing
/// file is a writable regular file: not a directory, a symbolic link or a device) without
/// leaving anything behind; throws OutputError naming it.
void check_writable(const std::string& path);

/// A named file of a command: what it is ("the study file", "--out") and its path.
struct NamedPath {
  std::string what, path;
};

/// Refuses (ConfigError, exit 2) an output `path` given with `option` when it, or its
/// temporary partial_path(path), is the same file as one of `others` (the command's inputs
/// and its other outputs): the same existing file (links included) or the same normalised
/// path. Empty paths are skipped.
/// Then check_writable(path). Called before anything is read or written.
void check_output_apart(const std::string& option, const std::string& path,
                        const std::vector<NamedPath>& others);

/// `results/<stem>.h5`, the default output of the study commands; creates the
/// `results` folder if needed.
std::string default_output_path(const std::string& stem);

/// The name an output is written under until it is complete: `<path>.partial`.
std::string partial_path(const std::string& path);

/// True when the two paths name the same existing file (links and `./` included).
bool same_file(const std::string& a, const std::string& b);

/// An exclusive advisory lock (flock) on an output being written: opens `path` (creating
/// an empty file exclusively if there is none; an existing one without following a
/// symbolic link, and only if it is a regular file with no other hard link: OutputError
/// otherwise) and locks it without waiting. A second writer gets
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
