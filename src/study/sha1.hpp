#pragma once
// SHA-1 (FIPS 180-4 §6.1) of a byte string: the identity of a [sample] design file
// (root attribute design_sha1, compared by --resume, merge and diff). quadmc's own, in
// place of Boost's boost::uuids::detail::sha1 (a detail namespace, whose digest type
// changed in Boost 1.86).

#include <cstddef>
#include <string>

namespace quadmc {

/// Lower-case hex SHA-1 of `n` bytes at `data`.
std::string sha1_hex(const void* data, std::size_t n);

}  // namespace quadmc
