#pragma once
// MPI execution of `quadmc run` (built when CMake finds MPI, QUADMC_HAVE_MPI): rank 0
// hands out blocks of samples on request, collects the block results and alone writes
// the HDF5 file; ranks 1..K-1 run the blocks with their OpenMP threads. Without MPI (or
// when not launched by mpirun) every function here is a cheap no-op.

#include <atomic>
#include <cstdint>
#include <functional>

#include "quadmc/io/study_writer.hpp"
#include "quadmc/study/runner.hpp"
#include "quadmc/study/shard.hpp"
#include "quadmc/study/study_plan.hpp"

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
/// Sums a double / uint64 over the ranks onto rank 0.
double reduce_sum(double v);

/// Work done by the distributed run, counted over all ranks.
struct Totals {
  std::uint64_t simulations{0}, sim_steps{0};
  double simulated_s{0.0};
  double cpu_s{0.0};  ///< CPU seconds of the worker ranks (rank 0 measures its own)
};

/// Rank 0: hands out every not-yet-run block of [shard.begin, shard.end) to the workers
/// on request and computes blocks itself on a second thread (with `threads` OpenMP
/// threads); stores each finished block in `results` and writes it with `writer` (only
/// this thread calls MPI and HDF5). Stops handing out work once *cancel is set. Returns
/// true when every item ran.
bool run_master(const StudyPlan& plan, const SampleGenerator& gen, int threads,
                const Shard& shard, std::uint64_t block_samples, StudyResults& results,
                StudyWriter& writer, const std::atomic<bool>* cancel,
                const std::function<void(std::uint64_t, std::uint64_t)>& progress,
                Totals& totals);

/// Ranks > 0: runs the blocks rank 0 sends until told to stop.
void run_worker(const StudyPlan& plan, const SampleGenerator& gen, int threads,
                const std::atomic<bool>* cancel);

}  // namespace quadmc::cli::mpi
