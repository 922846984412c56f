#pragma once
/// @file
/// Small RAII layer over the HDF5 C++ API: files, groups, attributes and (chunked,
/// deflate-compressed) datasets of doubles and integers. HDF5 errors become
/// quadmc::h5::Error (std::runtime_error) with the HDF5 detail message.
/// Not thread safe (the Debian HDF5 build is not thread safe): use from one thread.

#include <H5Cpp.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadmc::h5 {

/// Any HDF5 failure.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Silences HDF5's automatic error stack printing (call once at start-up).
void silence_errors();

/// The innermost messages of HDF5's current error stack, e.g. "file write failed: ...
/// errno = 28, error message = 'No space left on device'" ("" when empty).
std::string error_stack_detail();

/// Message of the exception in flight, for any type the HDF5 C++ API or quadmc throws
/// (H5::Exception does not derive from std::exception): its text plus the HDF5 detail.
/// Call only inside a catch block.
std::string current_exception_message();

/// An open HDF5 file (closed on destruction).
class File {
 public:
  /// Creates (truncating) a file; throws Error.
  static File create(const std::string& path);
  /// Opens an existing file read-only or read-write; throws Error.
  static File open(const std::string& path, bool writable);
  H5::Group root() const { return file_.openGroup("/"); }
  /// Writes everything to disk; throws Error (e.g. the disk is full).
  void flush() const;
  H5::H5File& raw() { return file_; }
  const std::string& path() const { return path_; }

 private:
  File(H5::H5File f, std::string path) : file_(std::move(f)), path_(std::move(path)) {}
  H5::H5File file_;
  std::string path_;
};

/// Opens or creates the group at `path` (slash-separated, relative to parent).
H5::Group ensure_group(const H5::Group& parent, const std::string& path);
/// True if a link `name` exists under parent.
bool exists(const H5::Group& parent, const std::string& name);

/// Attributes (overwritten when present).
void set_attr(const H5::H5Object& obj, const std::string& name, const std::string& value);
void set_attr(const H5::H5Object& obj, const std::string& name, double value);
void set_attr(const H5::H5Object& obj, const std::string& name, std::uint64_t value);
void set_attr(const H5::H5Object& obj, const std::string& name, std::int64_t value);
/// A one-dimensional uint64 attribute.
void set_attr(const H5::H5Object& obj, const std::string& name,
              const std::vector<std::uint64_t>& values);
/// A one-dimensional attribute of variable-length strings.
void set_attr(const H5::H5Object& obj, const std::string& name,
              const std::vector<std::string>& values);
std::string get_attr_string(const H5::H5Object& obj, const std::string& name);
/// A one-dimensional attribute of variable-length strings (as set_attr writes it).
std::vector<std::string> get_attr_strings(const H5::H5Object& obj, const std::string& name);
double get_attr_double(const H5::H5Object& obj, const std::string& name);
std::uint64_t get_attr_uint64(const H5::H5Object& obj, const std::string& name);
bool has_attr(const H5::H5Object& obj, const std::string& name);

/// Writes a dataset of rows x cols doubles (cols = 0: 1-D of length rows), chunked and
/// deflate-compressed when large enough. Replaces nothing: the name must be new.
H5::DataSet write_doubles(const H5::Group& g, const std::string& name, const double* data,
                          std::size_t rows, std::size_t cols = 0);
H5::DataSet write_doubles(const H5::Group& g, const std::string& name,
                          const std::vector<double>& v);
/// 1-D unsigned datasets.
H5::DataSet write_uint8(const H5::Group& g, const std::string& name,
                        const std::vector<std::uint8_t>& v);
H5::DataSet write_uint64(const H5::Group& g, const std::string& name,
                         const std::vector<std::uint64_t>& v);
/// Scalar datasets.
H5::DataSet write_scalar(const H5::Group& g, const std::string& name, double v);
H5::DataSet write_scalar_uint8(const H5::Group& g, const std::string& name,
                               std::uint8_t v);

