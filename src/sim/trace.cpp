#include "quadmc/sim/trace.hpp"

namespace quadmc {

int Trace::add_column(std::string name, int width, std::string unit) {
  columns_.push_back({std::move(name), width, std::move(unit), {}});
  return static_cast<int>(columns_.size()) - 1;
}

void Trace::reserve(std::size_t rows) {
  for (auto& c : columns_) c.data.reserve(rows * static_cast<std::size_t>(c.width));
}

std::size_t Trace::rows() const {
  if (columns_.empty()) return 0;
  return columns_.front().data.size() / static_cast<std::size_t>(columns_.front().width);
}

const TraceColumn* Trace::find(const std::string& name) const {
  for (const auto& c : columns_) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

}  // namespace quadmc
