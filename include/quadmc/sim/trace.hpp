#pragma once
/// @file
/// Time-series recorder for traced simulations (`simulate`, and the `study.traces`
/// samples of a study). Columns are declared before the run and reserved, so recording a
/// row does not allocate inside the time-step loop.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace quadmc {

/// One named column of an n x width table (row-major).
struct TraceColumn {
  std::string name;  ///< dataset name, e.g. "position"
  int width{1};      ///< values per row
  std::string unit;  ///< unit string stored as an HDF5 attribute
  std::vector<double> data;
};

/// A set of columns filled row by row.
class Trace {
 public:
  /// Declares a column; returns its id. Call before reserve().
  int add_column(std::string name, int width, std::string unit);
  /// Reserves room for `rows` rows in every column.
  void reserve(std::size_t rows);
  /// Appends `width` values to column id (one row of that column).
  void put(int id, const double* values) {
    TraceColumn& c = columns_[static_cast<std::size_t>(id)];
    c.data.insert(c.data.end(), values, values + c.width);
  }
  void put(int id, double value) { put(id, &value); }
  template <int N>
  void put(int id, const Eigen::Matrix<double, N, 1>& v) {
    put(id, v.data());
  }
  /// Number of complete rows (of the first column).
  std::size_t rows() const;
  const std::vector<TraceColumn>& columns() const { return columns_; }
  /// Column by name, nullptr if absent.
  const TraceColumn* find(const std::string& name) const;
  /// Decimation: record every `stride`-th control sample (>= 1).
  int stride{1};

 private:
  std::vector<TraceColumn> columns_;
};

}  // namespace quadmc
