// The HDF5 readers refuse a dataset whose shape cannot be what quadmc wrote, before they
// allocate or copy anything (found by tests/fuzz/fuzz_h5_bytes.cpp on damaged files):
// an extent claiming more elements than the machine has memory (a std::bad_alloc, or
// an abort under AddressSanitizer, before), and a rank above what the reader's dimension
// array holds (a stack overrun before). Both shapes can be written legitimately through
// HDF5, so the tests build them instead of damaging bytes.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "io/damage_probe.hpp"
#include "io/h5.hpp"

namespace quadmc {
namespace {

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("quadmc_h5_damage_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// A chunked dataset of `dims` doubles: no chunk is written, so the file stays small
// whatever the extent claims.
void write_sparse(const std::string& path, const std::string& name, int rank,
                  const hsize_t* dims) {
  H5::H5File f(path, H5F_ACC_TRUNC);
  hsize_t chunk[H5S_MAX_RANK];
  for (int i = 0; i < rank; ++i) chunk[i] = 1;
  H5::DSetCreatPropList p;
  p.setChunk(rank, chunk);
  H5::DataSpace sp(rank, dims);
  f.createDataSet(name, H5::PredType::NATIVE_DOUBLE, sp, p);
}

TEST(H5Damage, AnExtentBeyondTheMachinesMemoryIsAnErrorNotAnAllocation) {
  const std::string path = temp_file("huge.h5");
  const hsize_t dims[1] = {hsize_t{1} << 50};  // 8 PB of doubles in a file of a few kB
  write_sparse(path, "status", 1, dims);
  ASSERT_LT(std::filesystem::file_size(path), 1u << 20);
  h5::File f = h5::File::open(path, false);
  try {
    (void)h5::read_doubles(f.root(), "status");
    FAIL() << "read";
  } catch (const h5::Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than this machine's memory"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("'status'"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)h5::read_strings(f.root(), "status"), h5::Error);
  std::filesystem::remove(path);
}

TEST(H5Damage, ARankTheReaderDoesNotHoldIsAnErrorNotAnOverrun) {
  const std::string path = temp_file("rank.h5");
  const hsize_t dims[5] = {2, 2, 2, 2, 2};
  write_sparse(path, "messages", 5, dims);
  h5::File f = h5::File::open(path, false);
  // strings are rank 1, extendible row datasets rank 1 or 2
  EXPECT_THROW((void)h5::read_strings(f.root(), "messages"), h5::Error);
  EXPECT_THROW((void)h5::ExtendibleDataset::open(f.root(), "messages",
                                                 H5::PredType::NATIVE_DOUBLE),
               h5::Error);
  // a plain numeric read of any rank HDF5 allows still works: 32 fill values
  EXPECT_EQ(h5::read_doubles(f.root(), "messages").size(), 32u);
  std::filesystem::remove(path);
}

TEST(H5Damage, TheProbePassesAnUndamagedFileOfAnyShape) {
  const std::string path = temp_file("probe.h5");
  const hsize_t dims[5] = {2, 2, 2, 2, 2};
  write_sparse(path, "x", 5, dims);
  EXPECT_NO_THROW(probe_readable(path));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace quadmc
