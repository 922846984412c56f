#include "quadmc/io/study_reader.hpp"

#include <cstdio>
#include <cstring>

#include "io/h5.hpp"
#include "io/study_records.hpp"
#include "quadmc/study/parameters.hpp"

namespace quadmc {

std::string StudyFileSummary::point_label(std::uint64_t p) const {
  std::string s;
  for (std::size_t a = 0; a < sweep_names.size(); ++a) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", sweep_points[p][a]);
    s += (a ? ", " : "") + sweep_names[a] + " = " + buf;
  }
  return s;
}

namespace {

StudyFileSummary read_summary(const std::string& path) {
  StudyFileSummary s;
  s.path = path;
  h5::File f = h5::File::open(path, false);
  const H5::Group root = f.root();
  if (!h5::has_attr(root, "variants") || !h5::has_attr(root, "n_samples") ||
      !h5::has_attr(root, "plant") || !h5::exists(root, "variants")) {
    throw h5::Error("'" + path +
                    "' is not a quadmc run file (a margin or simulate file? " +
                    "plot it with scripts/plot_study.py or inspect it with h5dump)");
  }
  s.name = h5::get_attr_string(root, "study_name");
  s.plant = h5::get_attr_string(root, "plant");
  s.reference = h5::get_attr_string(root, "reference");
  s.sampler = h5::get_attr_string(root, "sampler");
  s.variants = split_list(h5::get_attr_string(root, "variants"));
  s.n_samples = h5::get_attr_uint64(root, "n_samples");
  s.n_points = h5::has_attr(root, "n_points") ? h5::get_attr_uint64(root, "n_points") : 1;
  // The sizes below come from the file: check them before indexing with them.
  auto bad = [&](const std::string& what) {
    return h5::Error("'" + path + "' is not a consistent study file: " + what);
  };
  if (s.n_points < 1 || s.n_points > 100000)
    throw bad("n_points = " + std::to_string(s.n_points));
  if (s.variants.empty() || s.variants.front().empty()) throw bad("no variants");
  s.seed = h5::get_attr_uint64(root, "seed");
  s.sim_steps = h5::get_attr_uint64(root, "sim_steps");
  s.simulations = h5::get_attr_uint64(root, "simulations");
  s.wall_time_s = h5::get_attr_double(root, "wall_time_s");
  s.cpu_time_s = h5::get_attr_double(root, "cpu_time_s");
  std::int64_t complete = 0;
  root.openAttribute("complete").read(H5::PredType::NATIVE_INT64, &complete);
  s.complete = complete == 1;
  if (h5::exists(root, "sweep")) {
    const H5::Group swg = root.openGroup("sweep");
    H5::DataSet pt = swg.openDataSet("point");
    s.sweep_names = split_list(h5::get_attr_string(pt, "columns"));
    std::vector<hsize_t> dims;
    const auto table = h5::read_doubles(swg, "point", &dims);
    const std::size_t K = s.sweep_names.size();
    if (table.size() != s.n_points * K)
      throw bad("/sweep/point holds " + std::to_string(table.size()) + " values for " +
                std::to_string(s.n_points) + " points x " + std::to_string(K) +
                " columns");
    for (std::uint64_t p = 0; p < s.n_points; ++p)
      s.sweep_points.emplace_back(table.begin() + p * K, table.begin() + (p + 1) * K);
  }
  if (!h5::exists(root, "sweep") && s.n_points != 1) {
    throw bad("n_points = " + std::to_string(s.n_points) + " without a /sweep group");
  }
  if (!s.complete) return s;
  try {
    for (const auto& name : s.variants) {
      StudyFileSummary::Variant v;
      const H5::Group vg = root.openGroup("variants/" + name);
      const H5::Group fg = vg.openGroup("failures");
      const auto n_run = h5::read_uint64(fg, "n_run");
      const auto counts = h5::read_uint64(fg, "counts");
      const auto rate = h5::read_doubles(fg, "failure_rate");
      const auto lo = h5::read_doubles(fg, "failure_ci_lo");
      const auto hi = h5::read_doubles(fg, "failure_ci_hi");
      const std::uint64_t P = s.n_points;
      // Files before status invalid have 7 counts per point, before status oscillating
      // 8: the statuses of their time in code order (a prefix of today's), not_run last.
      const std::size_t K = counts.size() == 7 * P   ? 7
                            : counts.size() == 8 * P ? 8
                                                     : kStatusCount;
      if (n_run.size() != P || counts.size() != K * P || rate.size() != P ||
          lo.size() != P || hi.size() != P)
        throw bad("the failure statistics of " + name +
                  " do not have one entry per point");
      for (std::uint64_t p = 0; p < s.n_points; ++p) {
        FailureStats fs;
        for (std::size_t k = 0; k + 1 < K; ++k) fs.counts[k] = counts[p * K + k];
        fs.counts[status_index(Status::kNotRun)] = counts[p * K + K - 1];
        fs.n_run = n_run[p];
        fs.failure_rate = rate[p];
        fs.ci = {lo[p], hi[p]};
        v.failures.push_back(fs);
      }
      H5::DataSet sd = vg.openDataSet("summary");
      const hsize_t n = h5::elements_to_read(sd, "summary", sizeof(SummaryRecord), 1);
      const H5::CompType ft = sd.getCompType();
      const bool fixed =
          !ft.getMemberStrType(ft.getMemberIndex("metric")).isVariableStr();
      if (fixed) {  // written by quadmc 0.1
        std::vector<LegacySummaryRecord> rec(static_cast<std::size_t>(n));
        if (n > 0) sd.read(rec.data(), legacy_summary_record_type());
        for (const auto& r : rec) {
          v.summary[{r.point,
                     std::string(r.metric, strnlen(r.metric, sizeof r.metric))}] =
              from_record(from_legacy(r));
        }
      } else {
        std::vector<SummaryRecord> rec(static_cast<std::size_t>(n));
        const H5::CompType mt = summary_record_type();
        if (n > 0) sd.read(rec.data(), mt);
        for (const auto& r : rec)
          v.summary[{r.point, std::string(r.metric ? r.metric : "")}] = from_record(r);
        if (n > 0) H5::DataSet::vlenReclaim(rec.data(), mt, sd.getSpace());
      }
      if (name != s.reference && root.nameExists("comparison/" + name)) {
        const H5::Group cg = root.openGroup("comparison/" + name);
        for (const auto& m : h5::members(cg)) {
          H5::DataSet ds = cg.openDataSet(m);
          const std::size_t npts =
              h5::elements_to_read(ds, "comparison/" + m, sizeof(ComparisonRecord), 1);
          // Files before issue 17 lack the worst-rank fields: they stay NaN.
          const bool with_all = ds.getCompType().getNmembers() > 6;
          std::vector<ComparisonRecord> r(
              static_cast<std::size_t>(npts),
              to_record(PairedComparison{}, WorstRankComparison{}));
          ds.read(r.data(), comparison_record_type(with_all));
          for (std::size_t p = 0; p < r.size(); ++p) {
            v.comparison[{p, m}] = from_record(r[p]);
            if (with_all) v.comparison_all[{p, m}] = worst_rank_from_record(r[p]);
          }
        }
      }
      if (name != s.reference && root.nameExists("failure_comparison") &&
          root.nameExists("failure_comparison/" + name)) {
        H5::DataSet ds = root.openDataSet("failure_comparison/" + name);
        std::vector<FailureComparisonRecord> r(h5::elements_to_read(
            ds, "failure_comparison/" + name, sizeof(FailureComparisonRecord), 1));
        ds.read(r.data(), failure_comparison_record_type());
        for (const auto& x : r) v.failure_comparison.push_back(from_record(x));
      }
      bool any_invalid = false;
      for (const FailureStats& f : v.failures)
        any_invalid = any_invalid || f.n_invalid() > 0;
      if (s.v.empty() && any_invalid) {
        const auto st = h5::read_uint8(fg, "status");
        const auto sample = h5::read_uint64(fg, "sample");
        const auto msg = h5::read_strings(fg, "message");
        const auto point = h5::exists(fg, "point") ? h5::read_uint64(fg, "point")
                                                   : std::vector<std::uint64_t>();
        if (sample.size() != st.size() || msg.size() != st.size() ||
            (!point.empty() && point.size() != st.size()))
          throw bad("the failure list of " + name + " has columns of different lengths");
        for (std::size_t k = 0; k < st.size(); ++k)
          if (st[k] == static_cast<std::uint8_t>(Status::kInvalid))
            s.invalid.push_back({point.empty() ? 0 : point[k], sample[k], msg[k]});
      }
      s.v.push_back(std::move(v));
    }
  } catch (const H5::Exception& e) {
    throw h5::Error("cannot read study summaries of '" + path + "': " + e.getDetailMsg());
  }
  return s;
}

}  // namespace

