// quadmc run: a Monte Carlo study, every variant on every sampled case, to HDF5.

#include <omp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <optional>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "mpi_run.hpp"
#include "quadmc/io/study_writer.hpp"
#include "quadmc/study/runner.hpp"
#include "quadmc/study/study_plan.hpp"

namespace quadmc::cli {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted.store(true); }

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string format_duration(double s) {
  char buf[32];
  if (s < 120) {
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  } else if (s < 7200) {
    std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  }
  return buf;
}

}  // namespace

int cmd_run(int argc, char** argv, int argc0, char** argv0) {
  po::options_description desc(
      "usage: quadmc run STUDY.ini [--samples N] [--threads T] [--seed S] [--out FILE]\n"
      "                  [--set section.key=value]... [--resume | --force] [--quiet]\n"
      "\nRuns every study.variants entry on every sampled case (paired: the same "
      "sampled\n"
      "plant, disturbance and initial state for every variant) and writes statuses,\n"
      "metrics, summaries and paired comparisons to FILE (default results/<name>.h5).\n"
      "Ctrl-C flushes the results so far (exit 130); --resume finishes the "
      "study.\n\noptions");
  std::string config, out;
  std::vector<std::string> sets;
  long samples = -1, threads = 0;
  std::string seed, shard_text;
  bool resume = false, force = false, quiet = false;
  desc.add_options()("help,h", "show this help")(
      "samples,n", po::value(&samples), "number of samples (overrides study.samples)")(
      "threads,j", po::value(&threads), "OpenMP threads (default: all cores)")(
      "seed", po::value(&seed), "master seed (overrides study.seed)")(
      "out,o", po::value(&out), "output HDF5 file (default results/<study.name>.h5)")(
      "set", po::value(&sets)->composing(), "override a config key: section.key=value")(
      "shard", po::value(&shard_text),
      "run only shard k/n of the samples (job arrays; combine with quadmc merge)")(
      "resume", po::bool_switch(&resume), "finish an interrupted study in FILE")(
      "force", po::bool_switch(&force), "overwrite FILE if it exists")(
      "quiet,q", po::bool_switch(&quiet), "no progress display");
  std::uint64_t stop_after = 0;
  po::options_description hidden;
  hidden.add_options()("config", po::value(&config))(
      "debug-stop-after", po::value(&stop_after),
      "testing aid: act as if interrupted after this many simulations");
  po::variables_map vm;
  if (!parse_args(argc, argv, desc, hidden, {{"config", 1}}, "run", vm)) return kExitOk;
  if (config.empty()) throw CliError{kExitInvalid, "STUDY.ini is required"};
  if (resume && force)
    throw CliError{kExitInvalid, "--resume and --force exclude each other"};
  if (vm.count("samples")) {
    if (samples < 1) {
      throw CliError{kExitInvalid,
                     "--samples " + std::to_string(samples) + " must be >= 1"};
    }
    sets.push_back("study.samples=" + std::to_string(samples));
  }
  if (vm.count("seed")) sets.push_back("study.seed=" + seed);
  if (vm.count("threads") && (threads < 1 || threads > 1024)) {
    throw CliError{kExitInvalid,
                   "--threads " + std::to_string(threads) + " must be in [1, 1024]"};
  }
  const int n_threads = threads > 0 ? static_cast<int>(threads) : omp_get_num_procs();

  StudyPlan plan;
  try {
    plan = make_plan(load_config(config, sets));
    if (mpi::rank() == 0)
      for (const auto& w : plan.warnings)
        std::fprintf(stderr, "quadmc run: warning: %s\n", w.c_str());
  } catch (const std::invalid_argument& e) {
    throw CliError{kExitInvalid, e.what()};
  }
  Shard shard;
  if (vm.count("shard")) {
    try {
      shard = parse_shard(shard_text, plan.n_samples);
    } catch (const std::invalid_argument& e) {
      throw CliError{kExitInvalid, e.what()};
    }
  }
  if (out.empty()) {
    ::mkdir("results", 0755);
    out = "results/" + plan.config.study.name +
          (shard.active() ? ".shard-" + std::to_string(shard.index) + "-of-" +
                                std::to_string(shard.count)
                          : std::string()) +
          ".h5";
  }
  const bool distributed = mpi::distributed();
  const bool master = mpi::rank() == 0;
  const SampleGenerator gen(plan);
  StudyResults results;
  std::optional<StudyWriter> writer_holder;
  int setup_code = kExitOk;
  std::string setup_error;
  if (master) {  // only rank 0 touches the output file
    try {
      const bool exists = file_exists(out);
      if (exists && !resume && !force) {
        throw CliError{
            kExitOutput,
            "'" + out + "' exists; use --resume to finish it or --force to overwrite"};
      }
      if (resume && !exists)
        throw CliError{kExitInvalid, "--resume: '" + out + "' does not exist"};
      check_writable(out);
      results.reset(plan.variants.size(), plan.n_points() * plan.n_samples);
      try {
        if (resume) {
          writer_holder.emplace(StudyWriter::resume(out, plan, results, shard));
        } else {
          writer_holder.emplace(StudyWriter::create(
              out, plan, gen,
              Provenance{joined_command_line(argc0, argv0), plan.config.resolved_ini()},
              shard));
        }
      } catch (const ConfigError& e) {
        throw CliError{kExitInvalid, e.what()};
      } catch (const h5::Error& e) {
        // An unreadable file given to --resume is bad input; otherwise the output failed.
        throw CliError{resume ? kExitInvalid : kExitOutput, e.what()};
      } catch (const std::exception& e) {
        throw CliError{kExitOutput, e.what()};
      }
    } catch (const CliError& e) {
      setup_code = e.code;
      setup_error = e.message;
    }
  }
  mpi::broadcast(setup_code);
  if (setup_code != kExitOk) {
    if (master) throw CliError{setup_code, setup_error};
    return setup_code;
  }

  g_interrupted.store(false);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool show_progress = master && !quiet && ::isatty(STDERR_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpu_seconds();

  RunnerOptions opt;
  opt.threads = n_threads;
  opt.block_samples =
      std::max<std::uint64_t>(64, 16 * static_cast<std::uint64_t>(n_threads));
  opt.cancel = &g_interrupted;
  opt.stop_after = stop_after;
  if (shard.active()) {
    opt.sample_begin = shard.begin;
    opt.sample_end = shard.end;
  }
  if (show_progress) {
    opt.progress = [&](std::uint64_t done, std::uint64_t total) {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = el > 0 ? done / el : 0.0;
      const double eta = rate > 0 ? (total - done) / rate : 0.0;
      std::fprintf(stderr, "\r  %llu/%llu simulations  %.1f/s  ETA %s   ",
                   static_cast<unsigned long long>(done),
                   static_cast<unsigned long long>(total), rate,
                   format_duration(eta).c_str());
      std::fflush(stderr);
    };
  }
  if (distributed && !master) {
    mpi::run_worker(plan, gen, n_threads, &g_interrupted);
    mpi::barrier();  // rank 0 has finished the file
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    return g_interrupted.load() ? kExitInterrupted : kExitOk;
  }
  StudyWriter& writer = *writer_holder;
  std::string write_error;
  opt.on_block = [&](std::uint64_t i0, std::uint64_t i1,
                     std::map<std::uint64_t, std::vector<Trace>>& traces) {
    if (!write_error.empty()) return;
    try {
      // Traces first: a crash in between leaves rows not_run, which --resume re-traces.
      for (auto& [i, per_variant] : traces) writer.write_traces(i, per_variant);
      writer.write_block(results, i0, i1);
    } catch (const std::exception& e) {
      write_error = e.what();
      g_interrupted.store(true);  // stop: results can no longer be stored
    }
  };
  mpi::Totals totals;
  bool complete = false;
  if (distributed) {
    try {
      // Several blocks per rank so the dynamic hand-out balances the load.
      const std::uint64_t span =
          shard.active() ? shard.end - shard.begin : plan.n_samples;
      const std::uint64_t mpi_block = std::clamp<std::uint64_t>(
          span / (8 * static_cast<std::uint64_t>(mpi::size())), 1, opt.block_samples);
      complete = mpi::run_master(plan, gen, n_threads, shard, mpi_block, results, writer,
                                 &g_interrupted, opt.progress, totals);
    } catch (const std::exception& e) {
      write_error = e.what();
    }
  } else {
    complete = run_study(plan, gen, results, opt);
  }
  if (show_progress) std::fprintf(stderr, "\n");
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  Throughput tp;
  tp.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  tp.cpu_time_s = cpu_seconds() - c0;
  tp.sim_steps = results.sim_steps;
  tp.simulations = results.simulations;
  tp.simulated_s = results.simulated_s;
  if (distributed) {  // work of every rank: rank 0's process time plus the workers'
    tp.cpu_time_s += totals.cpu_s;
    tp.sim_steps = totals.sim_steps;
    tp.simulations = totals.simulations;
    tp.simulated_s = totals.simulated_s;
  }
  if (!write_error.empty()) {
    if (distributed) mpi::barrier();
    throw CliError{kExitOutput, write_error};
  }
  try {
    writer.finish(results, tp, complete);
  } catch (const std::exception& e) {
    if (distributed) mpi::barrier();
    throw CliError{kExitOutput, e.what()};
  }
  if (distributed) mpi::barrier();  // the workers may exit now
  std::printf(
      "quadmc run: %llu simulations, %.4g simulated s, wall %.3f s, CPU %.3f s, %.3g "
      "closed-loop steps per CPU-second (%s) -> %s\n",
      static_cast<unsigned long long>(tp.simulations), tp.simulated_s, tp.wall_time_s,
      tp.cpu_time_s, tp.cpu_time_s > 0 ? tp.sim_steps / tp.cpu_time_s : 0.0,
      (distributed ? std::to_string(mpi::size()) + " MPI ranks x " +
                         std::to_string(n_threads) + " threads"
                   : std::to_string(n_threads) + " threads")
          .c_str(),
      out.c_str());
  if (!complete) {
    std::uint64_t left = 0;
    const std::uint64_t N = plan.n_samples;
    for (const auto& v : results.variants)
      for (std::uint64_t r = 0; r < v.status.size(); ++r) {
        const std::uint64_t i = r % N;
        const bool mine = !shard.active() || (i >= shard.begin && i < shard.end);
        left += mine && v.status[r] == static_cast<std::uint8_t>(Status::kNotRun);
      }
    // The same command with --resume (and without --force / testing aids) finishes it.
    std::string again;
    for (int k = 0; k < argc0; ++k) {
      const std::string a = argv0[k];
      if (a == "--force" || a == "--resume") continue;
      if (a == "--debug-stop-after") {
        ++k;
        continue;
      }
      if (a.rfind("--debug-stop-after=", 0) == 0) continue;
      if (!again.empty()) again += ' ';
      if (a.find_first_of(" '\"()") == std::string::npos) {
        again += a;
      } else {
        again += '\'';
        again += a;
        again += '\'';
      }
    }
    if (!vm.count("out")) {
      again += " --out ";
      again += out;
    }
    std::fprintf(
        stderr,
        "quadmc run: interrupted; %llu simulations not run yet. Results so far are in "
        "'%s'; finish with:\n  %s --resume\n",
        static_cast<unsigned long long>(left), out.c_str(), again.c_str());
    return kExitInterrupted;
  }
  std::uint64_t errors = 0;
  for (const auto& v : results.variants)
    for (auto s : v.status) errors += s == static_cast<std::uint8_t>(Status::kError);
  if (errors > 0) {
    std::fprintf(
        stderr,
        "quadmc run: %llu simulations raised an internal error (status error); see "
        "/variants/<v>/failures/message in '%s'\n",
        static_cast<unsigned long long>(errors), out.c_str());
    return kExitSimError;
  }
  return kExitOk;
}

}  // namespace quadmc::cli
