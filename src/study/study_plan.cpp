#include "quadmc/study/study_plan.hpp"

#include <algorithm>
#include <stdexcept>

#include "quadmc/study/criteria.hpp"

namespace quadmc {

bool sweep_touches(const SweepAxis& ax, const SampledParam& sp) {
  return params_overlap(*ax.param.def, ax.param.element, *sp.ref.def,
                        sp.ref.def->kind == ParamKind::kReal ? -1 : sp.element);
}

Scenario apply_sweep_point(const Scenario& base, const SweepPlan& sweep,
                           std::uint64_t p) {
  Scenario sc = base;
  if (!sweep.active()) return sc;
  const std::vector<double>& pt = sweep.points[p];
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    const SweepAxis& ax = sweep.axes[a];
    if (ax.param.element >= 0 || ax.param.def->kind == ParamKind::kReal) {
      set_param_value(sc, ax.param, std::max(ax.param.element, 0), pt[a]);
    } else {
      for (int e = 0; e < 3; ++e) set_param_value(sc, ax.param, e, pt[a]);
    }
  }
  return sc;
}

void check_design_hash(const StudyPlan& plan, const std::string& stored_sha1,
                       const std::string& what) {
  if (!plan.design || stored_sha1 == plan.design->sha1) return;
  const std::string stored = stored_sha1.empty() ? "none" : stored_sha1;
  throw ConfigError(what + " was written with another version of design file '" +
                    plan.design->path + "' (design_sha1 " + stored + " in the file, " +
                    plan.design->sha1 +
                    " now): restore that design file or start the study anew");
}

std::size_t StudyPlan::drawn_dims() const {
  return static_cast<std::size_t>(
      std::count_if(params.begin(), params.end(),
                    [](const SampledParam& p) { return !p.from_design(); }));
}