StudyFileSummary read_study_summary(const std::string& path) {
  try {
    return read_summary(path);
  } catch (const H5::Exception& e) {
    throw h5::Error("'" + path + "' is not a readable study file: " + e.getDetailMsg());
  }
}

StudySensitivity read_sensitivity(const std::string& path) {
  StudySensitivity out;
  try {
    h5::File f = h5::File::open(path, false);
    const H5::Group root = f.root();
    if (!root.nameExists("sensitivity")) return out;
    const H5::Group sg = root.openGroup("sensitivity");
    out.base_samples = h5::get_attr_uint64(sg, "base_samples");
    // Files from before replicates: one replicate, bootstrap intervals.
    out.replicates =
        h5::has_attr(sg, "replicates") ? h5::get_attr_uint64(sg, "replicates") : 1;
    out.interval = h5::has_attr(sg, "interval") ? h5::get_attr_string(sg, "interval")
                                                : sensitivity_interval_method(1);
    const std::vector<std::string> variants =
        h5::has_attr(root, "variants") ? split_list(h5::get_attr_string(root, "variants"))
                                       : h5::members(sg);
    for (const auto& v : variants) {
      if (!sg.nameExists(v)) continue;
      const H5::Group vg = sg.openGroup(v);
      for (const auto& m : h5::members(vg)) {
        H5::DataSet ds = vg.openDataSet(m);
        const H5::CompType mt = sensitivity_record_type();
        std::vector<SensitivityRecord> rec(
            h5::elements_to_read(ds, "sensitivity/" + m, sizeof(SensitivityRecord), 1));
        H5::DSetMemXferPropList xfer;  // as write_sensitivity: no 1 MiB buffer per read
        xfer.setBuffer(4096 + 2 * rec.size() * sizeof(SensitivityRecord), nullptr,
                       nullptr);
        if (!rec.empty())
          ds.read(rec.data(), mt, H5::DataSpace::ALL, H5::DataSpace::ALL, xfer);
        SensitivityTable t;
        t.variant = v;
        t.metric = m;
        const bool first = out.parameters.empty();
        for (const auto& r : rec) {
          SobolIndex x;
          x.s1 = r.s1;
          x.s1_ci = {r.s1_ci_lo, r.s1_ci_hi};
          x.st = r.st;
          x.st_ci = {r.st_ci_lo, r.st_ci_hi};
          t.index.push_back(x);
          t.n_rows = r.n_rows;
          if (first) out.parameters.push_back(r.parameter ? r.parameter : "");
        }
        if (!rec.empty()) H5::DataSet::vlenReclaim(rec.data(), mt, ds.getSpace());
        out.tables.push_back(std::move(t));
      }
    }
  } catch (const H5::Exception& e) {
    throw h5::Error("cannot read /sensitivity of '" + path + "': " + e.getDetailMsg());
  }
  return out;
}

