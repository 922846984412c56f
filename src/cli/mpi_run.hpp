#pragma once
// MPI execution of `quadmc run` (built when CMake finds MPI, QUADMC_HAVE_MPI): rank 0
// hands out blocks of samples on request, collects the block results and alone writes
// the HDF5 file; ranks 1..K-1 run the blocks with their OpenMP threads. Without MPI (or
// when not launched by mpirun) every function here is a cheap no-op.

#include <atomic>
#include <cstdint>
#include <functional>

#include "cli_common.hpp"
#include "quadmc/study/runner.hpp"
#include "quadmc/study/shard.hpp"
#include "quadmc/study/study_plan.hpp"
#include "quadmc/workflow/case_evaluator.hpp"
#include "quadmc/workflow/study_session.hpp"

namespace quadmc::cli::mpi {

/// Initialises MPI when the process was started by an MPI launcher (mpirun/srun set
/// OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK); otherwise does nothing.
void init(int* argc, char*** argv);
/// Finalises MPI if init() started it.
void finalize();
/// Rank and size (0 and 1 without MPI).
int rank();
int size();
/// True when running with more than one rank.
inline bool distributed() { return size() > 1; }
/// Waits until every rank arrives (no-op without MPI). Used so that no rank exits (and
/// lets mpirun abort the job) before rank 0 has finished the result file.
void barrier();
/// Broadcasts an int from rank 0 to every rank.
void broadcast(int& value);

/// A step done on rank 0 whose failure every rank must learn (creating the output
/// file, finishing it). run() keeps the exception; broadcast() tells every rank and
/// rethrows it on rank 0 (a worker throws CliError with the same code and no message,
/// which only rank 0 prints); release_workers() lets waiting workers exit (a barrier)
/// before rethrowing, so no rank exits before rank 0 has finished the file.
class Agreement {
 public:
  template <class F>
  void run(F&& f) {
    try {
      f();
    } catch (...) {
      error_ = std::current_exception();
      code_ = exit_code(error_);
    }
  }
  void broadcast();
  void release_workers();

 private:
  std::exception_ptr error_;
  int code_{0};
};
/// Rank 0's side of an MPI run: hands out every not-yet-run block of the shard to the
/// workers on request and computes blocks itself on a second thread (with the session's
/// OpenMP threads); every finished block goes to the session's sink on this (main)
/// thread, the only one that calls MPI and HDF5. Stops handing out work once *stop is
/// set. Blocks with traced samples stay on rank 0, so time series never travel.
class Distributor : public StudyDistributor {
 public:
  int ranks() const override { return size(); }
  bool run(const StudyPlan& plan, const SampleGenerator& gen, int threads,
           const Shard& shard, std::uint64_t block_samples, const StudyResults& done,
           const BlockSink& sink, const std::atomic<bool>* stop) override;
};

/// The ranks of an MPI job sharing each batch of a search (`quadmc rare`, `quadmc
/// worst`): rank r simulates a contiguous share of every batch, MPI_Allgatherv gives every
/// rank every value, and a stop on any rank stops all after the batch.
class Cases : public CaseDistributor {
 public:
  bool root() const override { return rank() == 0; }
  std::pair<std::size_t, std::size_t> share(std::size_t n) const override;
  bool gather(double* values, std::size_t n, bool stopped) override;
  bool agree(bool ok) override;
  void broadcast(std::vector<double>& values) override;
};

/// Ranks > 0: runs the blocks rank 0 sends until told to stop.
void run_worker(const StudyPlan& plan, const SampleGenerator& gen, int threads,
                const std::atomic<bool>* cancel);

}  // namespace quadmc::cli::mpi
