#pragma once
// Test helper: the raw content of every dataset of an HDF5 file (attributes ignored:
// they hold timestamps and timings), for "bit-identical datasets" assertions.

#include <H5Cpp.h>

#include <map>
#include <string>
#include <vector>

namespace quadmc::test {

namespace detail {

inline void digest_group(const H5::Group& g, const std::string& prefix,
                         std::map<std::string, std::string>& out) {
  const hsize_t n = g.getNumObjs();
  for (hsize_t i = 0; i < n; ++i) {
    const std::string name = g.getObjnameByIdx(i);
    const std::string path = prefix + "/" + name;
    const H5G_obj_t type = g.getObjTypeByIdx(i);
    if (type == H5G_GROUP) {
      digest_group(g.openGroup(name), path, out);
    } else if (type == H5G_DATASET) {
      H5::DataSet ds = g.openDataSet(name);
      H5::DataType t = ds.getDataType();
      const hssize_t npts = ds.getSpace().getSimpleExtentNpoints();
      std::string bytes;
      if (t.getClass() == H5T_STRING && H5Tis_variable_str(t.getId()) > 0) {
        std::vector<char*> p(static_cast<std::size_t>(npts), nullptr);
        const H5::StrType st(H5::PredType::C_S1, H5T_VARIABLE);
        if (npts > 0) ds.read(p.data(), st);
        for (char* s : p) {
          bytes += s ? s : "";
          bytes += '\0';
          std::free(s);
        }
      } else {
        bytes.resize(static_cast<std::size_t>(npts) * t.getSize());
        if (npts > 0) ds.read(bytes.data(), t);
      }
      out[path] = bytes;
    }
  }
}

}  // namespace detail

/// Dataset path -> raw bytes (variable-length strings concatenated with NULs).
inline std::map<std::string, std::string> dataset_digest(const std::string& file,
                                                         const std::string& under = "") {
  H5::H5File f(file, H5F_ACC_RDONLY);
  std::map<std::string, std::string> out;
  detail::digest_group(under.empty() ? f.openGroup("/") : f.openGroup(under), under, out);
  return out;
}

/// Names of datasets that differ between two digests (missing on either side included).
inline std::vector<std::string> differing(const std::map<std::string, std::string>& a,
                                          const std::map<std::string, std::string>& b) {
  std::vector<std::string> d;
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    if (it == b.end() || it->second != v) d.push_back(k);
  }
  for (const auto& [k, v] : b)
    if (!a.count(k)) d.push_back(k);
  return d;
}

}  // namespace quadmc::test
