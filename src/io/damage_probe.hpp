#pragma once
// Damaged study files (issue 38.9). HDF5 itself crashes on some damaged files (a corrupted
// global heap: SIGSEGV in H5HG_read while reading the variable-length message strings),
// which no check in quadmc's readers can prevent. probe_readable() reads the file in a
// forked child first -- walking the links itself, so a link it cannot open does not hide
// the objects behind it -- every attribute, every dataset with variable-length parts (in
// slabs of bounded memory) and every fixed-size dataset up to 16 MB -- and when the child
// dies by a signal the file is refused with ConfigError (exit 2) naming it, instead of
// the command crashing. A compact dataset storing fewer bytes than its shape needs (HDF5
// then over-reads its own buffer) is refused the same way, as is a child that ends with a
// sanitizer's report, and a child that outlasts its time limit (`timeout_s` plus one
// second per MB: HDF5 looping on a damaged heap). When the child ends normally, the
// caller reads the file for real and reports its own errors.

#include <string>

namespace quadmc {

/// Throws ConfigError "'path' is damaged: ..." when reading it crashes the HDF5 library in
/// a child process or does not end within `timeout_s` seconds plus one per MB of the
/// file; returns when the child ended (an ordinary error too: the real read reports it).
/// Call before any thread or open HDF5 handle of the caller's (it forks).
void probe_readable(const std::string& path, unsigned timeout_s = 30);

}  // namespace quadmc