StudyPlan make_plan(const Config& cfg, DesignUse design_use) {
  StudyPlan plan;
  plan.config = cfg;
  const StudySettings& st = cfg.study;
  if (st.variants.empty()) {
    throw ConfigError("config key 'study.variants' is required for a study (e.g. " +
                      variant_names(cfg.scenario.plant).front() + ")");
  }
  for (const auto& name : st.variants) {
    try {
      plan.variants.push_back(parse_variant(cfg.scenario.plant, name));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("config key 'study.variants': ") + e.what());
    }
  }
  if (!st.reference.empty()) {
    const auto it = std::find(st.variants.begin(), st.variants.end(), st.reference);
    if (it == st.variants.end()) {
      throw ConfigError("config key 'study.reference' = '" + st.reference +
                        "' is not one of study.variants");
    }
    plan.reference = static_cast<std::size_t>(it - st.variants.begin());
  }
  // An external design (docs/design.md, "Study configuration"): study.samples defaults
  // to its row count; an explicit smaller value takes the first rows.
  if (cfg.design.active() && design_use == DesignUse::kRead) {
    const std::string where =
        cfg.design.origin.empty() ? "" : " ([sample] design, " + cfg.design.origin + ")";
    try {
      plan.design = read_design(cfg.design.path);
    } catch (const ConfigError& e) {
      throw ConfigError(e.what() + where);
    }
    const std::size_t rows = plan.design->rows();
    if (!cfg.samples_given) {
      plan.config.study.samples = static_cast<long>(rows);
      plan.config.samples_given = true;  // the resolved config records the row count
    } else if (static_cast<std::size_t>(st.samples) > rows) {
      throw ConfigError("study.samples = " + std::to_string(st.samples) +
                        " exceeds the " + std::to_string(rows) +
                        " data rows of design file '" + cfg.design.path + "'" + where +
                        ": give at most " + std::to_string(rows) +
                        " samples, or leave study.samples unset to run every row");
    }
  }
  const long samples = plan.config.study.samples;
  if (st.traces > samples) {
    // A quick run (--samples 2 on a study with traces = 3) records every sample's trace.
    plan.warnings.push_back("study.traces = " + std::to_string(st.traces) +
                            " exceeds study.samples = " + std::to_string(samples) +
                            ": recording " + std::to_string(samples) + " traces");
    plan.config.study.traces = samples;
  }
  plan.sampler_kind = parse_sampler(st.sampler);
  plan.n_samples = static_cast<std::uint64_t>(samples);
  plan.seed = st.seed;
  plan.replicates = static_cast<std::uint64_t>(st.replicates);
  if (plan.replicates != 1 && plan.sampler_kind != SamplerKind::kSaltelli)
    throw ConfigError("config key 'study.replicates' = " +
                      std::to_string(plan.replicates) +
                      ": replicates are of the saltelli design (quadmc sensitivity); "
                      "the " + st.sampler + " sampler takes 1");
  for (const SampleEntry& e : cfg.samples) {
    const std::string key = "sample." + e.param.name();
    const Distribution d = parse_distribution(key, e.distribution);
    const ParamDef& def = *e.param.def;
    std::vector<int> elements;
    if (e.param.element >= 0 || def.kind == ParamKind::kReal) {
      elements.push_back(std::max(e.param.element, 0));
    } else {
      elements = {0, 1, 2};
    }
    for (int el : elements) {
      ParamRef r{&def, def.kind == ParamKind::kReal ? -1 : el};
      const std::string name = r.name();
      for (const SampledParam& other : plan.params) {
        if (params_overlap(
                def, def.kind == ParamKind::kReal ? -1 : el, *other.ref.def,
                other.ref.def->kind == ParamKind::kReal ? -1 : other.element)) {
          throw ConfigError(
              "config key '" + key + "': parameter '" + name + "' is also sampled as '" +
              other.name +
              "' (a list key and its element, or gains.translational.K and K_x, "
              "write the same value)");
        }
      }
      // A shared translational gain has one nominal only when the axes agree.
      if (def.section == "gains.translational" && def.name.size() == 1 && d.is_scale()) {
        const int f = def.name[0] == 'M' ? 0 : (def.name[0] == 'L' ? 1 : 2);
        const auto& ax = cfg.scenario.translational.axis;
        auto val = [&](int a) {
          return f == 0 ? ax[a].level[el].M : (f == 1 ? ax[a].level[el].L : ax[a].k[el]);
        };
        if (val(0) != val(1) || val(0) != val(2)) {
          throw ConfigError("config key '" + key + "': the axes have different " + name +
                            " (per-axis overrides); sample " + def.name + "_x, " +
                            def.name + "_y, " + def.name + "_z separately");
        }
      }
      plan.params.push_back({r, el, name, d, -1, e.param.name()});
    }
  }
  // The design columns, after the drawn dimensions (whose sampler coordinates are then
  // those of the same config without a design).
  if (plan.design) {
    const Design& dz = *plan.design;
    for (std::size_t c = 0; c < dz.columns.size(); ++c) {
      const ParamRef& col = dz.columns[c].param;
      const ParamDef& def = *col.def;
      for (const SampleEntry& e : cfg.samples) {
        if (params_overlap(*e.param.def, e.param.element, def, col.element)) {
          throw ConfigError(
              "config key 'sample." + e.param.name() + "' (" + e.origin + "): '" +
              dz.columns[c].key + "' is also a column of design file '" + dz.path +
              "'; a parameter comes from the design or from a distribution, "
              "not both");
        }
      }
      std::vector<int> elements;
      if (col.element >= 0 || def.kind == ParamKind::kReal) {
        elements.push_back(std::max(col.element, 0));
      } else {
        elements = {0, 1, 2};  // a whole list key: the cell fills every entry
      }
      for (int el : elements) {
        ParamRef r{&def, def.kind == ParamKind::kReal ? -1 : el};
        plan.params.push_back({r, el, r.name(), Distribution{}, static_cast<int>(c), ""});
      }
    }
  }
  plan.sweep = make_sweep(cfg);
  for (const SampledParam& sp : plan.params) {
    for (const SweepAxis& ax : plan.sweep.axes) {
      if (sweep_touches(ax, sp) && sp.from_design()) {
        throw ConfigError("design file '" + plan.design->path + "': column '" +
                          plan.design->columns[sp.design_column].key + "' is swept in " +
                          "[sweep] ('sweep." + ax.name +
                          "'); a design gives absolute values: remove the column or the "
                          "sweep entry");
      }
      if (sweep_touches(ax, sp) && !sp.dist.is_scale()) {
        throw ConfigError("config key 'sample." + sp.name + "': '" + ax.name +
                          "' is swept; sample it only with a scale_* distribution (which "
                          "multiplies the swept value)");
      }
    }
  }
  // A value given for a key that a non-scale distribution then replaces has no effect:
  // one warning per key, naming every sampled parameter (axis) or design column that
  // replaces it.
  for (const auto& [ref, origin] : cfg.explicit_params) {
    std::string by, first;
    bool design = false;
    for (const SampledParam& sp : plan.params) {
      if (sp.dist.is_scale() ||
          !params_overlap(*ref.def, ref.element, *sp.ref.def,
                          sp.ref.def->kind == ParamKind::kReal ? -1 : sp.element))
        continue;
      if (!by.empty()) by += ", ";
      if (first.empty()) first = sp.name;
      if (sp.from_design()) {
        design = true;
        by += "'" + plan.design->columns[sp.design_column].key + "'";
      } else {
        by += sp.name + " = " + sp.dist.text();
      }
    }
    if (by.empty()) continue;
    std::string w = "'" + ref.name() + "' (" + origin + ") has no effect: ";
    if (design) {
      w += "column " + by + " of design file '" + plan.design->path + "' replaces it";
    } else {
      w += "[sample] " + by +
           " replaces it (use a scale_* distribution, or set sample." + first +
           " instead)";
    }
    plan.warnings.push_back(w);
  }
  // Every sweep point must be a valid scenario: a bad swept value is a config error.
  for (std::uint64_t p = 0; p < plan.sweep.points.size(); ++p) {
    try {
      apply_sweep_point(plan.config.scenario, plan.sweep, p).validate();
    } catch (const std::invalid_argument& e) {
      std::string at;
      for (std::size_t a = 0; a < plan.sweep.axes.size(); ++a)
        at += (a ? ", " : "") + plan.sweep.axes[a].name + " = " +
              format_real(plan.sweep.points[p][a]);
      throw ConfigError("sweep point " + std::to_string(p) + " (" + at +
                        ") is invalid: " + e.what());
    }
  }
  if (plan.sampler_kind == SamplerKind::kSaltelli) {
    // Saltelli's design (docs/design.md, "Sensitivity indices").
    const std::size_t g = plan.groups().size();
    if (plan.design)
      throw ConfigError(
          "config key 'study.sampler' = saltelli cannot be combined with [sample] design "
          "(the design's rows are not a Saltelli design)");
    if (g == 0)
      throw ConfigError(
          "config key 'study.sampler' = saltelli needs at least one [sample] parameter");
    const std::uint64_t per = plan.replicates * (g + 2);  // samples per base point
    if (plan.n_samples % per != 0 || plan.n_samples / per < 2)
      throw ConfigError(
          "config key 'study.samples' = " + std::to_string(plan.n_samples) +
          ": study.sampler = saltelli needs R N (k + 2) samples with N >= 2 base points "
          "for the k = " + std::to_string(g) + " [sample] parameters and R = " +
          std::to_string(plan.replicates) + " study.replicates (a multiple of " +
          std::to_string(per) + "; quadmc sensitivity sets it)");
    if (2 * static_cast<int>(plan.drawn_dims()) > sobol_max_dims())
      throw ConfigError("config key 'study.sampler' = saltelli draws 2 x " +
                        std::to_string(plan.drawn_dims()) +
                        " sobol dimensions, more than the " +
                        std::to_string(sobol_max_dims()) + " supported");
  }
  if (plan.sampler_kind == SamplerKind::kSobol &&
      static_cast<int>(plan.drawn_dims()) > sobol_max_dims()) {
    throw ConfigError("config key 'study.sampler' = sobol supports at most " +
                      std::to_string(sobol_max_dims()) +
                      " sampled dimensions, the study has " +
                      std::to_string(plan.drawn_dims()));
  }
  // Refuses bad criteria before any simulation; warns about skipped ones.
  (void)parse_study_criteria(plan, &plan.warnings);
  return plan;
}

