#include "quadmc/io/study_writer.hpp"

#include <stdexcept>

#include "quadmc/io/study_records.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/study/study_summary.hpp"

namespace quadmc {

namespace {

constexpr std::size_t kChunkRows = 1024;

std::string variants_attr(const StudyPlan& plan) {
  std::string s;
  for (const auto& v : plan.variants) s += (s.empty() ? "" : ",") + v.name;
  return s;
}

H5::Group variant_group(const h5::File& f, const std::string& v) {
  return h5::ensure_group(f.root(), "variants/" + v);
}

template <class F>
auto guarded(const char* what, F&& f) {
  try {
    return f();
  } catch (const H5::Exception& e) {
    throw h5::Error(std::string(what) + ": " + e.getDetailMsg());
  }
}

}  // namespace

StudyWriter StudyWriter::create(const std::string& path, const StudyPlan& plan,
                                const SampleGenerator& gen, const Provenance& prov) {
  StudyWriter w(h5::File::create(path), plan);
  H5::Group root = w.file_.root();
  write_provenance(root, prov);
  h5::set_attr(root, "study_name", plan.config.study.name);
  h5::set_attr(root, "plant", plant_name(plan.config.scenario.plant));
  h5::set_attr(root, "variants", variants_attr(plan));
  h5::set_attr(root, "reference", plan.variants[plan.reference].name);
  h5::set_attr(root, "seed", static_cast<std::uint64_t>(plan.seed));
  h5::set_attr(root, "sampler", std::string(sampler_name(plan.sampler_kind)));
  h5::set_attr(root, "n_samples", static_cast<std::uint64_t>(plan.n_samples));
  h5::set_attr(root, "complete", static_cast<std::int64_t>(0));
  for (const char* a : {"wall_time_s", "cpu_time_s", "simulated_s"})
    h5::set_attr(root, a, 0.0);
  for (const char* a : {"sim_steps", "simulations"})
    h5::set_attr(root, a, static_cast<std::uint64_t>(0));

  // Samples: a pure function of (seed, i, sampler), written up front.
  const std::uint64_t N = plan.n_samples;
  H5::Group sg = h5::ensure_group(root, "samples");
  std::vector<std::uint64_t> idx(N), seeds(N);
  std::vector<std::vector<double>> cols(plan.params.size(), std::vector<double>(N));
  for (std::uint64_t i = 0; i < N; ++i) {
    idx[i] = i;
    seeds[i] = gen.seed_of(i);
    const std::vector<double> v = gen.values(i);
    for (std::size_t j = 0; j < v.size(); ++j) cols[j][i] = v[j];
  }
  h5::write_uint64(sg, "index", idx);
  h5::write_uint64(sg, "seed", seeds);
  for (std::size_t j = 0; j < plan.params.size(); ++j) {
    H5::DataSet ds = h5::write_doubles(sg, plan.params[j].name, cols[j]);
    h5::set_attr(ds, "distribution", plan.params[j].dist.text());
    h5::set_attr(ds, "unit", plan.params[j].ref.def->unit);
  }

  const std::uint8_t not_run = static_cast<std::uint8_t>(Status::kNotRun);
  const double nan = NAN;
  for (const auto& v : plan.variants) {
    H5::Group vg = variant_group(w.file_, v.name);
    H5::DataSet st = h5::create_filled(vg, "status", H5::PredType::NATIVE_UINT8, N, 0,
                                       &not_run, kChunkRows);
    h5::set_attr(st, "meaning",
                 std::string("0 ok, 1 diverged, 2 overturned, 3 singular, "
                             "4 nonfinite, 5 error, 255 not_run"));
    h5::create_strings(vg, "messages", N, kChunkRows);
    H5::Group mg = h5::ensure_group(vg, "metrics");
    for (int m = 0; m < kMetricCount; ++m) {
      const Metric id = static_cast<Metric>(m);
      if (!metric_applies(plan.config.scenario.plant, id)) continue;
      const MetricInfo& info = metric_info(id);
      H5::DataSet ds = h5::create_filled(mg, info.name, H5::PredType::NATIVE_DOUBLE, N,
                                         info.width == 1 ? 0 : 3, &nan, kChunkRows);
      h5::set_attr(ds, "units", std::string(info.unit));
      h5::set_attr(ds, "definition", std::string(info.doc));
    }
  }
  w.open_datasets();
  w.file_.flush();
  return w;
}

void StudyWriter::open_datasets() {
  guarded("cannot open study datasets", [&] {
    sets_.clear();
    for (const auto& v : plan_->variants) {
      H5::Group vg = variant_group(file_, v.name);
      VariantSets s;
      s.status = vg.openDataSet("status");
      s.messages = vg.openDataSet("messages");
      H5::Group mg = vg.openGroup("metrics");
      for (int m = 0; m < kMetricCount; ++m) {
        const Metric id = static_cast<Metric>(m);
        if (!metric_applies(plan_->config.scenario.plant, id)) continue;
        s.metrics.emplace_back(mg.openDataSet(metric_info(id).name), m);
      }
      sets_.push_back(std::move(s));
    }
    return 0;
  });
}

StudyWriter StudyWriter::resume(const std::string& path, const StudyPlan& plan,
                                StudyResults& results) {
  StudyWriter w(h5::File::open(path, true), plan);
  H5::Group root = w.file_.root();
  const std::string stored = h5::get_attr_string(root, "config");
  const std::string now = plan.config.resolved_ini();
  if (stored != now) {
    // Name the first differing line so the user sees what changed.
    std::size_t a = 0, b = 0;
    std::string la, lb;
    while (a < stored.size() || b < now.size()) {
      const std::size_t ea = stored.find('\n', a), eb = now.find('\n', b);
      la = stored.substr(a, ea == std::string::npos ? std::string::npos : ea - a);
      lb = now.substr(b, eb == std::string::npos ? std::string::npos : eb - b);
      if (la != lb) break;
      a = ea == std::string::npos ? stored.size() : ea + 1;
      b = eb == std::string::npos ? now.size() : eb + 1;
    }
    throw ConfigError("--resume: '" + path +
                      "' was written by a different config (file has '" + la +
                      "', this run has '" + lb + "')");
  }
  if (h5::get_attr_uint64(root, "n_samples") != plan.n_samples) {
    throw ConfigError("--resume: sample count differs from '" + path + "'");
  }
  w.open_datasets();
  results.reset(plan.variants.size(), plan.n_samples);
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    H5::Group vg = variant_group(w.file_, plan.variants[v].name);
    results.variants[v].status = h5::read_uint8(vg, "status");
    results.variants[v].messages = h5::read_strings(vg, "messages");
    for (const auto& [ds, m] : w.sets_[v].metrics) {
      const Metric id = static_cast<Metric>(m);
      const MetricInfo& info = metric_info(id);
      const std::vector<double> data =
          h5::read_doubles(vg.openGroup("metrics"), info.name);
      const int off = metric_offset(id);
      for (std::uint64_t i = 0; i < plan.n_samples; ++i)
        for (int k = 0; k < info.width; ++k)
          results.variants[v].metrics[i * kMetricSlots + off + k] =
              data[i * info.width + k];
    }
  }
  h5::set_attr(root, "complete", static_cast<std::int64_t>(0));
  return w;
}

