#pragma once
// Test helper: the metrics of a `quadmc simulate --sample i` file against row i of the
// study file it replays.

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "io/h5.hpp"

namespace quadmc::test {

/// Expects every /metrics/<m> of `sim_file` to equal, bit for bit, row `row` of
/// /variants/<variant>/metrics/<m> of `study_file`; returns the number compared.
inline int expect_replay_matches_row(const std::string& sim_file,
                                     const std::string& study_file,
                                     const std::string& variant, std::size_t row) {
  h5::File rf = h5::File::open(sim_file, false);
  h5::File sf = h5::File::open(study_file, false);
  const H5::Group rm = rf.root().openGroup("metrics");
  const H5::Group sm = sf.root().openGroup("variants/" + variant + "/metrics");
  int compared = 0;
  for (const auto& m : h5::members(rm)) {
    std::vector<hsize_t> dims;
    const auto col = h5::read_doubles(sm, m, &dims);
    const auto one = h5::read_doubles(rm, m);
    const std::size_t w = dims.size() == 2 ? dims[1] : 1;
    EXPECT_EQ(one.size(), w) << m;
    if (one.size() != w || col.size() < (row + 1) * w) continue;
    EXPECT_EQ(std::memcmp(one.data(), col.data() + row * w, w * sizeof(double)), 0) << m;
    ++compared;
  }
  return compared;
}

}  // namespace quadmc::test
