#include <ctime>

#include "io/provenance_attrs.hpp"
#include "quadmc/build_info.hpp"
#include "quadmc/math/simd.hpp"

namespace quadmc {

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void write_provenance(const H5::H5Object& obj, const Provenance& p) {
  h5::set_attr(obj, "quadmc_version", std::string(kVersion));
  h5::set_attr(obj, "git_commit", std::string(kGitCommit));
  // The FMA paths and the baseline path differ in the last bits (math/simd.hpp).
  h5::set_attr(obj, "vector_math", std::string(simd::describe()));
  h5::set_attr(obj, "created_utc", utc_now_iso8601());
  h5::set_attr(obj, "command_line", p.command_line);
  h5::set_attr(obj, "config", p.config);
  if (!p.design_sha1.empty()) h5::set_attr(obj, "design_sha1", p.design_sha1);
}

}  // namespace quadmc