void StudyWriter::write_block(const StudyResults& r, std::uint64_t i0, std::uint64_t i1) {
  const std::size_t n = static_cast<std::size_t>(i1 - i0);
  std::vector<double> buf;
  for (std::size_t v = 0; v < sets_.size(); ++v) {
    const VariantResults& vr = r.variants[v];
    h5::write_rows(sets_[v].status, H5::PredType::NATIVE_UINT8, i0, n, 0,
                   vr.status.data() + i0);
    h5::write_strings(sets_[v].messages, i0, vr.messages, i0, n);
    for (const auto& [ds, m] : sets_[v].metrics) {
      const Metric id = static_cast<Metric>(m);
      const int w = metric_info(id).width, off = metric_offset(id);
      buf.resize(n * static_cast<std::size_t>(w));
      for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < w; ++k)
          buf[i * w + k] = vr.metrics[(i0 + i) * kMetricSlots + off + k];
      h5::write_rows(ds, H5::PredType::NATIVE_DOUBLE, i0, n, w == 1 ? 0 : 3, buf.data());
    }
  }
  file_.flush();
}

void StudyWriter::write_traces(std::uint64_t i, const std::vector<Trace>& per_variant) {
  for (std::size_t v = 0; v < per_variant.size() && v < plan_->variants.size(); ++v) {
    const Trace& tr = per_variant[v];
    if (tr.columns().empty() || tr.rows() == 0) continue;
    const std::string path =
        "traces/" + plan_->variants[v].name + "/" + std::to_string(i);
    h5::remove_if_exists(
        h5::ensure_group(file_.root(), "traces/" + plan_->variants[v].name),
        std::to_string(i));
    H5::Group g = h5::ensure_group(file_.root(), path);
    const std::size_t rows = tr.rows();
    for (const auto& c : tr.columns()) {
      H5::DataSet ds =
          h5::write_doubles(g, c.name, c.data.data(), rows,
                            c.width == 1 ? 0 : static_cast<std::size_t>(c.width));
      h5::set_attr(ds, "units", c.unit);
    }
  }
}