void read_result_rows(const std::string& path, const StudyPlan& plan, std::uint64_t begin,
                      std::uint64_t end, StudyResults& results) {
  const std::uint64_t N = plan.n_samples, P = plan.n_points();
  h5::File f = h5::File::open(path, false);
  const H5::Group root = f.root();
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    const H5::Group vg = root.openGroup("variants/" + plan.variants[v].name);
    const auto st = h5::read_uint8(vg, "status");
    const auto msg = h5::read_strings(vg, "messages");
    if (st.size() != P * N || msg.size() != P * N)
      throw ConfigError("'" + path + "': variant " + plan.variants[v].name + " has " +
                        std::to_string(st.size()) + " rows, the study " +
                        std::to_string(P * N));
    VariantResults& vr = results.variants[v];
    for (std::uint64_t p = 0; p < P; ++p) {
      for (std::uint64_t i = begin; i < end; ++i) {
        const std::uint64_t r = p * N + i;
        if (st[r] == static_cast<std::uint8_t>(Status::kNotRun))
          throw ConfigError("'" + path + "' lacks sample " + std::to_string(i) +
                            " of variant " + plan.variants[v].name);
        vr.status[r] = st[r];
        vr.messages[r] = msg[r];
      }
    }
    for (int m = 0; m < kMetricCount; ++m) {
      const Metric id = static_cast<Metric>(m);
      if (!metric_applies(plan.config.scenario.plant, id)) continue;
      const int w = metric_info(id).width, off = metric_offset(id);
      const auto data = h5::read_doubles(vg.openGroup("metrics"), metric_info(id).name);
      if (data.size() != P * N * static_cast<std::uint64_t>(w))
        throw ConfigError("'" + path + "': metric " + metric_info(id).name + " of " +
                          plan.variants[v].name + " has the wrong size");
      for (std::uint64_t p = 0; p < P; ++p)
        for (std::uint64_t i = begin; i < end; ++i)
          for (int k = 0; k < w; ++k)
            vr.metrics[(p * N + i) * kMetricSlots + off + k] = data[(p * N + i) * w + k];
    }
  }
}

}  // namespace quadmc
