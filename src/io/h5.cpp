#include "io/h5.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

namespace {

// HDF5 1.10 flocks every file it opens, which conflicts with the lock quadmc takes on an
// output while writing it (workflow/output_file.hpp, OutputLock) and, worse, truncates a
// file before it finds the lock taken. HDF5 reads this variable once, when the library
// initialises, so it is set by a static initializer, before main and any HDF5 call.
[[maybe_unused]] const bool kHdf5LockingOff = [] {
  ::setenv("HDF5_USE_FILE_LOCKING", "FALSE", 1);
  return true;
}();

}  // namespace

namespace quadmc::h5 {

namespace {

// Call before any other HDF5 call: every API call clears the error stack.
[[noreturn]] void rethrow(const H5::Exception& e, const std::string& what) {
  const std::string detail = error_stack_detail();
  throw Error(what + ": " + e.getDetailMsg() +
              (detail.empty() ? "" : " (" + detail + ")"));
}

H5::DSetCreatPropList chunked(int rank, const hsize_t* chunk) {
  H5::DSetCreatPropList p;
  p.setChunk(rank, chunk);
  p.setShuffle();
  p.setDeflate(4);
  return p;
}

template <class T>
H5::DataSet write_1d(const H5::Group& g, const std::string& name,
                     const H5::PredType& type, const T* data, std::size_t n) {
  try {
    const hsize_t dims[1] = {static_cast<hsize_t>(n)};
    H5::DataSpace space(1, dims);
    H5::DataSet ds;
    if (n >= 64) {
      const hsize_t chunk[1] = {std::min<hsize_t>(dims[0], 65536)};
      ds = g.createDataSet(name, type, space, chunked(1, chunk));
    } else {
      ds = g.createDataSet(name, type, space);
    }
    if (n > 0) ds.write(data, type);
    return ds;
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write dataset '" + name + "'");
  }
}

}  // namespace

void silence_errors() { H5::Exception::dontPrint(); }

std::string error_stack_detail() {
  std::vector<std::string> descs;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
        if (e && e->desc && *e->desc)
          static_cast<std::vector<std::string>*>(data)->push_back(e->desc);
        return 0;
      },
      &descs);
  // A system call's failure says "..., errno = 28, error message = 'No space left on
  // device', ...": that is what a user needs.
  for (const std::string& d : descs) {
    const auto m = d.find("error message = '");
    if (m == std::string::npos) continue;
    const auto b = m + 17, e = d.find('\'', b);
    return d.substr(b, e == std::string::npos ? std::string::npos : e - b);
  }
  // Otherwise the innermost message, on one line.
  std::string out = descs.empty() ? "" : descs.back();
  for (char& c : out)
    if (c == '\n') c = ' ';
  return out;
}

std::string current_exception_message() {
  try {
    throw;
  } catch (const H5::Exception& e) {
    const std::string detail = error_stack_detail();
    return e.getDetailMsg() + (detail.empty() ? "" : " (" + detail + ")");
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown error";
  }
}

void File::flush() const {
  try {
    file_.flush(H5F_SCOPE_GLOBAL);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot flush '" + path_ + "'");
  }
}

File File::create(const std::string& path) {
  try {
    return File(H5::H5File(path, H5F_ACC_TRUNC), path);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot create HDF5 file '" + path + "'");
  }
}

File File::open(const std::string& path, bool writable) {
  try {
    return File(H5::H5File(path, writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY), path);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot open HDF5 file '" + path + "'");
  }
}

bool exists(const H5::Group& parent, const std::string& name) {
  try {
    return parent.nameExists(name);
  } catch (const H5::Exception&) {
    return false;
  }
}

H5::Group ensure_group(const H5::Group& parent, const std::string& path) {
  try {
    H5::Group g = parent;
    std::size_t start = 0;
    while (start < path.size()) {
      std::size_t end = path.find('/', start);
      if (end == std::string::npos) end = path.size();
      const std::string part = path.substr(start, end - start);
      if (!part.empty()) g = g.nameExists(part) ? g.openGroup(part) : g.createGroup(part);
      start = end + 1;
    }
    return g;
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot create group '" + path + "'");
  }
}

bool has_attr(const H5::H5Object& obj, const std::string& name) {
  try {
    return obj.attrExists(name);
  } catch (const H5::Exception&) {
    return false;
  }
}

