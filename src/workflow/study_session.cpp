#include "quadmc/workflow/study_session.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>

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
    plan_ = std::make_unique<StudyPlan>(make_plan(load_config(request.config, sets)));
    if (!request.shard.empty()) shard_ = parse_shard(request.shard, plan_->n_samples);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  gen_ = std::make_unique<SampleGenerator>(*plan_);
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
  const bool resume = request_.mode == StudyRequest::Mode::kResume;
  const bool exists = file_exists(out_);
  if (exists && request_.mode == StudyRequest::Mode::kCreate) {
    throw OutputError("'" + out_ +
                      "' exists; use --resume to finish it or --force to overwrite");
  }
  if (resume && !exists) throw ConfigError("--resume: '" + out_ + "' does not exist");
  check_writable(out_);
  results_.reset(plan_->variants.size(), plan_->n_points() * plan_->n_samples);
  try {
    if (resume) {
      writer_.emplace(StudyWriter::resume(out_, *plan_, results_, shard_));
    } else {
      writer_.emplace(StudyWriter::create(
          out_, *plan_, *gen_,
          Provenance{request_.command_line, plan_->config.resolved_ini()}, shard_));
    }
  } catch (const ConfigError&) {
    throw;
  } catch (const h5::Error& e) {
    // An unreadable file given to --resume is bad input; otherwise the output failed.
    if (resume) throw ConfigError(e.what());
    throw OutputError(e.what());
  } catch (const std::exception& e) {
    throw OutputError(e.what());
  }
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

void StudySession::flush_pending() {
  if (!write_error_.empty() || !writer_) return;
  try {
    // Traces first: a crash in between leaves rows not_run, which --resume re-traces.
    for (const auto& [row, per_variant] : pending_traces_)
      writer_->write_traces(row, per_variant);
    for (const auto& [i0, i1] : pending_rows_) writer_->write_block(results_, i0, i1);
    writer_->flush();
  } catch (const std::exception& e) {
    write_error_ = e.what();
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
  } catch (const std::exception& e) {
    if (write_error_.empty()) write_error_ = e.what();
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
  try {
    writer_->finish(results_, tp, complete_);
  } catch (const std::exception& e) {
    throw OutputError(e.what());
  }
  r.complete = complete_;
  r.not_run = complete_ ? 0 : remaining();
  for (const auto& v : results_.variants)
    for (auto s : v.status) r.errors += s == static_cast<std::uint8_t>(Status::kError);
  return r;
}

}  // namespace quadmc
