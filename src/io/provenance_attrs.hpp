#pragma once
// The provenance root attributes of a result file (internal: HDF5 types).

#include "io/h5.hpp"
#include "quadmc/io/provenance.hpp"

namespace quadmc {

/// Writes quadmc_version, git_commit, created_utc, command_line, config and, when set,
/// design_sha1 on `obj`.
void write_provenance(const H5::H5Object& obj, const Provenance& p);

}  // namespace quadmc
