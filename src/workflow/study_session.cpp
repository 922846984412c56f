#include "quadmc/workflow/study_session.hpp"

#include <omp.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "io/h5.hpp"
#include "quadmc/study/config_file.hpp"
#include "quadmc/study/parameters.hpp"
#include "quadmc/workflow/errors.hpp"
#include "quadmc/workflow/output_file.hpp"

namespace quadmc {

namespace {

double wall_seconds() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

constexpr std::uint8_t kNotRun = static_cast<std::uint8_t>(Status::kNotRun);

// A study keeps every result row in memory (status, metrics, message): refuse one that
// cannot fit instead of failing after a long set-up.
// Bytes of one trace row, an upper bound: 64 doubles (the quadrotor with every optional
// column, mixer, sensors, drag and actuator stages, declares about 57).
constexpr double kTraceRowBytes = 64 * 8;

void check_memory(const StudyPlan& plan) {
  const double rows = static_cast<double>(plan.n_points()) *
                      static_cast<double>(plan.n_samples) *
                      static_cast<double>(plan.variants.size());
  const double row_bytes = rows * static_cast<double>(kStudyRowBytes);
  // The traces of a block are held until written: at most study.traces samples at every
  // point, each variant, each (steps / trace_stride + 1) rows (issue 38.11).
  const double traced = static_cast<double>(
      std::min<std::uint64_t>(static_cast<std::uint64_t>(plan.config.study.traces),
                              plan.n_samples));
  double trace_rows = 0.0;
  if (traced > 0) {
    for (std::uint64_t p = 0; p < plan.n_points(); ++p) {
      const Scenario sc = apply_sweep_point(plan.config.scenario, plan.sweep, p);
      trace_rows += static_cast<double>(sc.steps() / sc.sim.trace_stride + 1);
    }
  }
  const double trace_bytes =
      traced * static_cast<double>(plan.variants.size()) * trace_rows * kTraceRowBytes;
  const double bytes = row_bytes + trace_bytes;
  // The machine's memory, or the process's address-space limit (ulimit -v) if lower.
  double mem = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) *
               static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  struct rlimit lim {};
  if (::getrlimit(RLIMIT_AS, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY)
    mem = std::min(mem, static_cast<double>(lim.rlim_cur));
  if (mem > 0 && bytes > 0.8 * mem) {
    char buf[600];
    if (trace_bytes > row_bytes) {
      std::snprintf(
          buf, sizeof buf,
          "study.traces = %.0f traced samples x %zu variant(s) x %.4g trace rows need up "
          "to %.1f GB of memory (%.0f bytes a row), more than 80 %% of the %.1f GB this "
          "process may use: trace fewer samples (study.traces), raise "
          "output.trace_stride or shorten the run",
          traced, plan.variants.size(), trace_rows, trace_bytes / 1e9, kTraceRowBytes,
          mem / 1e9);
    } else {
      std::snprintf(
          buf, sizeof buf,
          "study.samples = %llu x %llu sweep point(s) x %zu variant(s) = %.4g result "
          "rows need %.1f GB of memory (%zu bytes each), more than 80 %% of the %.1f GB "
          "this process may use: run fewer samples, points or variants",
          static_cast<unsigned long long>(plan.n_samples),
          static_cast<unsigned long long>(plan.n_points()), plan.variants.size(), rows,
          bytes / 1e9, kStudyRowBytes, mem / 1e9);
    }
    throw ConfigError(buf);
  }
}

}  // namespace

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string StudyReport::brief() const {
  const Throughput& t = throughput;
  const std::string where = ranks > 1 ? std::to_string(ranks) + " MPI ranks x " +
                                            std::to_string(threads) + " threads"
                                      : std::to_string(threads) + " threads";
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "quadmc run: %llu simulations, %.4g simulated s, wall %.3f s, CPU %.3f "
                "s, %.3g closed-loop steps per CPU-second (%s) -> %s",
                static_cast<unsigned long long>(t.simulations), t.simulated_s,
                t.wall_time_s, t.cpu_time_s,
                t.cpu_time_s > 0 ? static_cast<double>(t.sim_steps) / t.cpu_time_s : 0.0,
                where.c_str(), out.c_str());
  return buf;
}

