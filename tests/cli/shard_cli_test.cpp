// Shards for job arrays and `quadmc merge`: the merge of shuffled parts equals a single
// run bit for bit; mismatched configs, duplicates, gaps and incomplete parts are refused.

#include <gtest/gtest.h>

#include <filesystem>

#include "support/h5_digest.hpp"
#include "support/run_command.hpp"

namespace quadmc {
namespace {

using test::exe;
using test::run_command;
using test::TempDir;

std::string smoke() {
  return std::string("'") + QUADMC_SOURCE_DIR + "/experiments/ci_smoke.ini'";
}

const char* kSweep =
    "[study]\nname = sw\nsamples = 9\nseed = 5\nsampler = sobol\n"
    "variants = rteel+sbs, teel+sbs\ntraces = 4\n[scenario]\nduration_s = 3\n"
    "[sample]\ndisturbance.torque.amplitude = uniform(0, 1)\n"
    "[sweep]\ndisturbance.force.amplitude = 0, 3\n";

// Datasets of a file, excluding nothing: merge must reproduce every one of them.
void expect_same_datasets(const std::string& a, const std::string& b) {
  const auto da = test::dataset_digest(a), db = test::dataset_digest(b);
  const auto diff = test::differing(da, db);
  EXPECT_TRUE(diff.empty()) << diff.size() << " differ, e.g. " << diff.front();
  EXPECT_GT(da.size(), 40u);
}

TEST(ShardCli, ShuffledMergeEqualsSingleRun) {
  TempDir d;
  ASSERT_EQ(run_command(exe() + " run " + smoke() + " --out full.h5 -q", d.path).code, 0);
  for (int n : {2, 5}) {
    std::string parts;
    for (int k = n - 1; k >= 0; --k) {  // any order, any thread count
      std::string part = "p";
      part += std::to_string(n);
      part += '_';
      part += std::to_string(k);
      part += ".h5";
      const auto r =
          run_command(exe() + " run " + smoke() + " --shard " + std::to_string(k) + "/" +
                          std::to_string(n) + " --threads " + std::to_string(1 + k % 2) +
                          " --out " + part + " -q",
                      d.path);
      ASSERT_EQ(r.code, 0) << r.err;
      parts += " " + part;
    }
    const std::string merged = "m" + std::to_string(n) + ".h5";
    const auto m = run_command(exe() + " merge" + parts + " --out " + merged, d.path);
    ASSERT_EQ(m.code, 0) << m.err;
    expect_same_datasets(d.file("full.h5"), d.file(merged));
    EXPECT_EQ(run_command(exe() + " summarize " + merged, d.path).code, 0);
  }
}

TEST(ShardCli, SweepShardsMergeWithTraces) {
  TempDir d;
  d.write("sw.ini", kSweep);
  ASSERT_EQ(run_command(exe() + " run sw.ini --out full.h5 -q", d.path).code, 0);
  for (int k = 0; k < 3; ++k)
    ASSERT_EQ(run_command(exe() + " run sw.ini --shard " + std::to_string(k) +
                              "/3 --out s" + std::to_string(k) + ".h5 -q",
                          d.path)
                  .code,
              0);
  ASSERT_EQ(run_command(exe() + " merge s2.h5 s0.h5 s1.h5 --out m.h5", d.path).code, 0);
  expect_same_datasets(d.file("full.h5"), d.file("m.h5"));
}

TEST(ShardCli, MergeRefusesGapsDuplicatesMismatchesAndIncompleteParts) {
  TempDir d;
  for (int k = 0; k < 3; ++k)
    ASSERT_EQ(run_command(exe() + " run " + smoke() + " --shard " + std::to_string(k) +
                              "/3 --out s" + std::to_string(k) + ".h5 -q",
                          d.path)
                  .code,
              0);
  auto merge = [&](const std::string& args) {
    return run_command(exe() + " merge " + args + " --out m.h5", d.path);
  };
  auto r = merge("s0.h5 s2.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing shards: 1/3 (samples 4..7)"), std::string::npos) << r.err;
  r = merge("s0.h5 s1.h5 s1.h5 s2.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("shard 1/3 given twice"), std::string::npos) << r.err;
  ASSERT_EQ(run_command(exe() + " run " + smoke() +
                            " --shard 1/3 --set study.seed=99 --out x1.h5 -q",
                        d.path)
                .code,
            0);
  r = merge("s0.h5 x1.h5 s2.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("different configs"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("seed"), std::string::npos) << r.err;
  ASSERT_EQ(
      run_command(exe() + " run " + smoke() + " --shard 1/4 --out y1.h5 -q", d.path).code,
      0);
  r = merge("s0.h5 y1.h5 s2.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("different partitions"), std::string::npos) << r.err;
  ASSERT_EQ(run_command(exe() + " run " + smoke() +
                            " --shard 1/3 --out z1.h5 -q --debug-stop-after 3",
                        d.path)
                .code,
            130);
  r = merge("s0.h5 z1.h5 s2.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("incomplete"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--shard 1/3 --resume"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("m.h5")));
  // The failed shard is re-run alone (resumed) and the merge then succeeds.
  ASSERT_EQ(
      run_command(exe() + " run " + smoke() + " --shard 1/3 --out z1.h5 -q --resume",
                  d.path)
          .code,
      0);
  EXPECT_EQ(merge("s0.h5 z1.h5 s2.h5").code, 0);
  EXPECT_EQ(
      run_command(exe() + " run " + smoke() + " --shard 3/3 --out q.h5", d.path).code, 2);
}

}  // namespace
}  // namespace quadmc

namespace quadmc {
namespace {

TEST(ShardCliRegression, ShardFailuresListOnlyItsOwnFailedSamples) {
  TempDir d;
  ASSERT_EQ(
      run_command(exe() + " run " + smoke() + " --shard 0/3 --out p.h5 -q", d.path).code,
      0);
  H5::H5File f(d.file("p.h5"), H5F_ACC_RDONLY);
  hsize_t n = 99;
  f.openDataSet("/variants/teel+asbs2/failures/sample")
      .getSpace()
      .getSimpleExtentDims(&n);
  EXPECT_EQ(n,
            0u);  // every run of the shard succeeded; other shards' rows are not failures
}

}  // namespace
}  // namespace quadmc
