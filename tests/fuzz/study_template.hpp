#pragma once
// The study file both study-file harnesses damage (fuzz_study_reader: through HDF5,
// fuzz_h5_bytes: its bytes): a complete study of 2 variants x 4 samples x 2 sweep points,
// written by the real writer. One row failed with a status message, so the global heap
// of variable-length strings is in the file.

#include <fstream>
#include <sstream>
#include <string>

#include "quadmc/io/study_writer.hpp"
#include "quadmc/study/config.hpp"

namespace quadmc::fuzz {

inline StudyPlan template_plan() {
  return make_plan(build_config({
      {"study.samples", "4", "t"},
      {"study.variants", "rteel+sbs, teel+sbs", "t"},
      {"study.reference", "teel+sbs", "t"},
      {"scenario.duration_s", "1", "t"},
      {"sample.vehicle.mass", "scale_uniform(0.8, 1.2)", "t"},
      {"sweep.disturbance.force.bias", "0, 1", "t"},
  }));
}

/// Writes the template study of `plan` to `path` and returns its bytes.
inline std::string write_template(const std::string& path, const StudyPlan& plan) {
  const SampleGenerator gen(plan);
  StudyResults r;
  r.reset(2, 8);
  for (auto& v : r.variants)
    for (std::size_t i = 0; i < 8; ++i) {
      v.status[i] = i == 5 ? 1 : 0;
      if (i == 5) v.messages[i] = "diverged: |e| = 12.5 m > fail.position_m = 10";
      for (int m = 0; m < kMetricSlots; ++m)
        v.metrics[i * kMetricSlots + m] = 0.1 * (i + m);
    }
  {
    StudyWriter w = StudyWriter::create(path, plan, gen, Provenance{"fuzz", "x"});
    w.write_block(r, 0, 4);
    w.finish(r, Throughput{}, true);
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace quadmc::fuzz
