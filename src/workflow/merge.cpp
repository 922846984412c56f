#include "quadmc/workflow/merge.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>

#include "io/h5.hpp"
#include "quadmc/io/study_reader.hpp"
#include "quadmc/io/study_writer.hpp"
#include "quadmc/sim/plant_info.hpp"
#include "quadmc/study/config_file.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/study/shard.hpp"
#include "quadmc/study/study_plan.hpp"
#include "quadmc/workflow/errors.hpp"
#include "quadmc/workflow/output_file.hpp"

namespace quadmc {

namespace {

// The root attributes of one shard file.
struct Part {
  std::string path, config, version, shard;
  std::string design_sha1;  ///< "" without a design
  std::string final_path;   ///< the name given (path may be its .partial)
  std::uint64_t seed{0}, n_samples{0}, index{0}, count{1}, begin{0}, end{0};
  bool complete{false};
  Throughput tp;
};

Part read_part(const std::string& path) {
  Part p;
  p.path = path;
  try {
    h5::File f = h5::File::open(path, false);
    const H5::Group root = f.root();
    if (!h5::has_attr(root, "shard_count") || !h5::has_attr(root, "config"))
      throw ConfigError("'" + path + "' is not a quadmc study file");
    p.config = h5::get_attr_string(root, "config");
    p.version = h5::get_attr_string(root, "quadmc_version");
    if (h5::has_attr(root, "design_sha1"))
      p.design_sha1 = h5::get_attr_string(root, "design_sha1");
    p.seed = h5::get_attr_uint64(root, "seed");
    p.n_samples = h5::get_attr_uint64(root, "n_samples");
    p.index = h5::get_attr_uint64(root, "shard_index");
    p.count = h5::get_attr_uint64(root, "shard_count");
    p.begin = h5::get_attr_uint64(root, "shard_begin");
    p.end = h5::get_attr_uint64(root, "shard_end");
    std::int64_t c = 0;
    root.openAttribute("complete").read(H5::PredType::NATIVE_INT64, &c);
    p.complete = c == 1;
    p.tp.wall_time_s = h5::get_attr_double(root, "wall_time_s");
    p.tp.cpu_time_s = h5::get_attr_double(root, "cpu_time_s");
    p.tp.simulated_s = h5::get_attr_double(root, "simulated_s");
    p.tp.sim_steps = h5::get_attr_uint64(root, "sim_steps");
    p.tp.simulations = h5::get_attr_uint64(root, "simulations");
  } catch (const ConfigError&) {
    throw;
  } catch (...) {  // unreadable (HDF5's C++ exceptions too): bad input, exit 2 (38.18)
    throw ConfigError("cannot read part '" + path + "': " + h5::current_exception_message());
  }
  p.shard = std::to_string(p.index) + "/" + std::to_string(p.count);
  return p;
}

// Refuses parts that do not form one complete study.
void check_parts(const std::vector<Part>& parts) {
  const Part& first = parts.front();
  for (const Part& p : parts) {
    if (p.config != first.config)
      throw ConfigError("'" + p.path + "' and '" + first.path +
                        "' come from different configs: " +
                        first_differing_line(first.config, p.config));
    if (p.seed != first.seed)
      throw ConfigError("'" + p.path + "' has seed " + std::to_string(p.seed) + ", '" +
                        first.path + "' has " + std::to_string(first.seed));
    if (p.version != first.version)
      throw ConfigError("'" + p.path + "' was written by quadmc " + p.version + ", '" +
                        first.path + "' by " + first.version);
    if (p.count != first.count)
      throw ConfigError("'" + p.path + "' is shard " + p.shard + ", '" + first.path +
                        "' is shard " + first.shard + ": different partitions");
    if (!p.complete) {
      std::string out = p.final_path.empty() ? p.path : p.final_path;
      const std::string sfx = ".partial";
      if (out.size() > sfx.size() &&
          out.compare(out.size() - sfx.size(), sfx.size(), sfx) == 0)
        out.resize(out.size() - sfx.size());
      throw ConfigError("'" + p.path + "' (shard " + p.shard +
                        ") is incomplete; finish it with quadmc run STUDY.ini --shard " +
                        p.shard + " --resume --out " + out);
    }
  }
  std::map<std::uint64_t, const Part*> by_index;
  for (const Part& p : parts) {
    const auto [it, fresh] = by_index.emplace(p.index, &p);
    if (!fresh)
      throw ConfigError("shard " + p.shard + " given twice: '" + it->second->path +
                        "' and '" + p.path + "'");
  }
  std::string missing;
  for (std::uint64_t k = 0; k < first.count; ++k) {
    if (by_index.count(k)) continue;
    const Shard s = make_shard(k, first.count, first.n_samples);
    missing += (missing.empty() ? "" : "; ") + s.label() + " (samples " +
               std::to_string(s.begin) + ".." + std::to_string(s.end - 1) + ")";
  }
  if (!missing.empty()) throw ConfigError("missing shards: " + missing);
}

}  // namespace

MergeReport merge_shards(const MergeRequest& rq) {
  if (rq.parts.empty()) throw ConfigError("no part files given");
  if (rq.out.empty()) throw ConfigError("--out FILE is required");
  for (const auto& p : rq.parts) {
    if (p == rq.out || same_file(p, rq.out) || same_file(p, partial_path(rq.out)))
      throw ConfigError("--out '" + rq.out + "' is also the input part '" + p + "'");
    if (!file_exists(p) && !file_exists(partial_path(p)))
      throw ConfigError("part '" + p + "' does not exist");
  }
  if (file_exists(rq.out) && !rq.force)
    throw OutputError("'" + rq.out + "' exists; use --force to overwrite");

  std::vector<Part> parts;
  for (const auto& p : rq.parts) {
    // An unfinished shard is still its .partial file (or being written).
    const bool unfinished = !file_exists(p);
    const std::string path = unfinished ? partial_path(p) : p;
    check_not_being_written(path);
    parts.push_back(read_part(path));
    if (unfinished) parts.back().complete = false;
    parts.back().final_path = p;
  }
  check_parts(parts);
  const Part& first = parts.front();
  // Rebuild the plan from the stored config; it generates the same samples.
  StudyPlan plan;
  try {
    plan = make_plan(build_config(read_ini_text(first.config, first.path + ":config")));
  } catch (const std::invalid_argument& e) {
    throw ConfigError("cannot rebuild the study from '" + first.path + "': " + e.what());
  }
  // The merged /samples are regenerated from the design file: it must be the one every
  // part was run with.
  for (const Part& part : parts)
    check_design_hash(plan, part.design_sha1, "'" + part.path + "'");
  for (const auto& r : rq.requirements) add_requirement(plan.config, r);
  (void)parse_study_criteria(plan);
  const std::uint64_t N = plan.n_samples, P = plan.n_points();
  MergeReport report;
  StudyResults results;
  results.reset(plan.variants.size(), P * N);
  Throughput tp;
  const std::string partial = partial_path(rq.out);
  bool owned = false;  // the temporary is ours to remove (not a refused planted link)
  try {
    for (const Part& part : parts) {
      if (rq.stop && rq.stop->load()) throw Interrupted("interrupted; no file written");
      try {
        read_result_rows(part.path, plan, part.begin, part.end, results);
      } catch (const ConfigError&) {
        throw;
      } catch (...) {  // a part that cannot be read is bad input, exit 2 (38.18)
        throw ConfigError("cannot read the results of part '" + part.path +
                          "': " + h5::current_exception_message());
      }
      tp.wall_time_s += part.tp.wall_time_s;
      tp.cpu_time_s += part.tp.cpu_time_s;
      tp.simulated_s += part.tp.simulated_s;
      tp.sim_steps += part.tp.sim_steps;
      tp.simulations += part.tp.simulations;
    }
    check_writable(rq.out);
    // Written as FILE.partial under a lock and renamed when complete.
    const OutputLock lock(partial);
    owned = true;
    const SampleGenerator gen(plan);
    {  // closed before the rename
      // The merged file records the merge command but the parts' (identical) config text.
      StudyWriter w = StudyWriter::create(partial, plan, gen,
                                          Provenance{rq.command_line, first.config});
      w.write_block(results, 0, N);
      for (const Part& part : parts) w.copy_traces_from(part.path);  // computed there
      const WorkCount totals = count_work(plan, gen, results);
      report.criteria = evaluate_criteria(plan, parse_study_criteria(plan), results);
      if (!plan.config.criteria.empty()) w.write_criteria(report.criteria);
      w.finish(results, tp, true, &totals);
      std::string parts_list;
      for (const auto& p : parts) parts_list += (parts_list.empty() ? "" : ",") + p.path;
      w.set_root_attr("merged_from", parts_list);
    }
    if (rq.stop && rq.stop->load()) throw Interrupted("interrupted; no file written");
    if (std::rename(partial.c_str(), rq.out.c_str()) != 0)
      throw OutputError("cannot rename '" + partial + "' to '" + rq.out +
                        "': " + std::strerror(errno));
  } catch (const ConfigError&) {
    throw;
  } catch (const Interrupted&) {
    if (owned) std::remove(partial.c_str());
    throw;
  } catch (const OutputError&) {
    if (owned) std::remove(partial.c_str());  // a failed merge leaves no half-written file
    throw;
  } catch (...) {
    if (owned) std::remove(partial.c_str());
    throw OutputError(h5::current_exception_message());
  }
  report.parts = parts.size();
  report.shard_count = first.count;
  report.n_samples = N;
  report.n_points = P;
  report.variants = plan.variants.size();
  report.out = rq.out;
  report.plan = std::move(plan);
  return report;
}

}  // namespace quadmc