namespace {

H5::Attribute fresh_attr(const H5::H5Object& obj, const std::string& name,
                         const H5::DataType& type) {
  if (obj.attrExists(name)) obj.removeAttr(name);
  return obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
}

}  // namespace

void set_attr(const H5::H5Object& obj, const std::string& name,
              const std::string& value) {
  try {
    const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
    fresh_attr(obj, name, type).write(type, value);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write attribute '" + name + "'");
  }
}

void set_attr(const H5::H5Object& obj, const std::string& name, double value) {
  try {
    fresh_attr(obj, name, H5::PredType::NATIVE_DOUBLE)
        .write(H5::PredType::NATIVE_DOUBLE, &value);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write attribute '" + name + "'");
  }
}

void set_attr(const H5::H5Object& obj, const std::string& name, std::uint64_t value) {
  try {
    fresh_attr(obj, name, H5::PredType::NATIVE_UINT64)
        .write(H5::PredType::NATIVE_UINT64, &value);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write attribute '" + name + "'");
  }
}

void set_attr(const H5::H5Object& obj, const std::string& name,
              const std::vector<std::uint64_t>& values) {
  try {
    const hsize_t n[1] = {values.size()};
    if (obj.attrExists(name)) obj.removeAttr(name);
    H5::Attribute a =
        obj.createAttribute(name, H5::PredType::NATIVE_UINT64, H5::DataSpace(1, n));
    if (!values.empty()) a.write(H5::PredType::NATIVE_UINT64, values.data());
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write attribute '" + name + "'");
  }
}

void set_attr(const H5::H5Object& obj, const std::string& name,
              const std::vector<std::string>& values) {
  try {
    const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
    const hsize_t n[1] = {values.size()};
    if (obj.attrExists(name)) obj.removeAttr(name);
    H5::Attribute a = obj.createAttribute(name, type, H5::DataSpace(1, n));
    std::vector<const char*> p;
    for (const auto& v : values) p.push_back(v.c_str());
    if (!p.empty()) a.write(type, p.data());
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write attribute '" + name + "'");
  }
}

void set_attr(const H5::H5Object& obj, const std::string& name, std::int64_t value) {
  try {
    fresh_attr(obj, name, H5::PredType::NATIVE_INT64)
        .write(H5::PredType::NATIVE_INT64, &value);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write attribute '" + name + "'");
  }
}

std::string get_attr_string(const H5::H5Object& obj, const std::string& name) {
  try {
    H5::Attribute a = obj.openAttribute(name);
    std::string s;
    a.read(a.getStrType(), s);
    return s;
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot read attribute '" + name + "'");
  }
}

std::vector<std::string> get_attr_strings(const H5::H5Object& obj, const std::string& name) {
  try {
    H5::Attribute a = obj.openAttribute(name);
    const H5::DataSpace sp = a.getSpace();
    const hssize_t n = sp.getSimpleExtentNpoints();
    if (sp.getSimpleExtentNdims() != 1 || n < 0 || n > (1 << 20))
      throw Error("attribute '" + name + "' is not a list of strings");
    const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
    std::vector<char*> p(static_cast<std::size_t>(n), nullptr);
    std::vector<std::string> out;
    if (n == 0) return out;
    a.read(type, p.data());
    for (char* c : p) out.emplace_back(c ? c : "");
    H5Dvlen_reclaim(type.getId(), sp.getId(), H5P_DEFAULT, p.data());
    return out;
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot read attribute '" + name + "'");
  }
}

double get_attr_double(const H5::H5Object& obj, const std::string& name) {
  try {
    double v = 0.0;
    obj.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
    return v;
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot read attribute '" + name + "'");
  }
}

std::uint64_t get_attr_uint64(const H5::H5Object& obj, const std::string& name) {
  try {
    std::uint64_t v = 0;
    obj.openAttribute(name).read(H5::PredType::NATIVE_UINT64, &v);
    return v;
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot read attribute '" + name + "'");
  }
}

