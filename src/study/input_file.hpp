#pragma once
// The one rule for the text inputs quadmc reads (a config file, a design CSV): a
// directory is refused, and at most `limit` bytes are read from a file or a stream; a
// longer input is refused naming the limit, so `/dev/zero` or a runaway file cannot take
// the memory (issue 38.10). HDF5 study files are read by HDF5 and have no such limit.

#include <cstddef>
#include <string>

namespace quadmc {

/// Largest config file read [bytes]: 16 MiB (a config is a few kB).
inline constexpr std::size_t kMaxConfigBytes = std::size_t{16} << 20;
/// Largest design file read [bytes]: 1 GiB (about 10^7 rows of ten columns).
inline constexpr std::size_t kMaxDesignBytes = std::size_t{1} << 30;

/// The bytes of `path`; ConfigError naming `label` (e.g. "config file 'a.ini'") when it
/// is a directory, cannot be read (with the system's reason) or holds more than `limit`
/// bytes.
std::string read_input_file(const std::string& path, const std::string& label,
                            std::size_t limit);

}  // namespace quadmc
