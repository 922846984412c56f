#pragma once
// Damaged study files (issue 38.9). HDF5 itself crashes on some damaged files (a corrupted
// global heap: SIGSEGV in H5HG_read while reading the variable-length message strings),
// which no check in quadmc's readers can prevent. probe_readable() reads every object of
// the file -- every attribute and every dataset, the variable-length strings included --
// in a forked child first: when the child dies by a signal (or hangs), the file is
// refused with ConfigError (exit 2) naming it, instead of the command crashing; when the
// child ends normally the caller reads the file for real (and reports its own errors).

#include <string>

namespace quadmc {

/// Throws ConfigError "'path' is damaged: ..." when reading all of it crashes or hangs
/// (more than `timeout_s` seconds) the HDF5 library in a child process; returns
/// otherwise, also when the child met an ordinary error (the real read reports it).
/// Call before any thread or open HDF5 handle of the caller's (it forks).
void probe_readable(const std::string& path, unsigned timeout_s = 120);

}  // namespace quadmc
