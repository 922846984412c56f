#pragma once
// Test helper: the raw content of every dataset of an HDF5 file (attributes ignored:
// they hold timestamps and timings), for "bit-identical datasets" assertions.

#include <H5Cpp.h>

#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadmc::test {

namespace detail {

inline bool has_variable_string(const H5::CompType& t) {
  for (int i = 0; i < t.getNmembers(); ++i) {
    if (t.getMemberClass(static_cast<unsigned>(i)) == H5T_STRING &&
        t.getMemberStrType(static_cast<unsigned>(i)).isVariableStr())
      return true;
  }
  return false;
}

// Width of the fixed strings that variable-length names replaced (quadmc 0.1's summary
// metric names): a compound's variable-length string member is digested as its text
// NUL-padded to this width, so a digest compares content across the change of string
// representation. A longer string fails the digest rather than being cut.
constexpr std::size_t kDigestStringWidth = 40;

// A compound with variable-length strings, element by element, member by member: raw
// bytes of each fixed-size member, padded text of each string.
inline std::string compound_bytes(const H5::DataSet& ds, std::size_t n) {
  const H5::CompType t = ds.getCompType();
  std::vector<std::string> columns;
  std::vector<std::size_t> widths;
  for (int i = 0; i < t.getNmembers(); ++i) {
    const unsigned u = static_cast<unsigned>(i);
    const std::string name = t.getMemberName(u);
    const bool vstr =
        t.getMemberClass(u) == H5T_STRING && t.getMemberStrType(u).isVariableStr();
    std::string col;
    if (vstr) {
      const H5::StrType st(H5::PredType::C_S1, H5T_VARIABLE);
      H5::CompType one(sizeof(char*));
      one.insertMember(name, 0, st);
      std::vector<char*> p(n, nullptr);
      if (n > 0) ds.read(p.data(), one);
      for (char* c : p) {
        std::string text = c ? c : "";
        std::free(c);
        if (text.size() >= kDigestStringWidth)
          throw std::runtime_error("digest: string '" + text + "' is too long");
        text.resize(kDigestStringWidth, '\0');
        col += text;
      }
      widths.push_back(kDigestStringWidth);
    } else {
      const H5::DataType mt = t.getMemberDataType(u);
      H5::CompType one(mt.getSize());
      one.insertMember(name, 0, mt);
      col.resize(n * mt.getSize());
      if (n > 0) ds.read(col.data(), one);
      widths.push_back(mt.getSize());
    }
    columns.push_back(std::move(col));
  }
  std::string bytes;
  for (std::size_t e = 0; e < n; ++e)
    for (std::size_t c = 0; c < columns.size(); ++c)
      bytes += columns[c].substr(e * widths[c], widths[c]);
  return bytes;
}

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
      } else if (t.getClass() == H5T_COMPOUND && has_variable_string(ds.getCompType())) {
        bytes = compound_bytes(ds, static_cast<std::size_t>(npts));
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
