// MPI execution (when built with MPI): `mpirun -np K quadmc run` writes exactly the
// datasets of a single process, also for a sweep shard, and SIGTERM + --resume works.

#include <gtest/gtest.h>

#include <filesystem>

#include "support/h5_digest.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

#ifdef QUADMC_MPIEXEC
// Flags needed to run as root in CI and to put more ranks than cores on a small machine.
const std::string kMpirun =
    std::string("'") + QUADMC_MPIEXEC + "' --allow-run-as-root --oversubscribe";
#endif

std::string smoke() {
  return std::string("'") + QUADMC_SOURCE_DIR + "/experiments/ci_smoke.ini'";
}

void expect_same_datasets(const std::string& a, const std::string& b) {
  const auto da = test::dataset_digest(a), db = test::dataset_digest(b);
  const auto diff = test::differing(da, db);
  EXPECT_TRUE(diff.empty()) << diff.size() << " differ, e.g. " << diff.front();
  EXPECT_GT(da.size(), 40u);
}

// Every dataset of the two files the same (the search files: no minimum count).
void expect_same_file(const std::string& a, const std::string& b) {
  const auto diff = test::differing(test::dataset_digest(a), test::dataset_digest(b));
  EXPECT_TRUE(diff.empty()) << diff.size() << " differ, e.g. " << diff.front();
}

TEST(MpiCli, TwoRanksWriteTheSingleProcessDatasets) {
#ifndef QUADMC_MPIEXEC
  GTEST_SKIP() << "quadmc was built without MPI (QUADMC_MPI=OFF or no MPI found)";
#else
  TempDir d;
  ASSERT_EQ(run_command(exe() + " run " + smoke() + " --out single.h5 -q", d.path).code,
            0);
  const auto r = run_command(
      kMpirun + " -np 2 " + exe() + " run " + smoke() + " --out mpi.h5", d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("2 MPI ranks"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("36 simulations"), std::string::npos)
      << r.out;  // all ranks counted
  expect_same_datasets(d.file("single.h5"), d.file("mpi.h5"));
#endif
}

// quadmc rare and quadmc worst under mpirun: every rank runs the search, each batch is
// spread over the ranks (a share each, MPI_Allgatherv), rank 0 writes the file: the file
// of a single process, bit for bit; a stop on the ranks keeps a journal that one process
// resumes to the same file; an output rank 0 refuses ends every rank.
TEST(MpiCli, RareAndWorstOnThreeRanksWriteTheSingleProcessFile) {
#ifndef QUADMC_MPIEXEC
  GTEST_SKIP() << "quadmc was built without MPI";
#else
  TempDir d;
  const std::string ini =
      std::string("'") + QUADMC_SOURCE_DIR + "/experiments/rare_failure.ini'";
  const std::string rare = " rare " + ini + " --event failure --samples-per-level 50 -q";
  const std::string worst = " worst " + ini + " --metric pos_rms --budget 25 -q";
  for (const std::string& cmd : {rare, worst}) {
    std::filesystem::remove(d.file("one.h5"));
    std::filesystem::remove(d.file("mpi.h5"));
    std::filesystem::remove(d.file("resumed.h5"));
    ASSERT_EQ(run_command(exe() + cmd + " --out one.h5", d.path).code, 0);
    const auto r =
        run_command(kMpirun + " -np 3 " + exe() + cmd + " --threads 1 --out mpi.h5", d.path);
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    expect_same_file(d.file("one.h5"), d.file("mpi.h5"));
    // one table, printed by rank 0 only
    EXPECT_EQ(r.out.find("-> mpi.h5"), r.out.rfind("-> mpi.h5")) << r.out;
    const auto stop = run_command(kMpirun + " -np 2 " + exe() + cmd +
                                      " --threads 1 --out resumed.h5 --debug-stop-after 12",
                                  d.path);
    EXPECT_NE(stop.code, 0) << stop.out;
    ASSERT_TRUE(std::filesystem::exists(d.file("resumed.h5.partial"))) << stop.err;
    ASSERT_EQ(run_command(exe() + cmd + " --out resumed.h5 --resume", d.path).code, 0);
    expect_same_file(d.file("one.h5"), d.file("resumed.h5"));
    // rank 0 refuses the output (it exists): every rank ends, with exit 3 from rank 0
    const auto refused =
        run_command(kMpirun + " -np 2 " + exe() + cmd + " --out mpi.h5", d.path);
    EXPECT_NE(refused.code, 0);
    EXPECT_TRUE(test::contains(refused.err, "'mpi.h5' exists")) << refused.err;
  }
#endif
}

TEST(MpiCli, ThreeRanksOnASweepShardMatch) {
#ifndef QUADMC_MPIEXEC
  GTEST_SKIP() << "quadmc was built without MPI";
#else
  TempDir d;
  d.write("sw.ini",
          "[study]\nsamples = 10\nseed = 6\nsampler = lhs\nvariants = rteel+bs, teel+bs\n"
          "traces = 6\n[scenario]\nduration_s = 3\n[sample]\n"
          "disturbance.torque.amplitude = uniform(0, 1)\n[sweep]\n"
          "disturbance.force.amplitude = 0, 2\n");
  ASSERT_EQ(
      run_command(exe() + " run sw.ini --shard 1/2 --out single.h5 -q", d.path).code, 0);
  const auto r = run_command(
      kMpirun + " -np 3 " + exe() + " run sw.ini --shard 1/2 --out mpi.h5 -q", d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  expect_same_datasets(d.file("single.h5"), d.file("mpi.h5"));
#endif
}

TEST(MpiCli, SigtermFlushesAndResumeCompletes) {
#ifndef QUADMC_MPIEXEC
  GTEST_SKIP() << "quadmc was built without MPI";
#else
  TempDir d;
  d.write("long.ini",
          "[study]\nsamples = " + std::string(test::kSanitized ? "300" : "3000") +
              "\nseed = 3\nvariants = rteel+asbs2, teel+sbs\n"
              "[scenario]\nduration_s = 10\n[sample]\ndisturbance.force.amplitude = "
              "uniform(0, 2)\n");
  // A batch scheduler signals every task: SIGTERM to both ranks mid-run (0.3 s after the
  // output file appears, so past set-up on any build). 6e7 closed-loop steps: about 3 s on
  // two ranks with the 8-lane batched engine (300 samples were done in 0.29 s there, before
  // the signal: a fresh Debian 12 build failed this test).
  const auto r =
      run_command("(" + kMpirun + " -np 2 " + exe() +
                      " run long.ini --out p.h5 -q --flush-interval 0.1 & "
                      "pid=$!; while [ ! -e p.h5.partial ]; do sleep 0.02; "
                      "done; sleep 0.3; pkill -TERM -P $pid; wait $pid; exit 0)",
                  d.path);
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.out << r.err;
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  ASSERT_EQ(
      run_command(kMpirun + " -np 2 " + exe() + " run long.ini --out p.h5 -q --resume",
                  d.path)
          .code,
      0);
  ASSERT_EQ(run_command(exe() + " run long.ini --out f.h5 -q", d.path).code, 0);
  expect_same_datasets(d.file("f.h5"), d.file("p.h5"));
#endif
}

}  // namespace
}  // namespace quadmc