namespace {

std::size_t checked_drawn_dims(const StudyPlan& plan) {
  if (plan.config.design.active() && !plan.design)
    throw std::logic_error("SampleGenerator: the plan's design '" +
                           plan.config.design.path + "' was not read (DesignUse::kSkip)");
  return plan.drawn_dims();
}

}  // namespace

// The sampler of the plan's drawn dimensions: for saltelli the sobol sampler of the 2d
// dimensions of (A, B) over the N base points.
Sampler plan_sampler(const StudyPlan& plan, std::size_t drawn, std::uint64_t r = 0) {
  if (plan.sampler_kind == SamplerKind::kSaltelli)
    return Sampler(SamplerKind::kSobol, saltelli_replicate_seed(plan.seed, r),
                   plan.saltelli_base(), 2 * static_cast<int>(drawn));
  return Sampler(plan.sampler_kind, plan.seed, plan.n_samples, static_cast<int>(drawn));
}

std::uint64_t saltelli_replicate_seed(std::uint64_t seed, std::uint64_t r) {
  // Sample indices stay below 2^63 (study.samples <= 10^8): no sample's seed is this.
  constexpr std::uint64_t kReplicateIndex = std::uint64_t{1} << 63;
  return r == 0 ? seed : sample_seed(seed, kReplicateIndex + r);
}