/// The number of elements of dataset `ds` (named `name` in messages) to be read into
/// memory of `element_bytes` each. Throws Error when its rank exceeds `max_rank` or its
/// elements would need more than this machine's physical memory: a damaged extent (or
/// not a quadmc file), refused before anything is allocated.
std::size_t elements_to_read(const H5::DataSet& ds, const std::string& name,
                             std::size_t element_bytes, int max_rank);

/// Creates a chunked, compressed dataset of rows x cols (cols = 0: 1-D) elements of
/// `type`, every element initialised to `*fill` (so unwritten rows read as the fill).
H5::DataSet create_filled(const H5::Group& g, const std::string& name,
                          const H5::DataType& type, std::size_t rows, std::size_t cols,
                          const void* fill, std::size_t chunk_rows);
/// Writes rows [row0, row0 + n) of a dataset created by create_filled.
void write_rows(const H5::DataSet& ds, const H5::DataType& type, std::size_t row0,
                std::size_t n, std::size_t cols, const void* data);
/// N-dimensional versions: dims of the dataset; chunk along the first dimension(s).
/// `compress` = false leaves out shuffle + deflate (for data that does not compress, such
/// as sampled values: deflate would cost more time than it saves space).
H5::DataSet create_filled_nd(const H5::Group& g, const std::string& name,
                             const H5::DataType& type, const std::vector<hsize_t>& dims,
                             const void* fill, const std::vector<hsize_t>& chunk,
                             bool compress = true);
/// Writes the hyperslab [start, start + count) from contiguous memory.
void write_slab(const H5::DataSet& ds, const H5::DataType& type,
                const std::vector<hsize_t>& start, const std::vector<hsize_t>& count,
                const void* data);
/// Variable-length string datasets (1-D).
H5::DataSet create_strings(const H5::Group& g, const std::string& name, std::size_t rows,
                           std::size_t chunk_rows);
void write_strings(const H5::DataSet& ds, std::size_t row0,
                   const std::vector<std::string>& v, std::size_t first, std::size_t n);
std::vector<std::string> read_strings(const H5::Group& g, const std::string& name);
/// Deletes a link if present.
void remove_if_exists(const H5::Group& g, const std::string& name);

/// Reads a dataset of doubles (any rank); dims receives its shape.
std::vector<double> read_doubles(const H5::Group& g, const std::string& name,
                                 std::vector<hsize_t>* dims = nullptr);
std::vector<std::uint8_t> read_uint8(const H5::Group& g, const std::string& name);
std::vector<std::uint64_t> read_uint64(const H5::Group& g, const std::string& name);
/// Names of the members of a group, in creation (or name) order.
std::vector<std::string> members(const H5::Group& g);

/// A 1-D or 2-D dataset that grows along its first dimension (chunked, compressed);
/// used to write results incrementally so a crash loses at most the last chunk.
class ExtendibleDataset {
 public:
  ExtendibleDataset() = default;
  /// Creates `name` with `cols` columns (0: 1-D) of type `type`.
  static ExtendibleDataset create(const H5::Group& g, const std::string& name,
                                  const H5::PredType& type, std::size_t cols,
                                  std::size_t chunk_rows);
  /// Opens an existing one.
  static ExtendibleDataset open(const H5::Group& g, const std::string& name,
                                const H5::PredType& type);
  /// Writes rows [row0, row0 + rows) (extending the dataset if needed).
  void write(std::size_t row0, std::size_t rows, const void* data);
  std::size_t rows() const;
  std::size_t cols() const { return cols_; }
  H5::DataSet& dataset() { return ds_; }

 private:
  H5::DataSet ds_;
  H5::PredType type_{H5::PredType::NATIVE_DOUBLE};
  std::size_t cols_{0};
};

}  // namespace quadmc::h5
