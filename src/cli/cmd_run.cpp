// quadmc run: a Monte Carlo study, every variant on every sampled case, to HDF5. The
// study itself is a StudySession (workflow/study_session.hpp); this file parses the
// options, relays signals and MPI, and prints.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "mpi_run.hpp"
#include "quadmc/sim/batched.hpp"
#include "quadmc/workflow/errors.hpp"
#include "quadmc/workflow/output_file.hpp"
#include "quadmc/workflow/study_session.hpp"
#include "quadmc/workflow/text_table.hpp"

namespace quadmc::cli {

namespace {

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

// "\r  done/total simulations  rate/s  ETA ..." on stderr.
std::function<void(std::uint64_t, std::uint64_t)> progress_printer() {
  const auto t0 = std::chrono::steady_clock::now();
  return [t0](std::uint64_t done, std::uint64_t total) {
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

// The same command with --resume (and without --force or testing aids) finishes it.
std::string resume_command(int argc0, char** argv0, bool out_given,
                           const std::string& out) {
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
    again += shell_quoted(a);
  }
  if (!out_given) again += " --out " + shell_quoted(out);
  return again + " --resume";
}

// Options of `quadmc run` into a request; false after --help.
bool parse_run(int argc, char** argv, StudyRequest& rq, bool& quiet, bool& out_given,
               std::string& signal_at, std::string& junit) {
  po::options_description desc(
      "usage: quadmc run STUDY.ini [--samples N] [--threads T] [--seed S] [--out FILE]\n"
      "                  [--set section.key=value]... [--resume | --force] [--quiet]\n"
      "                  [--shard k/n] [--flush-interval S] [--require 'V: EXPR']...\n"
      "                  [--junit FILE] [--engine scalar|batched]\n"
      "\nRuns every study.variants entry on every sampled case (paired: the same "
      "sampled\nplant, disturbance and initial state for every variant) and writes "
      "statuses,\nmetrics, summaries and paired comparisons to FILE (default "
      "results/<name>.h5).\nCtrl-C flushes the results so far (exit 130); --resume "
      "finishes the study.\n\noptions");
  long samples = -1, threads = 0;
  std::string seed, engine_arg = "batched";
  bool resume = false, force = false;
  desc.add_options()("help,h", "show this help")(
      "samples,n", po::value(&samples), "number of samples (overrides study.samples)")(
      "threads,j", po::value(&threads), "OpenMP threads (default: all cores)")(
      "engine", po::value(&engine_arg)->default_value("batched"),
      "scalar: one sample at a time; batched: several samples per instruction where "
      "supported (the same results bit for bit)")("seed", po::value(&seed),
                                                  "master seed (overrides study.seed)")(
      "out,o", po::value(&rq.out), "output HDF5 file (default results/<study.name>.h5)")(
      "set", po::value(&rq.sets)->composing(),
      "override a config key: section.key=value")(
      "require", po::value(&rq.requirements)->composing(),
      "criterion 'VARIANT: EXPR' (* for every variant; as in [criteria]); a failure "
      "exits 5")("junit", po::value(&junit), "write the criteria as JUnit XML to FILE")(
      "shard", po::value(&rq.shard),
      "run only shard k/n of the samples (job arrays; combine with quadmc merge)")(
      "resume", po::bool_switch(&resume), "finish an interrupted study in FILE")(
      "force", po::bool_switch(&force), "overwrite FILE if it exists")(
      "flush-interval", po::value(&rq.flush_interval_s)->default_value(1.0, "1"),
      "write and flush finished rows at most every this many seconds (a crash loses at "
      "most this much work; 0: after every block)")("quiet,q", po::bool_switch(&quiet),
                                                    "no progress display");
  po::options_description hidden;
  hidden.add_options()("config", po::value(&rq.config))(
      "debug-stop-after", po::value(&rq.stop_after),
      "testing aid: act as if interrupted after this many simulations")(
      "debug-crash-after", po::value(&rq.crash_after),
      "testing aid: exit at once (137, no flush) after this many simulations")(
      "debug-signal-at", po::value(&signal_at),
      "testing aid: raise SIGINT at 'setup' (after the file is created) or 'finish', "
      "or SIGSTOP at 'setup-stop' (the file created and locked)");
  po::variables_map vm;
  if (!parse_args(argc, argv, desc, hidden, {{"config", 1}}, "run", vm)) return false;
  if (rq.config.empty()) throw CliError{kExitInvalid, "STUDY.ini is required"};
  if (resume && force)
    throw CliError{kExitInvalid, "--resume and --force exclude each other"};
  if (vm.count("threads") && (threads < 1 || threads > 1024))
    throw CliError{kExitInvalid,
                   "--threads " + std::to_string(threads) + " must be in [1, 1024]"};
  if (!(rq.flush_interval_s >= 0.0 && rq.flush_interval_s < 1e9))
    throw CliError{kExitInvalid, "--flush-interval " +
                                     std::to_string(rq.flush_interval_s) +
                                     " must be a number of seconds >= 0"};
  try {
    set_engine(parse_engine(engine_arg));
  } catch (const std::invalid_argument& e) {
    throw CliError{kExitInvalid, e.what()};
  }
  if (vm.count("samples")) rq.samples = samples;
  if (vm.count("seed")) rq.seed = seed;
  rq.threads = static_cast<int>(threads);
  rq.mode = resume  ? StudyRequest::Mode::kResume
            : force ? StudyRequest::Mode::kForce
                    : StudyRequest::Mode::kCreate;
  out_given = vm.count("out") > 0;
  return true;
}

// Prints the throughput line and what the run left; the exit code.
int report_run(const StudyReport& report, bool stopped, int argc0, char** argv0,
               bool out_given, const char* cmd) {
  std::string brief = report.brief();  // "quadmc run: ..." from the session
  if (brief.rfind("quadmc run:", 0) == 0)
    brief = "quadmc " + std::string(cmd) + brief.substr(10);
  std::printf("%s\n", brief.c_str());
  if (report.invalid > 0)
    std::fprintf(stderr, "quadmc %s: warning: %s\n", cmd,
                 report.invalid_warning().c_str());
  if (!report.complete) {
    std::fprintf(stderr,
                 "quadmc %s: interrupted; %llu simulations not run yet. Results so far "
                 "are in '%s'; finish with:\n  %s\n",
                 cmd, static_cast<unsigned long long>(report.not_run),
                 report.partial.c_str(),
                 resume_command(argc0, argv0, out_given, report.out).c_str());
    return kExitInterrupted;
  }
  if (stopped) {
    std::fprintf(stderr,
                 "quadmc %s: interrupted while writing the summaries; they were finished "
                 "first: '%s' is complete\n",
                 cmd, report.out.c_str());
    return kExitInterrupted;
  }
  if (report.errors > 0) {
    std::fprintf(stderr,
                 "quadmc %s: %llu simulations raised an internal error (status error); "
                 "see /variants/<v>/failures/message in '%s'\n",
                 cmd, static_cast<unsigned long long>(report.errors), report.out.c_str());
    return kExitSimError;
  }
  return count_failed(report.criteria) > 0 ? kExitCriteria : kExitOk;
}

}  // namespace

int cmd_run(int argc, char** argv, int argc0, char** argv0) {
  StudyRequest rq;
  RunOptions o;
  bool out_given = false;
  if (!parse_run(argc, argv, rq, o.quiet, out_given, o.signal_at, o.junit))
    return kExitOk;
  return run_study(rq, o, argc0, argv0, out_given, nullptr);
}

int run_study(StudyRequest rq, const RunOptions& o, int argc0, char** argv0,
              bool out_given, StudyReport* report_out) {
  const bool quiet = o.quiet;
  const char* cmd = o.cmd.c_str();
  rq.command_line = joined_command_line(argc0, argv0);
  // Signals are handled from the start: a stop during set-up leaves no file behind.
  std::atomic<bool> early_stop{false};
  StopOnSignal signals(early_stop);
  StudySession session(rq);
  signals.retarget(session.stop_flag());
  // The JUnit file replaces no input and no output of the study (issue 38.3).
  check_output_apart("--junit", o.junit,
                     {{"the config file", rq.config},
                      {"the output", session.output()},
                      {"the output's temporary", partial_path(session.output())},
                      {"the design file",
                       session.plan().design ? session.plan().design->path : ""}});
  const bool master = mpi::rank() == 0, distributed = mpi::distributed();
  if (master)
    for (const auto& w : session.warnings())
      std::fprintf(stderr, "quadmc %s: warning: %s\n", cmd, w.c_str());
  // Only rank 0 touches the output file; every rank learns whether it could.
  mpi::Agreement setup;
  if (master)
    setup.run([&] {
      session.open();
      if (o.signal_at == "setup") std::raise(SIGINT);
      if (o.signal_at == "setup-stop") std::raise(SIGSTOP);  // the file open and locked
    });
  setup.broadcast();
  if (!distributed && session.stop_flag().load()) {
    session.discard();
    throw CliError{kExitInterrupted,
                   "interrupted during set-up, before any simulation; '" +
                       session.output() + "' was not written"};
  }
  if (master && !quiet && ::isatty(STDERR_FILENO))
    session.set_progress(progress_printer());
  if (distributed && !master) {
    mpi::run_worker(session.plan(), session.generator(), session.threads(),
                    &session.stop_flag());
    mpi::barrier();  // rank 0 has finished the file
    return session.stop_flag().load() ? kExitInterrupted : kExitOk;
  }
  mpi::Distributor distributor;
  mpi::Agreement done;  // workers wait until the file is finished, whatever happens
  StudyReport report;
  done.run([&] {
    if (distributed) {
      session.run(distributor);
    } else {
      session.run();
    }
    if (!quiet && ::isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
    if (o.signal_at == "finish") std::raise(SIGINT);
    report = session.finish();  // a signal now lets it finish the file first
  });
  done.release_workers();
  report_criteria(report.criteria, session.plan(), o.junit, report.complete, cmd);
  if (report_out) *report_out = report;
  return report_run(report, session.stop_flag().load(), argc0, argv0, out_given, cmd);
}

}  // namespace quadmc::cli