H5::DataSet write_doubles(const H5::Group& g, const std::string& name, const double* data,
                          std::size_t rows, std::size_t cols) {
  if (cols == 0) return write_1d(g, name, H5::PredType::NATIVE_DOUBLE, data, rows);
  try {
    const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
    H5::DataSpace space(2, dims);
    H5::DataSet ds;
    if (rows * cols >= 64) {
      const hsize_t chunk[2] = {
          std::max<hsize_t>(1, std::min<hsize_t>(rows, 65536 / cols)), dims[1]};
      ds = g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, space, chunked(2, chunk));
    } else {
      ds = g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, space);
    }
    if (rows > 0) ds.write(data, H5::PredType::NATIVE_DOUBLE);
    return ds;
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write dataset '" + name + "'");
  }
}

H5::DataSet write_doubles(const H5::Group& g, const std::string& name,
                          const std::vector<double>& v) {
  return write_doubles(g, name, v.data(), v.size(), 0);
}

H5::DataSet write_uint8(const H5::Group& g, const std::string& name,
                        const std::vector<std::uint8_t>& v) {
  return write_1d(g, name, H5::PredType::NATIVE_UINT8, v.data(), v.size());
}

H5::DataSet write_uint64(const H5::Group& g, const std::string& name,
                         const std::vector<std::uint64_t>& v) {
  return write_1d(g, name, H5::PredType::NATIVE_UINT64, v.data(), v.size());
}

H5::DataSet write_scalar(const H5::Group& g, const std::string& name, double v) {
  try {
    H5::DataSet ds =
        g.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
    ds.write(&v, H5::PredType::NATIVE_DOUBLE);
    return ds;
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write dataset '" + name + "'");
  }
}

H5::DataSet write_scalar_uint8(const H5::Group& g, const std::string& name,
                               std::uint8_t v) {
  try {
    H5::DataSet ds =
        g.createDataSet(name, H5::PredType::NATIVE_UINT8, H5::DataSpace(H5S_SCALAR));
    ds.write(&v, H5::PredType::NATIVE_UINT8);
    return ds;
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write dataset '" + name + "'");
  }
}

std::size_t elements_to_read(const H5::DataSet& ds, const std::string& name,
                             std::size_t element_bytes, int max_rank) {
  const H5::DataSpace sp = ds.getSpace();
  const int rank = sp.getSimpleExtentNdims();
  if (rank < 0 || rank > max_rank)
    throw Error("dataset '" + name + "' has rank " + std::to_string(rank) +
                ", at most " + std::to_string(max_rank) +
                " expected: the file is damaged or not a quadmc file");
  const hssize_t n = sp.getSimpleExtentNpoints();
  const double bytes = static_cast<double>(n) * static_cast<double>(element_bytes);
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  const double memory = pages > 0 && page > 0 ? static_cast<double>(pages) * page : 64e9;
  if (n < 0 || bytes > memory)
    throw Error("dataset '" + name + "' claims " + std::to_string(n) + " elements (" +
                std::to_string(bytes / 1e9) + " GB), more than this machine's memory: " +
                "the file is damaged or not a quadmc file");
  return static_cast<std::size_t>(n);
}

namespace {

template <class T>
std::vector<T> read_all(const H5::Group& g, const std::string& name,
                        const H5::PredType& type, std::vector<hsize_t>* dims_out) {
  try {
    H5::DataSet ds = g.openDataSet(name);
    const std::size_t n = elements_to_read(ds, name, sizeof(T), H5S_MAX_RANK);
    H5::DataSpace sp = ds.getSpace();
    const int rank = sp.getSimpleExtentNdims();
    std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
    if (rank > 0) sp.getSimpleExtentDims(dims.data());
    std::vector<T> v(n);
    if (n > 0) ds.read(v.data(), type);
    if (dims_out) *dims_out = dims;
    return v;
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot read dataset '" + name + "'");
  }
}

}  // namespace

std::vector<double> read_doubles(const H5::Group& g, const std::string& name,
                                 std::vector<hsize_t>* dims) {
  return read_all<double>(g, name, H5::PredType::NATIVE_DOUBLE, dims);
}

std::vector<std::uint8_t> read_uint8(const H5::Group& g, const std::string& name) {
  return read_all<std::uint8_t>(g, name, H5::PredType::NATIVE_UINT8, nullptr);
}

std::vector<std::uint64_t> read_uint64(const H5::Group& g, const std::string& name) {
  return read_all<std::uint64_t>(g, name, H5::PredType::NATIVE_UINT64, nullptr);
}

