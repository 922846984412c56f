#include "quadmc/io/study_reader.hpp"

#include "quadmc/io/h5.hpp"
#include "quadmc/io/study_records.hpp"
#include "quadmc/study/parameters.hpp"

namespace quadmc {

StudyFileSummary read_study_summary(const std::string& path) {
  StudyFileSummary s;
  s.path = path;
  h5::File f = h5::File::open(path, false);
  const H5::Group root = f.root();
  if (!h5::has_attr(root, "variants") || !h5::has_attr(root, "n_samples")) {
    throw h5::Error("'" + path + "' is not a quadmc study file (no variants/n_samples)");
  }
  s.name = h5::get_attr_string(root, "study_name");
  s.plant = h5::get_attr_string(root, "plant");
  s.reference = h5::get_attr_string(root, "reference");
  s.sampler = h5::get_attr_string(root, "sampler");
  s.variants = split_list(h5::get_attr_string(root, "variants"));
  s.n_samples = h5::get_attr_uint64(root, "n_samples");
  s.seed = h5::get_attr_uint64(root, "seed");
  s.sim_steps = h5::get_attr_uint64(root, "sim_steps");
  s.simulations = h5::get_attr_uint64(root, "simulations");
  s.wall_time_s = h5::get_attr_double(root, "wall_time_s");
  s.cpu_time_s = h5::get_attr_double(root, "cpu_time_s");
  std::int64_t complete = 0;
  root.openAttribute("complete").read(H5::PredType::NATIVE_INT64, &complete);
  s.complete = complete == 1;
  if (!s.complete) return s;
  try {
    for (const auto& name : s.variants) {
      StudyFileSummary::Variant v;
      const H5::Group vg = root.openGroup("variants/" + name);
      const H5::Group fg = vg.openGroup("failures");
      for (std::size_t k = 0; k < 7; ++k)
        v.failures.counts[k] =
            h5::get_attr_uint64(fg, std::string("count_") + status_name(kAllStatuses[k]));
      v.failures.n_run = h5::get_attr_uint64(fg, "n_run");
      v.failures.failure_rate = h5::get_attr_double(fg, "failure_rate");
      v.failures.ci = {h5::get_attr_double(fg, "failure_ci_lo"),
                       h5::get_attr_double(fg, "failure_ci_hi")};
      H5::DataSet sd = vg.openDataSet("summary");
      hsize_t n = 0;
      sd.getSpace().getSimpleExtentDims(&n);
      std::vector<SummaryRecord> rec(static_cast<std::size_t>(n));
      const H5::CompType t = summary_record_type();
      if (n > 0) sd.read(rec.data(), t);
      for (const auto& r : rec)
        v.summary.push_back({std::string(r.metric), from_record(r)});
      if (name != s.reference && root.nameExists("comparison/" + name)) {
        const H5::Group cg = root.openGroup("comparison/" + name);
        const H5::CompType ct = comparison_record_type();
        for (const auto& m : h5::members(cg)) {
          ComparisonRecord r{};
          cg.openDataSet(m).read(&r, ct);
          v.comparison[m] = from_record(r);
        }
      }
      s.v.push_back(std::move(v));
    }
  } catch (const H5::Exception& e) {
    throw h5::Error("cannot read study summaries of '" + path + "': " + e.getDetailMsg());
  }
  return s;
}

}  // namespace quadmc