namespace {

// A [sample] whose draws are all invalid (`fixed(-1)` on a mass, `lognormal(0, 1e308)`:
// every case would end status invalid, nothing simulated) is refused before the run
// (issue 38.12). Checked on the first (up to 64) cases of the run's samples at point 0;
// a study with some valid cases runs and warns about the invalid ones as before.
void check_some_case_valid(const StudyPlan& plan, const SampleGenerator& gen,
                           const Shard& shard) {
  if (plan.params.empty()) return;
  const std::uint64_t first = shard.active() ? shard.begin : 0;
  const std::uint64_t last = shard.active() ? shard.end : plan.n_samples;
  const std::uint64_t n = std::min<std::uint64_t>(last - first, 64);
  std::string why;
  Scenario sc;
  for (std::uint64_t i = first; i < first + n; ++i) {
    try {
      gen.fill_scenario(i, 0, sc);
      sc.validate();
      return;  // a valid case
    } catch (const std::invalid_argument& e) {
      if (why.empty()) why = e.what();
    }
  }
  if (n == 0) return;
  std::string sampled;
  for (const auto& e : plan.config.samples)
    sampled += (sampled.empty() ? "" : ", ") + e.param.name() + " = " + e.distribution;
  throw ConfigError("every one of the first " + std::to_string(n) +
                    " sampled cases is invalid (e.g. " + why + "), so no case would be " +
                    "simulated: check the [sample] distributions" +
                    (sampled.empty() ? std::string() : " (" + sampled + ")") +
                    (plan.design ? " and the design file '" + plan.design->path + "'"
                                 : std::string()));
}

}  // namespace