std::vector<std::string> members(const H5::Group& g) {
  std::vector<std::string> out;
  try {
    const hsize_t n = g.getNumObjs();
    for (hsize_t i = 0; i < n; ++i) out.push_back(g.getObjnameByIdx(i));
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot list group");
  }
  return out;
}

H5::DataSet create_filled(const H5::Group& g, const std::string& name,
                          const H5::DataType& type, std::size_t rows, std::size_t cols,
                          const void* fill, std::size_t chunk_rows) {
  try {
    const int rank = cols == 0 ? 1 : 2;
    const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
    const hsize_t chunk[2] = {
        static_cast<hsize_t>(std::max<std::size_t>(1, std::min(rows, chunk_rows))),
        dims[1]};
    H5::DSetCreatPropList p;
    if (rows > 0) {
      p.setChunk(rank, chunk);
      p.setShuffle();
      p.setDeflate(4);
    }
    p.setFillValue(type, fill);
    p.setFillTime(H5D_FILL_TIME_ALLOC);
    return g.createDataSet(name, type, H5::DataSpace(rank, dims), p);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot create dataset '" + name + "'");
  }
}

void write_rows(const H5::DataSet& ds, const H5::DataType& type, std::size_t row0,
                std::size_t n, std::size_t cols, const void* data) {
  if (n == 0) return;
  try {
    const int rank = cols == 0 ? 1 : 2;
    H5::DataSpace fs = ds.getSpace();
    const hsize_t start[2] = {static_cast<hsize_t>(row0), 0};
    const hsize_t count[2] = {static_cast<hsize_t>(n), static_cast<hsize_t>(cols)};
    fs.selectHyperslab(H5S_SELECT_SET, count, start);
    H5::DataSpace ms(rank, count);
    ds.write(data, type, ms, fs);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write dataset rows");
  }
}

H5::DataSet create_filled_nd(const H5::Group& g, const std::string& name,
                             const H5::DataType& type, const std::vector<hsize_t>& dims,
                             const void* fill, const std::vector<hsize_t>& chunk,
                             bool compress) {
  try {
    H5::DSetCreatPropList p;
    bool empty = false;
    for (hsize_t d : dims) empty = empty || d == 0;
    if (!empty) {
      p.setChunk(static_cast<int>(chunk.size()), chunk.data());
      if (compress) {
        p.setShuffle();
        p.setDeflate(4);
      }
    }
    if (fill) {
      p.setFillValue(type, fill);
      p.setFillTime(H5D_FILL_TIME_ALLOC);
    }
    return g.createDataSet(name, type,
                           H5::DataSpace(static_cast<int>(dims.size()), dims.data()), p);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot create dataset '" + name + "'");
  }
}

void write_slab(const H5::DataSet& ds, const H5::DataType& type,
                const std::vector<hsize_t>& start, const std::vector<hsize_t>& count,
                const void* data) {
  try {
    for (hsize_t c : count)
      if (c == 0) return;
    H5::DataSpace fs = ds.getSpace();
    fs.selectHyperslab(H5S_SELECT_SET, count.data(), start.data());
    H5::DataSpace ms(static_cast<int>(count.size()), count.data());
    ds.write(data, type, ms, fs);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write dataset slab");
  }
}

H5::DataSet create_strings(const H5::Group& g, const std::string& name, std::size_t rows,
                           std::size_t chunk_rows) {
  try {
    const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
    const hsize_t dims[1] = {static_cast<hsize_t>(rows)};
    H5::DSetCreatPropList p;
    if (rows > 0) {
      const hsize_t chunk[1] = {
          static_cast<hsize_t>(std::max<std::size_t>(1, std::min(rows, chunk_rows)))};
      p.setChunk(1, chunk);
      p.setDeflate(4);
    }
    return g.createDataSet(name, type, H5::DataSpace(1, dims), p);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot create dataset '" + name + "'");
  }
}

void write_strings(const H5::DataSet& ds, std::size_t row0,
                   const std::vector<std::string>& v, std::size_t first, std::size_t n) {
  if (n == 0) return;
  try {
    std::vector<const char*> ptr(n);
    for (std::size_t k = 0; k < n; ++k) ptr[k] = v[first + k].c_str();
    const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
    H5::DataSpace fs = ds.getSpace();
    const hsize_t start[1] = {static_cast<hsize_t>(row0)};
    const hsize_t count[1] = {static_cast<hsize_t>(n)};
    fs.selectHyperslab(H5S_SELECT_SET, count, start);
    H5::DataSpace ms(1, count);
    ds.write(ptr.data(), type, ms, fs);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write strings");
  }
}

