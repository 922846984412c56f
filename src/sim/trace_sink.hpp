#pragma once
// The traces of one closed-loop run's lanes (docs/design.md, "Closed loop"): columns are
// declared on every traced lane's Trace (the same ids: the lanes share the settings that
// decide the columns), and a row is recorded for the lanes that are live at that sample,
// lane i's values (the lane of a batch, or a function of the lane's double values, such
// as its Euler angles) going to trace i. For double (one lane) it is the Trace itself.

#include <Eigen/Core>
#include <array>
#include <string>
#include <type_traits>

#include "lanes.hpp"
#include "quadmc/math/scalar.hpp"
#include "quadmc/sim/trace.hpp"

namespace quadmc {

template <class S>
class TraceSink {
 public:
  static constexpr int kWidth = qm::width<S>;
  explicit TraceSink(const std::array<Trace*, kWidth>& traces) : traces_(traces) {
    for (Trace* t : traces_) any_ = any_ || t != nullptr;
  }
  /// Some lane is traced.
  bool any() const { return any_; }
  /// Decimation of the traced lanes (the same in every one: NotUniform otherwise).
  int stride() const {
    int s = 0;
    for (Trace* t : traces_) {
      if (!t) continue;
      if (s != 0 && t->stride != s)
        throw NotUniform("lanes of one batch differ in output.trace_stride");
      s = t->stride;
    }
    return s;
  }
  /// Declares a column on every traced lane; returns its id.
  int add_column(const std::string& name, int width, const std::string& unit) {
    int id = -1;
    for (Trace* t : traces_) {
      if (!t) continue;
      const int c = t->add_column(name, width, unit);
      if (id >= 0 && c != id)
        throw NotUniform("lanes of one batch declare different trace columns");
      id = c;
    }
    return id;
  }
  void reserve(std::size_t rows) {
    for (Trace* t : traces_)
      if (t) t->reserve(rows);
  }
  /// The lanes the next puts record (the live ones).
  void live(const qm::Mask<S>& m) { live_ = m; }

  /// A value of type S, an Eigen vector of S or a double (the same in every lane).
  template <class T>
  void put(int id, const T& value) {
    for (int i = 0; i < kWidth; ++i) {
      Trace* t = traces_[static_cast<std::size_t>(i)];
      if (!t || !qm::lane(live_, i)) continue;
      if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>) {
        t->put(id, Eigen::Matrix<double, T::RowsAtCompileTime, 1>(qm::lane_of(value, i)));
      } else {
        t->put(id, qm::lane(value, i));
      }
    }
  }
  /// f(i): lane i's value (a double or an Eigen vector of double), for quantities that
  /// are double functions of a lane's values (Euler angles of a lane's R).
  template <class F>
  void put_each(int id, const F& f) {
    for (int i = 0; i < kWidth; ++i) {
      Trace* t = traces_[static_cast<std::size_t>(i)];
      if (t && qm::lane(live_, i)) t->put(id, f(i));
    }
  }

 private:
  std::array<Trace*, kWidth> traces_;
  bool any_ = false;
  qm::Mask<S> live_{true};
};

}  // namespace quadmc