std::vector<ParamGroup> StudyPlan::groups() const {
  std::vector<ParamGroup> g;
  for (std::size_t j = 0; j < drawn_dims(); ++j) {
    if (g.empty() || g.back().name != params[j].entry) g.push_back({params[j].entry, {}});
    g.back().dims.push_back(j);
  }
  return g;
}

std::uint64_t StudyPlan::saltelli_base() const {
  if (sampler_kind != SamplerKind::kSaltelli) return 0;
  return n_samples / (replicates * (groups().size() + 2));
}

void SampleGenerator::unit_point(std::uint64_t i, double* out) const {
  if (plan_->sampler_kind != SamplerKind::kSaltelli) {
    sampler_.point(i, out);
    return;
  }
  if (i >= plan_->n_samples)
    throw std::out_of_range("sample " + std::to_string(i) + " is beyond the " +
                            std::to_string(plan_->n_samples) + " samples of the study");
  thread_local std::vector<double> ab;  // grows once per thread
  if (ab.size() < 2 * drawn_) ab.resize(2 * drawn_);
  const std::uint64_t per = base_n_ * (group_count_ + 2);  // samples per replicate
  const std::uint64_t r = i / per, block = (i % per) / base_n_;
  (r == 0 ? sampler_ : replicas_[r - 1]).point(i % base_n_, ab.data());
  for (std::size_t d = 0; d < drawn_; ++d) {
    const bool from_b =
        block == 1 ||
        (block >= 2 && static_cast<std::uint64_t>(group_of_[d]) == block - 2);
    out[d] = ab[from_b ? drawn_ + d : d];
  }
}