StudySession::StudySession(const StudyRequest& request) : request_(request) {
  std::vector<std::string> sets = request.sets;
  if (request.samples) {
    if (*request.samples < 1)
      throw ConfigError("--samples " + std::to_string(*request.samples) +
                        " must be >= 1");
    sets.push_back("study.samples=" + std::to_string(*request.samples));
  }
  if (request.seed) sets.push_back("study.seed=" + *request.seed);
  if (request.threads < 0 || request.threads > 1024)
    throw ConfigError("--threads " + std::to_string(request.threads) +
                      " must be in [1, 1024]");
  threads_ = request.threads > 0 ? request.threads : omp_get_num_procs();
  try {
    Config cfg = load_config(request.config, sets);
    for (const auto& r : request.requirements) add_requirement(cfg, r);
    plan_ = std::make_unique<StudyPlan>(make_plan(cfg));
    if (!request.shard.empty()) shard_ = parse_shard(request.shard, plan_->n_samples);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  check_memory(*plan_);
  gen_ = std::make_unique<SampleGenerator>(*plan_);
  check_some_case_valid(*plan_, *gen_, shard_);
  out_ = request.out;
}

StudySession::~StudySession() = default;

void StudySession::open() {
  if (out_.empty()) {
    out_ =
        default_output_path(plan_->config.study.name +
                            (shard_.active() ? ".shard-" + std::to_string(shard_.index) +
                                                   "-of-" + std::to_string(shard_.count)
                                             : std::string()));
  }
  partial_ = partial_path(out_);
  if (same_file(out_, request_.config) || same_file(partial_, request_.config))
    throw ConfigError("--out '" + out_ + "' is the config file '" + request_.config +
                      "'");
  if (plan_->design &&
      (same_file(out_, plan_->design->path) || same_file(partial_, plan_->design->path)))
    throw ConfigError("--out '" + out_ + "' is the design file '" + plan_->design->path +
                      "'");
  const bool resume = request_.mode == StudyRequest::Mode::kResume;
  const bool exists = file_exists(out_), interrupted = file_exists(partial_);
  if (request_.mode == StudyRequest::Mode::kCreate) {
    if (exists)
      throw OutputError("'" + out_ +
                        "' exists; use --resume to finish it or --force to overwrite");
    if (interrupted) {
      const OutputLock probe(partial_);  // "in use by pid N" while another run writes it
      throw OutputError("'" + partial_ +
                        "' holds an unfinished run of this output; use " +
                        "--resume to finish it or --force to start over");
    }
  }
  if (resume && !exists && !interrupted)
    throw ConfigError("--resume: '" + out_ + "' does not exist");
  check_writable(out_);
  // The study is written to FILE.partial under an exclusive lock and renamed over FILE
  // when complete: a previous FILE stays intact until then, a second writer is refused.
  lock_ = std::make_unique<OutputLock>(partial_);
  results_.reset(plan_->variants.size(), plan_->n_points() * plan_->n_samples);
  bool copied = false;
  try {
    if (resume) {
      if (!interrupted) {  // a complete (or older, unrenamed) FILE: continue a copy
        // checked under the name the user gave, before the copy (issue 37.5)
        StudyWriter::check_resumable(out_, *plan_, shard_);
        std::filesystem::copy_file(out_, partial_,
                                   std::filesystem::copy_options::overwrite_existing);
        copied = true;
      }
      writer_.emplace(StudyWriter::resume(partial_, *plan_, results_, shard_, threads_));
    } else {
      writer_.emplace(StudyWriter::create(
          partial_, *plan_, *gen_,
          Provenance{request_.command_line, plan_->config.resolved_ini()}, shard_,
          threads_));
    }
  } catch (...) {
    // A refused resume leaves the files as they were.
    if (copied || lock_->created()) std::remove(partial_.c_str());
    lock_.reset();
    try {
      throw;
    } catch (const ConfigError&) {
      throw;
    } catch (const h5::Error& e) {
      // An unreadable file given to --resume is bad input; otherwise the output failed.
      if (resume) throw ConfigError(e.what());
      throw OutputError(e.what());
    } catch (const std::filesystem::filesystem_error& e) {
      throw OutputError(std::string("cannot copy '") + out_ +
                        "' to resume it: " + e.what());
    } catch (...) {
      throw OutputError(h5::current_exception_message());
    }
  }
}

void StudySession::discard() {
  writer_.reset();
  if (lock_ && request_.mode != StudyRequest::Mode::kResume)
    std::remove(partial_.c_str());
  lock_.reset();
}

void StudySession::start_clock() {
  wall0_ = wall_seconds();
  cpu0_ = process_cpu_seconds();
  last_flush_ = wall0_;
}

void StudySession::finished_block(std::uint64_t i0, std::uint64_t i1,
                                  std::map<std::uint64_t, std::vector<Trace>>& traces) {
  if (!write_error_.empty()) return;
  if (!pending_rows_.empty() && pending_rows_.back().second == i0) {
    pending_rows_.back().second = i1;  // blocks of one process arrive in sample order
  } else {
    pending_rows_.emplace_back(i0, i1);
  }
  pending_traces_.merge(traces);
  if (wall_seconds() - last_flush_ >= request_.flush_interval_s) flush_pending();
  if (request_.crash_after > 0 && results_.simulations >= request_.crash_after)
    std::_Exit(137);
}

namespace {

// An upper bound of the bytes a flush of the pending rows and traces adds to the file:
// twice their raw size (a compressed chunk may grow, and HDF5 does not reuse the space a
// rewritten chunk leaves within a session), the frontier chunk of every result dataset
// rewritten whole (1024 rows of the widest row), and 1 MiB of metadata.
std::uint64_t flush_bound(const StudyResults& results, std::uint64_t n_samples,
                          const std::vector<std::pair<std::uint64_t, std::uint64_t>>& rows,
                          const std::map<std::uint64_t, std::vector<Trace>>& traces) {
  std::uint64_t raw = 0;
  const std::uint64_t N = std::max<std::uint64_t>(n_samples, 1);
  for (const auto& v : results.variants) {
    const std::uint64_t P = v.status.size() / N;
    for (const auto& [i0, i1] : rows)
      for (std::uint64_t p = 0; p < P; ++p)
        for (std::uint64_t i = i0; i < i1; ++i)
          raw += kMetricSlots * sizeof(double) + 1 + 16 + v.messages[p * N + i].size();
  }
  for (const auto& [row, per_variant] : traces)
    for (const Trace& tr : per_variant)
      for (const TraceColumn& c : tr.columns()) raw += c.data.size() * sizeof(double) + 4096;
  const std::uint64_t frontier =
      results.variants.size() * (kMetricSlots + 2) * std::min<std::uint64_t>(N, 1024) * 8;
  return 2 * raw + frontier + (1u << 20);
}

// "" when the file `path` has room for `bound` more bytes, on its file system and under
// the file size limit (RLIMIT_FSIZE); else the reason, as the system would say it. A
// flush that ran out of space half-way would leave HDF5 metadata pointing past the end of
// the file, and the .partial unreadable (issue 38.8): checked before, the file keeps every
// row flushed so far and --resume continues it on a disk with room.
std::string no_room(const std::string& path, std::uint64_t bound) {
  struct stat st {};
  const std::uint64_t size = ::stat(path.c_str(), &st) == 0 ? st.st_size : 0;
  struct rlimit lim {};
  if (::getrlimit(RLIMIT_FSIZE, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY &&
      size + bound > lim.rlim_cur)
    return std::string(std::strerror(EFBIG)) + " (the file size limit is " +
           std::to_string(lim.rlim_cur / 1024) + " kB, the next flush may need " +
           std::to_string((size + bound) / 1024) + " kB)";
  const std::string dir = std::filesystem::path(path).parent_path().empty()
                              ? std::string(".")
                              : std::filesystem::path(path).parent_path().string();
  struct statvfs fs {};
  if (::statvfs(dir.c_str(), &fs) == 0) {
    const std::uint64_t free_bytes =
        static_cast<std::uint64_t>(fs.f_bavail) * static_cast<std::uint64_t>(fs.f_frsize);
    if (free_bytes < bound)
      return std::string(std::strerror(ENOSPC)) + " (" + std::to_string(free_bytes / 1024) +
             " kB free, the next flush may need " + std::to_string(bound / 1024) + " kB)";
  }
  return "";
}

}  // namespace

void StudySession::flush_pending() {
  if (!write_error_.empty() || !writer_) return;
  if (!pending_rows_.empty() || !pending_traces_.empty()) {
    const std::string reason = no_room(
        partial_, flush_bound(results_, plan_->n_samples, pending_rows_, pending_traces_));
    if (!reason.empty()) {
      write_error_ = "cannot write '" + partial_ + "': " + reason +
                     "; it keeps every row flushed before (on a disk with room, --resume "
                     "continues it)";
      stop_.store(true);  // results can no longer be stored
      pending_traces_.clear();
      pending_rows_.clear();
      return;
    }
  }
  try {
    // Traces first: a crash in between leaves rows not_run, which --resume re-traces.
    for (const auto& [row, per_variant] : pending_traces_)
      writer_->write_traces(row, per_variant);
    for (const auto& [i0, i1] : pending_rows_) writer_->write_block(results_, i0, i1);
    writer_->flush();
  } catch (...) {
    write_error_ = h5::current_exception_message();
    stop_.store(true);  // results can no longer be stored
  }
  pending_traces_.clear();
  pending_rows_.clear();
  last_flush_ = wall_seconds();
}

bool StudySession::run() {
  start_clock();
  RunnerOptions opt;
  opt.threads = threads_;
  opt.block_samples =
      std::max<std::uint64_t>(64, 16 * static_cast<std::uint64_t>(threads_));
  opt.cancel = &stop_;
  opt.stop_after = request_.stop_after;
  if (shard_.active()) {
    opt.sample_begin = shard_.begin;
    opt.sample_end = shard_.end;
  }
  opt.progress = progress_;
  opt.on_block = [&](std::uint64_t i0, std::uint64_t i1,
                     std::map<std::uint64_t, std::vector<Trace>>& traces) {
    finished_block(i0, i1, traces);
  };
  complete_ = run_study(*plan_, *gen_, results_, opt);
  flush_pending();
  return complete_;
}

std::uint64_t StudySession::remaining() const {
  const std::uint64_t N = plan_->n_samples;
  std::uint64_t left = 0;
  for (const auto& v : results_.variants)
    for (std::uint64_t r = 0; r < v.status.size(); ++r) {
      const std::uint64_t i = r % N;
      const bool mine = !shard_.active() || (i >= shard_.begin && i < shard_.end);
      left += mine && v.status[r] == kNotRun;
    }
  return left;
}

bool StudySession::run(StudyDistributor& distributor) {
  start_clock();
  ranks_ = distributor.ranks();
  const std::uint64_t total = remaining(), N = plan_->n_samples;
  std::uint64_t done = 0;
  const BlockSink sink = [&](BlockResults& b, double remote_cpu_s) {
    store_block(b, N, results_);
    finished_block(b.i0, b.i1, b.traces);
    if (!write_error_.empty()) throw std::runtime_error(write_error_);
    remote_cpu_ += remote_cpu_s;
    done += b.rows.simulations;
    if (progress_) progress_(done, total);
  };
  try {
    complete_ = distributor.run(
        *plan_, *gen_, threads_, shard_,
        std::max<std::uint64_t>(64, 16 * static_cast<std::uint64_t>(threads_)), results_,
        sink, &stop_);
  } catch (...) {
    if (write_error_.empty()) write_error_ = h5::current_exception_message();
    complete_ = false;
  }
  flush_pending();
  return complete_;
}

StudyReport StudySession::finish() {
  StudyReport r;
  r.out = out_;
  r.threads = threads_;
  r.ranks = ranks_;
  Throughput& tp = r.throughput;
  tp.wall_time_s = wall_seconds() - wall0_;
  tp.cpu_time_s = process_cpu_seconds() - cpu0_ + remote_cpu_;
  tp.sim_steps = results_.sim_steps;
  tp.simulations = results_.simulations;
  tp.simulated_s = results_.simulated_s;
  if (!write_error_.empty()) throw OutputError(write_error_);
  {  // the summaries, comparisons and criteria: room for them first, as for a flush
    const std::uint64_t bound =
        results_.variants.size() * std::max<std::uint64_t>(plan_->n_points(), 1) *
            (kMetricSlots * 512 + 4096) +
        (1u << 20);
    const std::string reason = no_room(partial_, bound);
    if (!reason.empty())
      throw OutputError("cannot write the summaries to '" + partial_ + "': " + reason +
                        "; it keeps every row (on a disk with room, --resume finishes it)");
  }
  try {
    // The file's work counters from its rows: right even after a killed invocation.
    const WorkCount totals = count_work(*plan_, *gen_, results_);
    // Criteria on a complete study (a shard's are evaluated on the merged file).
    if (complete_ && !shard_.active()) {
      r.criteria = evaluate_criteria(*plan_, parse_study_criteria(*plan_), results_);
      if (!plan_->config.criteria.empty()) writer_->write_criteria(r.criteria);
    }
    writer_->finish(results_, tp, complete_, &totals);
    writer_.reset();  // closes the file
    if (complete_ && std::rename(partial_.c_str(), out_.c_str()) != 0)
      throw OutputError("cannot rename '" + partial_ + "' to '" + out_ +
                        "': " + std::strerror(errno));
  } catch (const OutputError&) {
    throw;
  } catch (...) {
    throw OutputError(h5::current_exception_message());
  }
  lock_.reset();  // a complete study is FILE; an incomplete one stays FILE.partial
  r.partial = partial_;
  r.complete = complete_;
  r.not_run = complete_ ? 0 : remaining();
  for (const auto& v : results_.variants)
    for (auto s : v.status) r.errors += s == static_cast<std::uint8_t>(Status::kError);
  // Invalid sampled cases, by the key their message names ("sampled scenario invalid:
  // KEY = VALUE violates ...").
  std::map<std::string, std::uint64_t> keys;
  if (!results_.variants.empty()) {
    const VariantResults& v0 = results_.variants.front();
    const std::string prefix = "sampled scenario invalid: ";
    for (std::size_t row = 0; row < v0.status.size(); ++row) {
      if (v0.status[row] == static_cast<std::uint8_t>(Status::kNotRun)) continue;
      ++r.cases;
      if (v0.status[row] != static_cast<std::uint8_t>(Status::kInvalid)) continue;
      ++r.invalid;
      std::string m = v0.messages[row];
      if (m.rfind(prefix, 0) == 0) m = m.substr(prefix.size());
      if (r.invalid_example.empty())
        r.invalid_example = "sample " + std::to_string(row % plan_->n_samples) + ": " + m;
      const auto eq = m.find(" = ");
      ++keys[eq == std::string::npos ? m.substr(0, m.find(' ')) : m.substr(0, eq)];
    }
  }
  for (const auto& [k, n] : keys)
    r.invalid_keys +=
        (r.invalid_keys.empty() ? "" : ", ") + k + " (" + std::to_string(n) + ")";
  return r;
}

std::string StudyReport::invalid_warning() const {
  if (invalid == 0) return "";
  return std::to_string(invalid) + " of " + std::to_string(cases) +
         " sampled cases are invalid (status invalid: not simulated, excluded from "
         "failure rates and comparisons), violating " +
         invalid_keys + "; first: " + invalid_example +
         ". A truncated distribution (truncnormal, scale_truncnormal) avoids them";
}

}  // namespace quadmc
