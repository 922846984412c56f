#pragma once
// The flow of a search command over a study's [sample] space (quadmc rare, quadmc worst):
// signals from the start, the session, MPI (each batch shared by the ranks, rank 0 checks
// and writes the output), progress lines on rank 0, the table and the file.

#include <atomic>
#include <cstdio>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "mpi_run.hpp"

namespace quadmc::cli {

/// Runs `Session` for `rq` (`cmd` names it in warnings); `progress(session, throttle)`
/// installs its progress lines (called only on rank 0 without --quiet), `report(summary)`
/// gives the printed table. Returns the exit code (errors are thrown).
template <class Session, class Request, class Progress, class Report>
int run_search(const Request& rq, bool quiet, const char* cmd, const Progress& progress,
               const Report& report) {
  std::atomic<bool> early_stop{false};
  StopOnSignal signals(early_stop);  // from the start: stopped before a batch, no file
  Session s(rq);
  signals.retarget(s.stop_flag());
  if (mpi::rank() == 0)
    for (const auto& w : s.warnings())
      std::fprintf(stderr, "quadmc %s: warning: %s\n", cmd, w.c_str());
  mpi::Cases cases;  // under mpirun: each batch spread over the ranks
  CaseDistributor* dist = mpi::distributed() ? &cases : nullptr;
  s.set_distributor(dist);
  on_root(dist, [&] { s.check_output(); });
  ProgressThrottle throttle;
  if (!quiet && mpi::rank() == 0) progress(s, throttle);
  const auto results = s.run();
  on_root(dist, [&] {
    std::printf("%s", report(s.summary(results)).c_str());
    s.write(results);
    std::printf("-> %s\n", s.output().c_str());
  });
  return kExitOk;
}

}  // namespace quadmc::cli
