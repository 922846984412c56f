#include "quadmc/io/study_writer.hpp"

#include <omp.h>

#include <deque>
#include <iostream>
#include <set>
#include <stdexcept>

#include "io/h5.hpp"
#include "io/provenance_attrs.hpp"
#include "io/status_codes.hpp"
#include "io/study_records.hpp"
#include "quadmc/sim/simulate.hpp"
#include "quadmc/study/criteria.hpp"
#include "quadmc/study/sensitivity.hpp"
#include "quadmc/study/study_summary.hpp"

namespace quadmc {

/// The open file, the plan it belongs to and the open result datasets.
struct StudyWriter::Impl {
  h5::File file;
  const StudyPlan* plan;
  struct VariantSets {
    H5::DataSet status, messages;
    std::vector<std::pair<H5::DataSet, int>> metrics;  // dataset, metric id
  };
  std::vector<VariantSets> sets;
  int threads = 0;  ///< OpenMP threads of the parallel parts; 0: OpenMP's default
  void open_datasets();
};

StudyWriter::StudyWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
StudyWriter::~StudyWriter() {
  // The HDF5 C++ destructors print "H5Dclose failed" lines to std::cerr when closing
  // fails (e.g. the disk is full); the failure has been reported by then: keep quiet.
  std::streambuf* saved = std::cerr.rdbuf(nullptr);
  impl_.reset();
  std::cerr.rdbuf(saved);
  std::cerr.clear();
}
StudyWriter::StudyWriter(StudyWriter&&) noexcept = default;
StudyWriter& StudyWriter::operator=(StudyWriter&&) noexcept = default;

namespace {

constexpr hsize_t kChunkRows = 1024;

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

// Shape of a per-(point, sample) dataset: (N[, w]) without a sweep, (P, N[, w]) with one.
std::vector<hsize_t> result_dims(const StudyPlan& plan, int width) {
  std::vector<hsize_t> d;
  if (plan.sweep.active()) d.push_back(plan.n_points());
  d.push_back(plan.n_samples);
  if (width > 1) d.push_back(static_cast<hsize_t>(width));
  return d;
}

std::vector<hsize_t> result_chunk(const StudyPlan& plan, int width) {
  std::vector<hsize_t> c = result_dims(plan, width);
  if (plan.sweep.active()) c[0] = 1;
  c[plan.sweep.active() ? 1 : 0] = std::min<hsize_t>(plan.n_samples, kChunkRows);
  return c;
}

// True when a sampled parameter's value depends on the sweep point (scale_* distribution
// on a swept parameter): its /samples dataset then has a leading point dimension.
bool point_dependent(const StudyPlan& plan, const SampledParam& sp) {
  for (const auto& ax : plan.sweep.axes)
    if (sweep_touches(ax, sp)) return true;
  return false;
}

std::string trace_path(const StudyPlan& plan, const std::string& v, std::uint64_t row) {
  const std::uint64_t N = plan.n_samples;
  if (!plan.sweep.active()) return "traces/" + v + "/" + std::to_string(row);
  return "traces/" + v + "/p" + std::to_string(row / N) + "/" + std::to_string(row % N);
}

// The thread count of a parallel part: the caller's, or OpenMP's default for 0.
int omp_threads(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

// /samples: index, per-sample seed and every sampled value, a pure function of (seed, i,
// sampler), written up front in blocks of samples computed in parallel, so set-up memory
// stays O(block) and set-up time O(N / threads) beyond the result rows.
void write_samples(const H5::Group& root, const StudyPlan& plan,
                   const SampleGenerator& gen, int threads) {
  const std::uint64_t N = plan.n_samples, P = plan.n_points();
  const std::size_t D = plan.params.size();
  H5::Group sg = h5::ensure_group(root, "samples");
  const hsize_t chunk = std::min<hsize_t>(std::max<hsize_t>(N, 1), 65536);
  H5::DataSet index = h5::create_filled_nd(sg, "index", H5::PredType::NATIVE_UINT64, {N},
                                           nullptr, {chunk});
  // Seeds and sampled values are random bits: stored uncompressed (deflate would cost
  // most of the set-up time and save about a tenth of their size).
  H5::DataSet seed = h5::create_filled_nd(sg, "seed", H5::PredType::NATIVE_UINT64, {N},
                                          nullptr, {chunk}, false);
  std::vector<bool> per_point(D);
  std::vector<H5::DataSet> sets;
  for (std::size_t j = 0; j < D; ++j) {
    per_point[j] = point_dependent(plan, plan.params[j]);
    H5::DataSet ds =
        per_point[j]
            ? h5::create_filled_nd(sg, plan.params[j].name, H5::PredType::NATIVE_DOUBLE,
                                   {P, N}, nullptr, {1, chunk}, false)
            : h5::create_filled_nd(sg, plan.params[j].name, H5::PredType::NATIVE_DOUBLE,
                                   {N}, nullptr, {chunk}, false);
    if (plan.params[j].from_design()) {
      h5::set_attr(ds, "distribution", std::string("design"));
      h5::set_attr(ds, "design_column",
                   plan.design->columns[plan.params[j].design_column].key);
    } else {
      h5::set_attr(ds, "distribution", plan.params[j].dist.text());
    }
    h5::set_attr(ds, "units", plan.params[j].ref.def->unit);
    sets.push_back(ds);
  }
  bool any_per_point = false;
  for (bool b : per_point) any_per_point = any_per_point || b;
  constexpr std::uint64_t kBlock = 65536;
  std::vector<double> values(std::min<std::uint64_t>(N, kBlock) * D), column;
  std::vector<std::uint64_t> words;
  for (std::uint64_t p = 0; p < (any_per_point ? P : 1); ++p) {
    for (std::uint64_t i0 = 0; i0 < N; i0 += kBlock) {
      const std::uint64_t n = std::min(kBlock, N - i0);
      const long ln = static_cast<long>(n);
#pragma omp parallel for schedule(static) num_threads(threads)
      for (long k = 0; k < ln; ++k)
        gen.values(i0 + static_cast<std::uint64_t>(k), p,
                   values.data() + static_cast<std::size_t>(k) * D);
      column.resize(n);
      for (std::size_t j = 0; j < D; ++j) {
        if (p > 0 && !per_point[j]) continue;
        for (std::uint64_t k = 0; k < n; ++k) column[k] = values[k * D + j];
        if (per_point[j]) {
          h5::write_slab(sets[j], H5::PredType::NATIVE_DOUBLE, {p, i0}, {1, n},
                         column.data());
        } else {
          h5::write_slab(sets[j], H5::PredType::NATIVE_DOUBLE, {i0}, {n}, column.data());
        }
      }
      if (p > 0) continue;
      words.resize(n);
      for (std::uint64_t k = 0; k < n; ++k) words[k] = i0 + k;
      h5::write_slab(index, H5::PredType::NATIVE_UINT64, {i0}, {n}, words.data());
      for (std::uint64_t k = 0; k < n; ++k) words[k] = gen.seed_of(i0 + k);
      h5::write_slab(seed, H5::PredType::NATIVE_UINT64, {i0}, {n}, words.data());
    }
  }
}

}  // namespace

StudyWriter StudyWriter::create(const std::string& path, const StudyPlan& plan,
                                const SampleGenerator& gen, const Provenance& prov,
                                const Shard& shard, int threads) {
  StudyWriter w(std::make_unique<Impl>(Impl{h5::File::create(path), &plan, {}}));
  w.impl_->threads = omp_threads(threads);
  H5::Group root = w.impl_->file.root();
  // The design's hash comes from the plan that generates the samples.
  Provenance p = prov;
  p.design_sha1 = plan.design ? plan.design->sha1 : std::string();
  write_provenance(root, p);
  h5::set_attr(root, "study_name", plan.config.study.name);
  h5::set_attr(root, "plant", plant_name(plan.config.scenario.plant));
  h5::set_attr(root, "variants", variants_attr(plan));
  h5::set_attr(root, "reference", plan.variants[plan.reference].name);
  h5::set_attr(root, "seed", static_cast<std::uint64_t>(plan.seed));
  h5::set_attr(root, "sampler", std::string(sampler_name(plan.sampler_kind)));
  h5::set_attr(root, "n_samples", static_cast<std::uint64_t>(plan.n_samples));
  h5::set_attr(root, "n_points", static_cast<std::uint64_t>(plan.n_points()));
  h5::set_attr(root, "complete", static_cast<std::int64_t>(0));
  h5::set_attr(root, "shard_index", shard.index);
  h5::set_attr(root, "shard_count", shard.count);
  h5::set_attr(root, "shard_begin", shard.active() ? shard.begin : std::uint64_t{0});
  h5::set_attr(root, "shard_end", shard.active() ? shard.end : plan.n_samples);
  for (const char* a : {"wall_time_s", "cpu_time_s", "simulated_s"})
    h5::set_attr(root, a, 0.0);
  for (const char* a : {"sim_steps", "simulations"})
    h5::set_attr(root, a, static_cast<std::uint64_t>(0));

  const std::uint64_t N = plan.n_samples, P = plan.n_points();
  // Sweep points.
  if (plan.sweep.active()) {
    H5::Group swg = h5::ensure_group(root, "sweep");
    h5::set_attr(swg, "mode", plan.sweep.mode);
    std::string cols;
    std::vector<double> table;
    for (const auto& pt : plan.sweep.points)
      table.insert(table.end(), pt.begin(), pt.end());
    for (std::size_t a = 0; a < plan.sweep.axes.size(); ++a) {
      const SweepAxis& ax = plan.sweep.axes[a];
      cols += (cols.empty() ? "" : ",") + ax.name;
      std::vector<double> col(P);
      for (std::uint64_t p = 0; p < P; ++p) col[p] = plan.sweep.points[p][a];
      H5::DataSet ds = h5::write_doubles(swg, ax.name, col);
      h5::set_attr(ds, "units", ax.param.def->unit);
    }
    H5::DataSet pt =
        h5::write_doubles(swg, "point", table.data(), P, plan.sweep.axes.size());
    h5::set_attr(pt, "columns", cols);
  }

  write_samples(w.impl_->file.root(), plan, gen, w.impl_->threads);

  const std::uint8_t not_run = static_cast<std::uint8_t>(Status::kNotRun);
  const double nan = NAN;
  const PlantKind plant = plan.config.scenario.plant;
  for (const auto& v : plan.variants) {
    H5::Group vg = variant_group(w.impl_->file, v.name);
    H5::DataSet st =
        h5::create_filled_nd(vg, "status", H5::PredType::NATIVE_UINT8,
                             result_dims(plan, 1), &not_run, result_chunk(plan, 1));
    h5::set_attr(st, "meaning",
                 status_codes_meaning());
    H5::DataSet ms = h5::create_strings(vg, "messages", P * N, kChunkRows);
    if (plan.sweep.active())
      h5::set_attr(ms, "index", std::string("point * n_samples + sample"));
    H5::Group mg = h5::ensure_group(vg, "metrics");
    for (int m = 0; m < kMetricCount; ++m) {
      const Metric id = static_cast<Metric>(m);
      if (!metric_applies(plant, id)) continue;
      const MetricInfo& info = metric_info(id);
      H5::DataSet ds = h5::create_filled_nd(mg, info.name, H5::PredType::NATIVE_DOUBLE,
                                            result_dims(plan, info.width), &nan,
                                            result_chunk(plan, info.width));
      h5::set_attr(ds, "units", std::string(metric_unit(v, id)));
      h5::set_attr(ds, "definition", std::string(info.doc));
      h5::set_attr(ds, "direction", std::string(direction_name(info.direction)));
    }
  }
  w.impl_->open_datasets();
  w.impl_->file.flush();
  return w;
}

void StudyWriter::Impl::open_datasets() {
  guarded("cannot open study datasets", [&] {
    sets.clear();
    for (const auto& v : plan->variants) {
      H5::Group vg = variant_group(file, v.name);
      VariantSets s;
      s.status = vg.openDataSet("status");
      s.messages = vg.openDataSet("messages");
      H5::Group mg = vg.openGroup("metrics");
      for (int m = 0; m < kMetricCount; ++m) {
        const Metric id = static_cast<Metric>(m);
        if (!metric_applies(plan->config.scenario.plant, id)) continue;
        s.metrics.emplace_back(mg.openDataSet(metric_info(id).name), m);
      }
      sets.push_back(std::move(s));
    }
    return 0;
  });
}

void StudyWriter::check_resumable(const std::string& path, const StudyPlan& plan,
                                  const Shard& shard) {
  {
    h5::File ro = h5::File::open(path, false);
    const H5::Group root = ro.root();
    for (const char* a : {"config", "n_samples", "variants", "complete", "shard_count"}) {
      if (!h5::has_attr(root, a) || !h5::exists(root, "variants")) {
        throw ConfigError("--resume: '" + path +
                          "' is not a quadmc study file (quadmc run writes those)");
      }
    }
    // The samples of a design are its rows: a changed file is another study.
    check_design_hash(plan,
                      h5::has_attr(root, "design_sha1")
                          ? h5::get_attr_string(root, "design_sha1")
                          : std::string(),
                      "--resume: '" + path + "'");
    // [criteria] does not change any result: a resume may add or change criteria.
    const std::string stored =
        without_section(h5::get_attr_string(root, "config"), "criteria");
    const std::string now = plan.config.resolved_ini(false);
    if (stored != now) {
      throw ConfigError("--resume: '" + path +
                        "' was written by a different config (file vs " +
                        "this run: " + first_differing_line(stored, now) + ")");
    }
    const std::uint64_t file_shard = h5::get_attr_uint64(root, "shard_count");
    const std::uint64_t file_index = h5::get_attr_uint64(root, "shard_index");
    if (file_shard != shard.count || file_index != shard.index) {
      throw ConfigError("--resume: '" + path + "' is shard " +
                        std::to_string(file_index) + "/" + std::to_string(file_shard) +
                        ", this run is shard " + shard.label());
    }
    for (const auto& v : plan.variants) {
      if (!h5::exists(root.openGroup("variants"), v.name)) {
        throw ConfigError("--resume: '" + path + "' has no results of variant " + v.name);
      }
    }
  }
}

StudyWriter StudyWriter::resume(const std::string& path, const StudyPlan& plan,
                                StudyResults& results, const Shard& shard, int threads) {
  // Every check on a read-only handle first: a refused --resume leaves the file
  // untouched.
  check_resumable(path, plan, shard);
  StudyWriter w(std::make_unique<Impl>(Impl{h5::File::open(path, true), &plan, {}}));
  w.impl_->threads = omp_threads(threads);
  H5::Group root = w.impl_->file.root();
  h5::set_attr(root, "config", plan.config.resolved_ini());  // this run's criteria
  w.impl_->open_datasets();
  const std::uint64_t rows = plan.n_points() * plan.n_samples;
  results.reset(plan.variants.size(), rows);
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    H5::Group vg = variant_group(w.impl_->file, plan.variants[v].name);
    results.variants[v].status = h5::read_uint8(vg, "status");
    results.variants[v].messages = h5::read_strings(vg, "messages");
    for (const auto& [ds, m] : w.impl_->sets[v].metrics) {
      const Metric id = static_cast<Metric>(m);
      const MetricInfo& info = metric_info(id);
      const std::vector<double> data =
          h5::read_doubles(vg.openGroup("metrics"), info.name);
      const int off = metric_offset(id);
      for (std::uint64_t r = 0; r < rows; ++r)
        for (int k = 0; k < info.width; ++k)
          results.variants[v].metrics[r * kMetricSlots + off + k] =
              data[r * info.width + k];
    }
    if (results.variants[v].status.size() != rows) {
      throw ConfigError("--resume: '" + path + "' has an unexpected result size");
    }
  }
  h5::set_attr(root, "complete", static_cast<std::int64_t>(0));
  return w;
}

void StudyWriter::write_block(const StudyResults& r, std::uint64_t i0, std::uint64_t i1) {
  const hsize_t n = i1 - i0;
  const std::uint64_t N = impl_->plan->n_samples, P = impl_->plan->n_points();
  const bool sweep = impl_->plan->sweep.active();
  std::vector<double> buf;
  for (std::size_t v = 0; v < impl_->sets.size(); ++v) {
    const VariantResults& vr = r.variants[v];
    for (std::uint64_t p = 0; p < P; ++p) {
      const std::uint64_t row0 = p * N + i0;
      auto start = [&](bool width3) {
        std::vector<hsize_t> s;
        if (sweep) s.push_back(p);
        s.push_back(i0);
        if (width3) s.push_back(0);
        return s;
      };
      auto count = [&](int w) {
        std::vector<hsize_t> c;
        if (sweep) c.push_back(1);
        c.push_back(n);
        if (w > 1) c.push_back(static_cast<hsize_t>(w));
        return c;
      };
      h5::write_slab(impl_->sets[v].status, H5::PredType::NATIVE_UINT8, start(false),
                     count(1), vr.status.data() + row0);
      h5::write_strings(impl_->sets[v].messages, row0, vr.messages, row0, n);
      for (const auto& [ds, m] : impl_->sets[v].metrics) {
        const Metric id = static_cast<Metric>(m);
        const int w = metric_info(id).width, off = metric_offset(id);
        buf.resize(n * static_cast<std::size_t>(w));
        for (std::size_t i = 0; i < n; ++i)
          for (int k = 0; k < w; ++k)
            buf[i * w + k] = vr.metrics[(row0 + i) * kMetricSlots + off + k];
        h5::write_slab(ds, H5::PredType::NATIVE_DOUBLE, start(w > 1), count(w),
                       buf.data());
      }
    }
  }
}

void StudyWriter::flush() { impl_->file.flush(); }

void StudyWriter::write_traces(std::uint64_t row, const std::vector<Trace>& per_variant) {
  for (std::size_t v = 0; v < per_variant.size() && v < impl_->plan->variants.size();
       ++v) {
    const Trace& tr = per_variant[v];
    if (tr.columns().empty() || tr.rows() == 0) continue;
    const std::string path = trace_path(*impl_->plan, impl_->plan->variants[v].name, row);
    const auto slash = path.rfind('/');
    h5::remove_if_exists(h5::ensure_group(impl_->file.root(), path.substr(0, slash)),
                         path.substr(slash + 1));
    H5::Group g = h5::ensure_group(impl_->file.root(), path);
    const std::size_t rows = tr.rows();
    for (const auto& c : tr.columns()) {
      H5::DataSet ds =
          h5::write_doubles(g, c.name, c.data.data(), rows,
                            c.width == 1 ? 0 : static_cast<std::size_t>(c.width));
      h5::set_attr(ds, "units", c.unit);
    }
  }
}

namespace {

// Copies the trace groups (groups holding a "t" dataset) under `from` into `to`, creating
// intermediate groups (sweep points) as needed, so traces of several parts combine.
void copy_trace_groups(const H5::Group& from, H5::Group& to, const std::string& where) {
  for (const auto& name : h5::members(from)) {
    const H5::Group child = from.openGroup(name);
    if (h5::exists(child, "t")) {
      h5::remove_if_exists(to, name);
      if (H5Ocopy(from.getId(), name.c_str(), to.getId(), name.c_str(), H5P_DEFAULT,
                  H5P_DEFAULT) < 0)
        throw h5::Error("cannot copy trace " + where + "/" + name);
    } else {
      H5::Group sub = h5::ensure_group(to, name);
      copy_trace_groups(child, sub, where + "/" + name);
    }
  }
}

}  // namespace

void StudyWriter::copy_traces_from(const std::string& path) {
  h5::File src = h5::File::open(path, false);
  if (!h5::exists(src.root(), "traces")) return;
  guarded("cannot copy traces", [&] {
    H5::Group to = h5::ensure_group(impl_->file.root(), "traces");
    copy_trace_groups(src.root().openGroup("traces"), to, path + ":/traces");
    return 0;
  });
}

void StudyWriter::write_criteria(const std::vector<CriterionResult>& results) {
  guarded("cannot write criteria", [&] {
    H5::Group root = impl_->file.root();
    h5::remove_if_exists(root, "criteria");
    std::vector<CriterionRecord> rec;
    for (const auto& r : results) {
      rec.push_back({r.variant.c_str(), r.text.c_str(), r.point, r.value, r.ci_lo,
                     r.ci_hi, r.n, static_cast<std::uint8_t>(r.pass ? 1 : 0)});
    }
    const hsize_t dims[1] = {rec.size()};
    H5::DataSet ds =
        root.createDataSet("criteria", criterion_record_type(), H5::DataSpace(1, dims));
    if (!rec.empty()) ds.write(rec.data(), criterion_record_type());
    h5::set_attr(ds, "n_criteria", static_cast<std::uint64_t>(results.size()));
    h5::set_attr(ds, "n_failed", static_cast<std::uint64_t>(count_failed(results)));
    h5::set_attr(
        ds, "definition",
        std::string("the study's [criteria] and --require, per sweep point: value "
                    "of the left-hand side (a failed sample counts as the worst "
                    "value), its 95% interval (Wilson for rates, bootstrap for "
                    "median_diff; NaN where none), samples or pairs used, pass"));
    return 0;
  });
}

void StudyWriter::set_root_attr(const std::string& name, const std::string& value) {
  h5::set_attr(impl_->file.root(), name, value);
  impl_->file.flush();
}

void StudyWriter::finish(const StudyResults& r, const Throughput& t, bool complete,
                         const WorkCount* totals) {
  H5::Group root = impl_->file.root();
  h5::set_attr(root, "wall_time_s",
               h5::get_attr_double(root, "wall_time_s") + t.wall_time_s);
  h5::set_attr(root, "cpu_time_s",
               h5::get_attr_double(root, "cpu_time_s") + t.cpu_time_s);
  if (totals) {
    h5::set_attr(root, "simulated_s", totals->simulated_s);
    h5::set_attr(root, "sim_steps", totals->sim_steps);
    h5::set_attr(root, "simulations", totals->simulations);
  } else {
    h5::set_attr(root, "simulated_s",
                 h5::get_attr_double(root, "simulated_s") + t.simulated_s);
    h5::set_attr(root, "sim_steps", h5::get_attr_uint64(root, "sim_steps") + t.sim_steps);
    h5::set_attr(root, "simulations",
                 h5::get_attr_uint64(root, "simulations") + t.simulations);
  }
  if (!complete) {
    impl_->file.flush();
    return;
  }
  const PlantKind plant = impl_->plan->config.scenario.plant;
  const std::uint64_t N = impl_->plan->n_samples, P = impl_->plan->n_points();
  const bool sweep = impl_->plan->sweep.active();
  const std::size_t ref = impl_->plan->reference;
  guarded("cannot write summaries", [&] {
    h5::remove_if_exists(root, "comparison");
    h5::remove_if_exists(root, "failure_comparison");
    for (std::size_t v = 0; v < impl_->plan->variants.size(); ++v) {
      const std::string& name = impl_->plan->variants[v].name;
      const VariantResults& vr = r.variants[v];
      H5::Group vg = variant_group(impl_->file, name);
      // Summary table: one row per (point, metric).
      std::vector<SummaryRecord> rec;
      std::deque<std::string> names;  // the records point into these
      std::string om;
      for (std::uint64_t p = 0; p < P; ++p) {
        std::vector<std::string> omitted;
        const auto rows =
            summary_rows(plant, vr.status.data() + p * N,
                         vr.metrics.data() + p * N * kMetricSlots, N, &omitted);
        for (const auto& row : rows) {
          names.push_back(row.metric);
          rec.push_back(to_record(p, names.back(), row.s));
        }
        for (const auto& o : omitted) {
          if (!om.empty()) om += ',';
          if (sweep) {
            om += 'p';
            om += std::to_string(p);
            om += ':';
          }
          om += o;
        }
      }
      h5::remove_if_exists(vg, "summary");
      const hsize_t dims[1] = {rec.size()};
      H5::DataSet sd =
          vg.createDataSet("summary", summary_record_type(), H5::DataSpace(1, dims));
      if (!rec.empty()) sd.write(rec.data(), summary_record_type());
      h5::set_attr(sd, "omitted_metrics", om);
      h5::set_attr(
          sd, "definition",
          std::string("statistics over samples with status ok and a finite value; "
                      "metrics with fewer than 2 such values are omitted"));
      // Failures: per-point datasets; attributes too when there is a single point.
      h5::remove_if_exists(vg, "failures");
      H5::Group fg = vg.createGroup("failures");
      constexpr std::size_t K = kStatusCount;
      std::vector<std::uint64_t> n_run(P), counts(P * K);
      std::vector<double> rate(P), lo(P), hi(P);
      for (std::uint64_t p = 0; p < P; ++p) {
        const FailureStats f = failure_stats(vr.status.data() + p * N, N);
        n_run[p] = f.n_run;
        for (std::size_t k = 0; k < K; ++k) counts[p * K + k] = f.counts[k];
        rate[p] = f.failure_rate;
        lo[p] = f.ci.lo;
        hi[p] = f.ci.hi;
        if (P == 1) {
          for (std::size_t k = 0; k < K; ++k)
            h5::set_attr(fg, std::string("count_") + status_name(kAllStatuses[k]),
                         f.counts[k]);
          h5::set_attr(fg, "n_run", f.n_run);
          h5::set_attr(fg, "failure_rate", f.failure_rate);
          h5::set_attr(fg, "failure_ci_lo", f.ci.lo);
          h5::set_attr(fg, "failure_ci_hi", f.ci.hi);
        }
      }
      h5::write_uint64(fg, "n_run", n_run);
      H5::DataSet cd =
          h5::create_filled_nd(fg, "counts", H5::PredType::NATIVE_UINT64, {P, K}, nullptr,
                               {std::min<hsize_t>(P, 1024), K});
      h5::write_slab(cd, H5::PredType::NATIVE_UINT64, {0, 0}, {P, K}, counts.data());
      std::string columns;
      for (Status s : kAllStatuses)
        columns += (columns.empty() ? "" : ",") + std::string(status_name(s));
      h5::set_attr(cd, "columns", columns);
      h5::write_doubles(fg, "failure_rate", rate);
      h5::write_doubles(fg, "failure_ci_lo", lo);
      h5::write_doubles(fg, "failure_ci_hi", hi);
      std::vector<std::uint64_t> fs, fp;
      std::vector<std::uint8_t> fst;
      std::vector<std::string> fm;
      for (std::uint64_t row = 0; row < P * N; ++row) {
        // Failed and invalid samples only: not_run rows are another shard's samples.
        if (vr.status[row] == static_cast<std::uint8_t>(Status::kOk) ||
            vr.status[row] == static_cast<std::uint8_t>(Status::kNotRun))
          continue;
        fp.push_back(row / N);
        fs.push_back(row % N);
        fst.push_back(vr.status[row]);
        fm.push_back(vr.messages[row]);
      }
      h5::write_uint64(fg, "sample", fs);
      if (sweep) h5::write_uint64(fg, "point", fp);
      h5::write_uint8(fg, "status", fst);
      H5::DataSet md = h5::create_strings(fg, "message", fm.size(), kChunkRows);
      h5::write_strings(md, 0, fm, 0, fm.size());
      // Paired comparison against the reference, per point.
      if (v == ref) continue;
      H5::Group cg = h5::ensure_group(root, "comparison/" + name);
      h5::set_attr(cg, "reference", impl_->plan->variants[ref].name);
      h5::set_attr(
          cg, "definition",
          std::string(
              "d = variant - reference. Survivors only (n, median_diff, ci_lo, ci_hi, "
              "win_rate, wilcoxon_p): samples where both are ok; median_diff with "
              "percentile-bootstrap 95% CI; win_rate = fraction with variant < reference "
              "(ties 1/2); two-sided Wilcoxon signed-rank p. Headline, all valid pairs "
              "with a failed run ranked worst (n_all, hl_shift, hl_ci_lo, hl_ci_hi, "
              "win_rate_all, worst_rank_p): a run not ok counts as +inf (both failed: "
              "d = 0); Hodges-Lehmann shift (median of Walsh averages) with its "
              "distribution-free 95% CI; two-sided Wilcoxon signed-rank p"));
      h5::set_attr(cg, "headline", std::string("worst_rank"));
      const VariantResults& rr = r.variants[ref];
      h5::set_attr(cg, "bootstrap_resamples",
                   static_cast<std::uint64_t>(kBootstrapResamples));
      std::map<std::string, std::vector<ComparisonRecord>> by_metric;
      std::map<std::string, std::vector<std::uint64_t>> seeds;
      std::set<std::string> not_applicable;
      std::vector<FailureComparisonRecord> fails;
      for (std::uint64_t p = 0; p < P; ++p) {
        fails.push_back(to_record(
            failure_comparison(vr.status.data() + p * N, rr.status.data() + p * N, N)));
        const double duration_s =
            sweep ? apply_sweep_point(impl_->plan->config.scenario, impl_->plan->sweep, p)
                        .sim.duration_s
                  : impl_->plan->config.scenario.sim.duration_s;
        const auto cmp = comparison_rows(
            plant, vr.status.data() + p * N, vr.metrics.data() + p * N * kMetricSlots,
            rr.status.data() + p * N, rr.metrics.data() + p * N * kMetricSlots, N,
            impl_->plan->seed + 7919 * v + 104729 * p, impl_->threads, duration_s);
        for (const auto& c : cmp) {
          auto& vec = by_metric[c.metric];
          if (vec.empty())
            vec.assign(P, to_record(PairedComparison{}, WorstRankComparison{}));
          vec[p] = to_record(c.c, c.all);
          if (!c.applicable) not_applicable.insert(c.metric);
          auto& sd = seeds[c.metric];
          if (sd.empty()) sd.assign(P, 0);
          sd[p] = c.bootstrap_seed;
        }
      }
      for (const auto& [metric, vec] : by_metric) {
        H5::DataSet ds;
        if (!sweep) {
          ds = cg.createDataSet(metric, comparison_record_type(),
                                H5::DataSpace(H5S_SCALAR));
          ds.write(vec.data(), comparison_record_type());
          h5::set_attr(ds, "bootstrap_seed", seeds[metric][0]);
        } else {
          const hsize_t d[1] = {P};
          ds = cg.createDataSet(metric, comparison_record_type(), H5::DataSpace(1, d));
          ds.write(vec.data(), comparison_record_type());
          h5::set_attr(ds, "bootstrap_seed", seeds[metric]);  // one per sweep point
        }
        h5::set_attr(ds, "direction",
                     std::string(direction_name(column_direction(metric))));
        // 1: the variant or the reference does not have the metric (no value in any
        // ok run): the record is NaN, "n/a", in no Holm family.
        if (not_applicable.count(metric))
          h5::set_attr(ds, "not_applicable", std::uint64_t{1});
      }
      // The paired failure-rate difference, per point.
      H5::Group fcg = h5::ensure_group(root, "failure_comparison");
      const hsize_t fd[1] = {P};
      H5::DataSet fds =
          fcg.createDataSet(name, failure_comparison_record_type(),
                            sweep ? H5::DataSpace(1, fd) : H5::DataSpace(H5S_SCALAR));
      fds.write(fails.data(), failure_comparison_record_type());
      h5::set_attr(fds, "reference", impl_->plan->variants[ref].name);
      h5::set_attr(fds, "definition",
                   std::string("failure rate of the variant - that of the reference over "
                               "the samples valid on both sides; Newcombe (1998, method "
                               "10) hybrid-score 95% CI; exact two-sided McNemar p"));
    }
    return 0;
  });
  // Sobol indices of a complete saltelli study (docs/design.md, "Sensitivity indices").
  bool all_run = true;
  for (const auto& vr : r.variants)
    for (auto s : vr.status)
      all_run = all_run && !(s == static_cast<std::uint8_t>(Status::kNotRun));
  if (impl_->plan->sampler_kind == SamplerKind::kSaltelli && !sweep && all_run)
    guarded("cannot write sensitivity indices", [&] {
      write_sensitivity(root, *impl_->plan, study_sensitivity(*impl_->plan, r));
      return 0;
    });
  h5::set_attr(root, "complete", static_cast<std::int64_t>(1));
  impl_->file.flush();
}

void write_sensitivity(const H5::Group& root, const StudyPlan& plan,
                       const std::vector<SensitivityTable>& tables) {
  h5::remove_if_exists(root, "sensitivity");
  H5::Group sg = h5::ensure_group(root, "sensitivity");
  const std::vector<ParamGroup> groups = plan.groups();
  std::vector<std::string> names;
  for (const auto& g : groups) names.push_back(g.name);
  const std::uint64_t n = plan.saltelli_base(), reps = plan.replicates;
  const std::string method = sensitivity_interval_method(reps);
  h5::set_attr(sg, "base_samples", n);
  h5::set_attr(sg, "parameters", names);
  h5::set_attr(sg, "interval", method);
  h5::set_attr(sg, "replicates", reps);
  h5::set_attr(sg, "bootstrap",
               static_cast<std::int64_t>(reps >= 2 ? 0 : kSensitivityBootstrap));
  h5::set_attr(sg, "cost", static_cast<std::uint64_t>(reps * n * (groups.size() + 2)));
  const std::string ci =
      reps >= 2 ? "95% CIs from the R = " + std::to_string(reps) +
                      " independently digitally shifted Sobol replicates of the whole "
                      "design: pooled estimate +- t(R-1, 0.975) sd / sqrt(R) of the "
                      "replicates' estimates"
                : std::string("percentile-bootstrap 95% CIs over the base rows");
  h5::set_attr(
      sg, "definition",
      "Jansen estimators of first-order (S1) and total (ST) Sobol indices from "
      "Saltelli's design (A, B, AB_i of N base rows per replicate; a parameter is one "
      "[sample] entry); rows with a failed or invalid run dropped for a metric; "
      "'failure' is the indicator of a valid run not ok; " + ci);
  for (const SensitivityTable& t : tables) {
    H5::Group vg = h5::ensure_group(sg, t.variant);
    std::vector<SensitivityRecord> rec;
    for (std::size_t g = 0; g < t.index.size(); ++g) {
      const SobolIndex& x = t.index[g];
      rec.push_back({names[g].c_str(), x.s1, x.s1_ci.lo, x.s1_ci.hi, x.st, x.st_ci.lo,
                     x.st_ci.hi, t.n_rows});
    }
    const hsize_t d[1] = {rec.size()};
    H5::DataSet ds =
        vg.createDataSet(t.metric, sensitivity_record_type(), H5::DataSpace(1, d));
    // A type-conversion buffer of the records' size: HDF5's default of 1 MiB, zeroed
    // on every write of a variable-length member, made these writes 0.4 s of a small
    // study.
    H5::DSetMemXferPropList xfer;
    xfer.setBuffer(4096 + 2 * rec.size() * sizeof(SensitivityRecord), nullptr, nullptr);
    if (!rec.empty())
      ds.write(rec.data(), sensitivity_record_type(), H5::DataSpace::ALL,
               H5::DataSpace::ALL, xfer);
    h5::set_attr(ds, "bootstrap_seed", t.bootstrap_seed);
  }
}

}  // namespace quadmc