std::vector<std::string> read_strings(const H5::Group& g, const std::string& name) {
  try {
    H5::DataSet ds = g.openDataSet(name);
    hsize_t n = elements_to_read(ds, name, sizeof(char*) + sizeof(std::string), 1);
    std::vector<char*> ptr(static_cast<std::size_t>(n), nullptr);
    const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
    if (n > 0) ds.read(ptr.data(), type);
    std::vector<std::string> out(static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (ptr[k]) out[k] = ptr[k];
    }
    if (n > 0) {
      H5::DataSpace ms(1, &n);
      H5Dvlen_reclaim(type.getId(), ms.getId(), H5P_DEFAULT, ptr.data());
    }
    return out;
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot read dataset '" + name + "'");
  }
}

void remove_if_exists(const H5::Group& g, const std::string& name) {
  try {
    if (g.nameExists(name)) g.unlink(name);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot remove '" + name + "'");
  }
}

ExtendibleDataset ExtendibleDataset::create(const H5::Group& g, const std::string& name,
                                            const H5::PredType& type, std::size_t cols,
                                            std::size_t chunk_rows) {
  try {
    ExtendibleDataset d;
    d.type_ = type;
    d.cols_ = cols;
    const int rank = cols == 0 ? 1 : 2;
    const hsize_t dims[2] = {0, static_cast<hsize_t>(cols)};
    const hsize_t maxdims[2] = {H5S_UNLIMITED, static_cast<hsize_t>(cols)};
    const hsize_t chunk[2] = {static_cast<hsize_t>(std::max<std::size_t>(1, chunk_rows)),
                              static_cast<hsize_t>(cols)};
    H5::DataSpace space(rank, dims, maxdims);
    d.ds_ = g.createDataSet(name, type, space, chunked(rank, chunk));
    return d;
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot create dataset '" + name + "'");
  }
}

ExtendibleDataset ExtendibleDataset::open(const H5::Group& g, const std::string& name,
                                          const H5::PredType& type) {
  try {
    ExtendibleDataset d;
    d.type_ = type;
    d.ds_ = g.openDataSet(name);
    H5::DataSpace sp = d.ds_.getSpace();
    hsize_t dims[2] = {0, 0};
    const int rank = sp.getSimpleExtentNdims();
    if (rank < 1 || rank > 2)  // the dims array holds two: a damaged rank must not overrun it
      throw Error("dataset '" + name + "' has rank " + std::to_string(rank) +
                  ", 1 or 2 expected: the file is damaged or not a quadmc file");
    sp.getSimpleExtentDims(dims);
    d.cols_ = rank == 2 ? static_cast<std::size_t>(dims[1]) : 0;
    return d;
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot open dataset '" + name + "'");
  }
}

std::size_t ExtendibleDataset::rows() const {
  try {
    hsize_t dims[2] = {0, 0};
    const H5::DataSpace sp = ds_.getSpace();
    if (sp.getSimpleExtentNdims() < 1 || sp.getSimpleExtentNdims() > 2)
      throw Error("a dataset's rank changed: the file is damaged");
    sp.getSimpleExtentDims(dims);
    return static_cast<std::size_t>(dims[0]);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot query dataset");
  }
}

void ExtendibleDataset::write(std::size_t row0, std::size_t rows, const void* data) {
  if (rows == 0) return;
  try {
    const int rank = cols_ == 0 ? 1 : 2;
    const std::size_t need = row0 + rows;
    if (need > this->rows()) {
      const hsize_t size[2] = {static_cast<hsize_t>(need), static_cast<hsize_t>(cols_)};
      ds_.extend(size);
    }
    H5::DataSpace file_space = ds_.getSpace();
    const hsize_t start[2] = {static_cast<hsize_t>(row0), 0};
    const hsize_t count[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols_)};
    file_space.selectHyperslab(H5S_SELECT_SET, count, start);
    H5::DataSpace mem_space(rank, count);
    ds_.write(data, type_, mem_space, file_space);
  } catch (const H5::Exception& e) {
    rethrow(e, "cannot write dataset rows");
  }
}

}  // namespace quadmc::h5