SampleGenerator::SampleGenerator(const StudyPlan& plan)
    : plan_(&plan),
      drawn_(checked_drawn_dims(plan)),
      sampler_(plan_sampler(plan, drawn_)) {
  if (plan.sampler_kind == SamplerKind::kSaltelli) {
    base_n_ = plan.saltelli_base();
    group_of_.resize(drawn_);
    const auto groups = plan.groups();
    group_count_ = groups.size();
    for (std::uint64_t r = 1; r < plan.replicates; ++r)
      replicas_.push_back(plan_sampler(plan, drawn_, r));
    for (std::size_t g = 0; g < groups.size(); ++g)
      for (std::size_t d : groups[g].dims) group_of_[d] = static_cast<int>(g);
  }
  const std::uint64_t P = std::min<std::uint64_t>(plan.n_points(), kCachedPoints);
  points_.reserve(P);
  for (std::uint64_t p = 0; p < P; ++p)
    points_.push_back(apply_sweep_point(plan.config.scenario, plan.sweep, p));
  const std::size_t d = plan.params.size();
  nominal_.resize(P * d);
  for (std::uint64_t p = 0; p < P; ++p)
    for (std::size_t j = 0; j < d; ++j)
      nominal_[p * d + j] =
          get_param(points_[p], plan.params[j].ref, plan.params[j].element);
}

Scenario SampleGenerator::point_scenario(std::uint64_t p) const {
  if (p < points_.size()) return points_[p];
  return apply_sweep_point(plan_->config.scenario, plan_->sweep, p);
}

void SampleGenerator::fill_scenario(std::uint64_t i, std::uint64_t p,
                                    Scenario& out) const {
  if (p < points_.size()) {
    out = points_[p];
  } else {
    out = apply_sweep_point(plan_->config.scenario, plan_->sweep, p);
  }
  out.noise_seed = seed_of(i);
  const std::size_t d = plan_->params.size();
  if (d == 0) return;
  thread_local std::vector<double> v;  // grows once per thread
  if (v.size() < d) v.resize(d);
  values(i, p, v.data());
  for (std::size_t j = 0; j < d; ++j) {
    const SampledParam& sp = plan_->params[j];
    set_param_value(out, sp.ref, sp.element, v[j]);
  }
}

std::vector<double> SampleGenerator::values(std::uint64_t i, std::uint64_t p) const {
  std::vector<double> v(plan_->params.size());
  values(i, p, v.data());
  return v;
}

void SampleGenerator::values(std::uint64_t i, std::uint64_t p, double* out) const {
  const std::size_t d = plan_->params.size();
  if (d == 0) return;
  // Design columns: row i, the same at every sweep point (a design column is not swept).
  if (drawn_ < d && i >= plan_->design->rows())
    throw std::out_of_range("sample " + std::to_string(i) + " is beyond the " +
                            std::to_string(plan_->design->rows()) +
                            " rows of the design");
  for (std::size_t j = drawn_; j < d; ++j)
    out[j] =
        plan_->design->value(i, static_cast<std::size_t>(plan_->params[j].design_column));
  if (drawn_ == 0) return;
  thread_local std::vector<double> u;  // grows once per thread
  if (u.size() < drawn_) u.resize(drawn_);
  unit_point(i, u.data());
  // The nominal values are those of the point before any sampled value is applied: a
  // scale_* distribution multiplies them.
  if (p < points_.size()) {
    const double* nominal = nominal_.data() + p * d;
    for (std::size_t j = 0; j < drawn_; ++j)
      out[j] = plan_->params[j].dist.sample(u[j], nominal[j]);
    return;
  }
  thread_local Scenario point;
  point = apply_sweep_point(plan_->config.scenario, plan_->sweep, p);
  for (std::size_t j = 0; j < drawn_; ++j) {
    const SampledParam& sp = plan_->params[j];
    out[j] = sp.dist.sample(u[j], get_param(point, sp.ref, sp.element));
  }
}

Scenario SampleGenerator::scenario(const std::vector<double>& values,
                                   std::uint64_t p) const {
  Scenario sc = point_scenario(p);
  for (std::size_t j = 0; j < plan_->params.size(); ++j) {
    const SampledParam& p = plan_->params[j];
    set_param_value(sc, p.ref, p.element, values[j]);
  }
  return sc;
}

}  // namespace quadmc
