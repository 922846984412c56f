// The HDF5 readers refuse a dataset whose shape cannot be what quadmc wrote, before they
// allocate or copy anything (found by tests/fuzz/fuzz_h5_bytes.cpp on damaged files):
// an extent claiming more elements than the machine has memory (a std::bad_alloc, or
// an abort under AddressSanitizer, before), and a rank above what the reader's dimension
// array holds (a stack overrun before). Both shapes can be written legitimately through
// HDF5, so the tests build them instead of damaging bytes.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "io/damage_probe.hpp"
#include "io/h5.hpp"
#include "quadmc/study/parameters.hpp"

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

// Found by tests/fuzz/fuzz_h5_bytes.cpp: two damages in one file, a group link whose object
// cannot be opened and, behind it in name order, a global-heap object whose size is
// beyond its collection. Reading the strings crashes HDF5 (its memcpy trusts the size);
// a probe walking with H5Ovisit2 stopped at the first link and never read them, so
// `quadmc summarize`, which opens the strings by path, crashed (SIGSEGV in H5HG_read).
TEST(H5Damage, TheProbeReadsPastALinkItCannotOpenAndFindsTheHeapDamageBehindIt) {
  const std::string path = temp_file("heap.h5");
  haddr_t header = 0;
  {
    h5::File f = h5::File::create(path);
    H5::Group g = h5::ensure_group(f.root(), "g");
    const std::vector<double> x = {1.0, 2.0};
    H5::DataSet a = h5::write_doubles(g, "a", x);
    H5O_info_t oi{};
    ASSERT_GE(H5Oget_info2(a.getId(), &oi, H5O_INFO_BASIC), 0);
    header = oi.addr;
    H5::DataSet z = h5::create_strings(g, "z", 3, 3);
    h5::write_strings(z, 0, {"pos_rms", "pos_max", "yaw_rms"}, 0, 3);
  }
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_EQ(h5::read_strings(h5::File::open(path, false).root().openGroup("g"), "z").size(),
            3u);
  EXPECT_NO_THROW(probe_readable(path));  // the undamaged file
  // The global heap collection ("GCOL", version, 3 reserved bytes, its 8-byte size), then
  // its first object: index (2 bytes), reference count (2), reserved (4), size (8).
  const std::size_t gcol = bytes.find(std::string("GCOL\x01\0\0\0", 8));
  ASSERT_NE(gcol, std::string::npos);
  const std::size_t size_at = gcol + 16 + 8;
  std::uint64_t size = 0;
  std::memcpy(&size, bytes.data() + size_at, 8);  // little-endian file, little-endian host
  ASSERT_EQ(size, 7u);  // "pos_rms" (stored without its NUL)
  size = std::uint64_t{1} << 40;
  std::memcpy(bytes.data() + size_at, &size, 8);
  // Dataset a's object header: version 1 becomes 255, which no HDF5 opens.
  ASSERT_LT(header, bytes.size());
  ASSERT_EQ(bytes[header], 1);
  bytes[header] = '\xff';
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  // The premise: reading the strings kills the process.
  EXPECT_DEATH((void)h5::read_strings(h5::File::open(path, false).root().openGroup("g"), "z"),
               "");
  try {
    probe_readable(path);
    FAIL() << "the probe passed a file whose strings crash HDF5";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("is damaged"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

// Found by tests/fuzz/fuzz_h5_bytes.cpp: one bit of a string attribute's datatype
// message turns the variable-length string into a variable-length sequence of an unknown
// kind. It reads in its native type, but h5::get_attr_string reads through the file type
// (as the HDF5 C++ API does), which crashes HDF5 (SIGSEGV in H5F_addr_decode).
TEST(H5Damage, TheProbeReadsAStringAttributeThroughItsFileTypeAsTheReadersDo) {
  const std::string path = temp_file("attr.h5");
  {
    h5::File f = h5::File::create(path);
    h5::set_attr(f.root(), "reference", std::string("pid"));
  }
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  EXPECT_NO_THROW(probe_readable(path));
  // The datatype message after the name: version 1 class 9 (variable-length), its type
  // field 1 (a string), size 16.
  const std::size_t name = bytes.find("reference");
  ASSERT_NE(name, std::string::npos);
  const std::size_t type = bytes.find(std::string("\x19\x01\0\0\x10\0\0\0", 8), name);
  ASSERT_NE(type, std::string::npos);
  ASSERT_LT(type - name, 32u);
  bytes[type + 1] = '\x02';  // type field 2: no kind HDF5 knows
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  EXPECT_DEATH((void)h5::get_attr_string(h5::File::open(path, false).root(), "reference"), "");
  try {
    probe_readable(path);
    FAIL() << "the probe passed a file whose string attribute crashes HDF5";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("is damaged"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

// Found by tests/fuzz/fuzz_h5_bytes.cpp: a global-heap object header overwritten with
// zeros (index 0, the free space, of size 0) makes HDF5's heap loader step by 0 bytes
// forever; every read of the strings hangs. The probe's time limit ends it: damaged.
TEST(H5Damage, AReadThatDoesNotEndIsDamageNotAnEndlessCommand) {
  const std::string path = temp_file("loop.h5");
  {
    h5::File f = h5::File::create(path);
    H5::DataSet z = h5::create_strings(f.root(), "z", 3, 3);
    h5::write_strings(z, 0, {"pos_rms", "pos_max", "yaw_rms"}, 0, 3);
  }
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t gcol = bytes.find(std::string("GCOL\x01\0\0\0", 8));
  ASSERT_NE(gcol, std::string::npos);
  for (std::size_t k = gcol + 16; k < gcol + 32; ++k) bytes[k] = '\0';
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  const auto t0 = std::chrono::steady_clock::now();
  try {
    probe_readable(path, 1);
    FAIL() << "the probe passed a file whose read does not end";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("does not end within 1 s"), std::string::npos)
        << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace quadmc
