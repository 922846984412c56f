#pragma once
// SHA-256 (FIPS 180-4) of a byte string or a file: the identity of a plug-in's shared
// object in provenance, --resume and merge (docs/plugins.md).

#include <cstddef>
#include <string>

namespace quadmc {

/// Lower-case hex SHA-256 of `n` bytes at `data`.
std::string sha256_hex(const void* data, std::size_t n);
/// Lower-case hex SHA-256 of a file's bytes; throws std::runtime_error naming the file
/// and the system's reason when it cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace quadmc