void StudyWriter::finish(const StudyResults& r, const Throughput& t, bool complete) {
  H5::Group root = file_.root();
  h5::set_attr(root, "wall_time_s",
               h5::get_attr_double(root, "wall_time_s") + t.wall_time_s);
  h5::set_attr(root, "cpu_time_s",
               h5::get_attr_double(root, "cpu_time_s") + t.cpu_time_s);
  h5::set_attr(root, "simulated_s",
               h5::get_attr_double(root, "simulated_s") + t.simulated_s);
  h5::set_attr(root, "sim_steps", h5::get_attr_uint64(root, "sim_steps") + t.sim_steps);
  h5::set_attr(root, "simulations",
               h5::get_attr_uint64(root, "simulations") + t.simulations);
  if (!complete) {
    file_.flush();
    return;
  }
  const PlantKind plant = plan_->config.scenario.plant;
  const std::uint64_t N = plan_->n_samples;
  const std::size_t ref = plan_->reference;
  guarded("cannot write summaries", [&] {
    h5::remove_if_exists(root, "comparison");
    for (std::size_t v = 0; v < plan_->variants.size(); ++v) {
      const std::string& name = plan_->variants[v].name;
      const VariantResults& vr = r.variants[v];
      H5::Group vg = variant_group(file_, name);
      // Summary table.
      std::vector<std::string> omitted;
      const auto rows =
          summary_rows(plant, vr.status.data(), vr.metrics.data(), N, &omitted);
      std::vector<SummaryRecord> rec;
      for (const auto& row : rows) rec.push_back(to_record(row.metric, row.s));
      h5::remove_if_exists(vg, "summary");
      const hsize_t dims[1] = {rec.size()};
      H5::DataSet sd =
          vg.createDataSet("summary", summary_record_type(), H5::DataSpace(1, dims));
      if (!rec.empty()) sd.write(rec.data(), summary_record_type());
      std::string om;
      for (const auto& o : omitted) om += (om.empty() ? "" : ",") + o;
      h5::set_attr(sd, "omitted_metrics", om);
      h5::set_attr(
          sd, "definition",
          std::string("statistics over samples with status ok and a finite value; "
                      "metrics with fewer than 2 such values are omitted"));
      // Failures.
      const FailureStats f = failure_stats(vr.status.data(), N);
      h5::remove_if_exists(vg, "failures");
      H5::Group fg = vg.createGroup("failures");
      for (std::size_t k = 0; k < 7; ++k)
        h5::set_attr(fg, std::string("count_") + status_name(kAllStatuses[k]),
                     f.counts[k]);
      h5::set_attr(fg, "n_run", f.n_run);
      h5::set_attr(fg, "failure_rate", f.failure_rate);
      h5::set_attr(fg, "failure_ci_lo", f.ci.lo);
      h5::set_attr(fg, "failure_ci_hi", f.ci.hi);
      std::vector<std::uint64_t> fs;
      std::vector<std::uint8_t> fst;
      std::vector<std::string> fm;
      for (std::uint64_t i = 0; i < N; ++i) {
        if (vr.status[i] == static_cast<std::uint8_t>(Status::kOk)) continue;
        fs.push_back(i);
        fst.push_back(vr.status[i]);
        fm.push_back(vr.messages[i]);
      }
      h5::write_uint64(fg, "sample", fs);
      h5::write_uint8(fg, "status", fst);
      H5::DataSet md = h5::create_strings(fg, "message", fm.size(), kChunkRows);
      h5::write_strings(md, 0, fm, 0, fm.size());
      // Paired comparison against the reference.
      if (v == ref) continue;
      H5::Group cg = h5::ensure_group(root, "comparison/" + name);
      h5::set_attr(cg, "reference", plan_->variants[ref].name);
      h5::set_attr(cg, "definition",
                   std::string("d = variant - reference on samples where both are ok; "
                               "median_diff with percentile-bootstrap 95% CI; win_rate = "
                               "fraction with variant < reference (ties 1/2); two-sided "
                               "Wilcoxon signed-rank p"));
      const VariantResults& rr = r.variants[ref];
      const auto cmp =
          comparison_rows(plant, vr.status.data(), vr.metrics.data(), rr.status.data(),
                          rr.metrics.data(), N, plan_->seed + 7919 * v);
      for (const auto& c : cmp) {
        const ComparisonRecord x = to_record(c.c);
        H5::DataSet cd = cg.createDataSet(c.metric, comparison_record_type(),
                                          H5::DataSpace(H5S_SCALAR));
        cd.write(&x, comparison_record_type());
      }
    }
    return 0;
  });
  h5::set_attr(root, "complete", static_cast<std::int64_t>(1));
  file_.flush();
}

}  // namespace quadmc
