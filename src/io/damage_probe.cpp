#include "io/damage_probe.hpp"

#include <hdf5.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <set>
#include <vector>

#include "quadmc/study/parameters.hpp"

// Set by a sanitizer runtime (AddressSanitizer, libFuzzer) when linked in: the function it
// calls on a report. The probe's child clears it, so a report there (on a damaged file)
// is only the child's death, not a fuzzer's crash artifact.
extern "C" void __sanitizer_set_death_callback(void (*)(void)) __attribute__((weak));

namespace quadmc {

namespace {

// Reads attribute `a` (dataspace `sp`) whole in memory type `mt`; the variable-length
// parts (strings) are read and released as HDF5 allocates them.
void read_attribute_as(hid_t a, hid_t mt, hid_t sp) {
  const hssize_t n = H5Sget_simple_extent_npoints(sp);
  const size_t sz = mt >= 0 ? H5Tget_size(mt) : 0;
  if (n > 0 && sz > 0 && static_cast<double>(n) * static_cast<double>(sz) < 64e6) {
    std::vector<unsigned char> buf(static_cast<size_t>(n) * sz);
    if (H5Aread(a, mt, buf.data()) >= 0) H5Dvlen_reclaim(mt, sp, H5P_DEFAULT, buf.data());
  }
}

// Reads an attribute in its native memory type and, for a string or variable-length
// type, also in its file type, as h5::get_attr_string reads it (the C++ API passes the
// attribute's own type). A flipped bit that turns a string into a variable-length
// sequence reads in the native type but crashes HDF5 through the file type (SIGSEGV in
// H5F_addr_decode, found by fuzz_h5_bytes); quadmc writes no such attribute.
herr_t read_attribute(hid_t obj, const char* name, const H5A_info_t*, void*) {
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0) return 0;
  const hid_t ft = H5Aget_type(a), mt = H5Tget_native_type(ft, H5T_DIR_DEFAULT);
  const hid_t sp = H5Aget_space(a);
  read_attribute_as(a, mt, sp);
  const H5T_class_t c = ft >= 0 ? H5Tget_class(ft) : H5T_NO_CLASS;
  if (c == H5T_STRING || c == H5T_VLEN) read_attribute_as(a, ft, sp);
  H5Sclose(sp);
  if (mt >= 0) H5Tclose(mt);
  H5Tclose(ft);
  H5Aclose(a);
  return 0;
}

// Whether a memory type holds variable-length parts (strings, vlen sequences): the data
// HDF5 reads from the global heap, where the crashes were found.
bool has_variable_part(hid_t mt) {
  return H5Tdetect_class(mt, H5T_VLEN) > 0 || H5Tis_variable_str(mt) > 0 ||
         (H5Tget_class(mt) == H5T_COMPOUND && H5Tdetect_class(mt, H5T_STRING) > 0);
}

// Reads a dataset in slabs of at most kSlabElements along its first dimension (bounded
// memory, whatever its extent claims). A fixed-size dataset above kFixedLimit bytes is
// left to the real reader: its damage shows as an HDF5 error, not a crash, and a large
// study's numeric data would double the read time.
constexpr hsize_t kSlabElements = hsize_t{1} << 20;
constexpr double kFixedLimit = 16.0 * (1 << 20);

// The child's exit codes: 0 the file read (or an ordinary error the real read reports),
// kShortCompact a compact dataset whose stored bytes are fewer than its shape needs. HDF5
// copies the shape's size out of the shorter buffer (an over-read of its own heap, seen
// with AddressSanitizer by tests/fuzz/fuzz_h5_bytes.cpp): garbage or a crash, never data.
// Any other exit (a sanitizer's report) or a signal: reading crashed.
constexpr int kShortCompact = 3;

// Bounds of the walk: a damaged link count or a cycle of hard links cannot make it endless.
constexpr hsize_t kMaxLinks = hsize_t{1} << 20;
constexpr std::size_t kMaxObjects = std::size_t{1} << 16;
constexpr int kMaxDepth = 64;

void read_dataset(hid_t d, double file_bytes) {
  const hid_t ft = H5Dget_type(d), mt = H5Tget_native_type(ft, H5T_DIR_DEFAULT);
  const hid_t sp = H5Dget_space(d);
  {
    const hid_t dcpl = H5Dget_create_plist(d);
    const bool compact = dcpl >= 0 && H5Pget_layout(dcpl) == H5D_COMPACT;
    if (dcpl >= 0) H5Pclose(dcpl);
    const hssize_t points = H5Sget_simple_extent_npoints(sp);
    const size_t file_size = ft >= 0 ? H5Tget_size(ft) : 0;
    if (compact && points >= 0 &&
        static_cast<double>(H5Dget_storage_size(d)) <
            static_cast<double>(points) * static_cast<double>(file_size))
      ::_exit(kShortCompact);
  }
  const int rank = H5Sget_simple_extent_ndims(sp);
  const size_t sz = mt >= 0 ? H5Tget_size(mt) : 0;
  hsize_t dims[H5S_MAX_RANK] = {0};
  if (mt >= 0 && sz > 0 && rank >= 0 && rank <= H5S_MAX_RANK &&
      H5Sget_simple_extent_dims(sp, dims, nullptr) >= 0) {
    hsize_t row = 1;  // elements per index of the first dimension
    for (int i = 1; i < rank; ++i) row *= dims[i];
    const hsize_t rows = rank == 0 ? 1 : dims[0];
    const double bytes = static_cast<double>(rows) * static_cast<double>(row) * sz;
    // A variable-length dataset of more memory than 16 times the file (+16 MB) cannot be
    // real (each element takes bytes in the file): its extent is damaged, the real reader
    // will say so.
    const bool plausible = bytes <= 16.0 * file_bytes + kFixedLimit;
    if (row > 0 && row <= kSlabElements && plausible &&
        (has_variable_part(mt) || bytes <= kFixedLimit)) {
      const hsize_t per = std::max<hsize_t>(1, kSlabElements / row);
      std::vector<unsigned char> buf(static_cast<size_t>(std::min(per, rows) * row) * sz);
      for (hsize_t r0 = 0; r0 < rows; r0 += per) {
        const hsize_t n = std::min(per, rows - r0);
        hsize_t start[H5S_MAX_RANK] = {0}, count[H5S_MAX_RANK] = {0};
        hid_t fs = H5Scopy(sp), ms = -1;
        if (rank == 0) {
          ms = H5Screate(H5S_SCALAR);
        } else {
          start[0] = r0;
          count[0] = n;
          for (int i = 1; i < rank; ++i) count[i] = dims[i];
          H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
          const hsize_t m = n * row;
          ms = H5Screate_simple(1, &m, nullptr);
        }
        if (H5Dread(d, mt, ms, fs, H5P_DEFAULT, buf.data()) >= 0)
          H5Dvlen_reclaim(mt, ms, H5P_DEFAULT, buf.data());
        H5Sclose(ms);
        H5Sclose(fs);
      }
    }
  }
  H5Sclose(sp);
  if (mt >= 0) H5Tclose(mt);
  H5Tclose(ft);
}

// Every attribute of `o`, one at a time by index: a damaged attribute is skipped, not the
// end of the walk (H5Aiterate2 stops at the first failure).
void read_attributes(hid_t o, hsize_t n) {
  for (hsize_t i = 0; i < std::min<hsize_t>(n, kMaxLinks); ++i) {
    char name[1024];
    if (H5Aget_name_by_idx(o, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name,
                           H5P_DEFAULT) < 0)
      continue;
    read_attribute(o, name, nullptr, nullptr);
  }
}

// Walks the file's hard links itself, one link at a time: a link or object that cannot be
// opened (damaged) is skipped and its siblings are still read. H5Ovisit2 ends the whole
// walk at the first such link, which left a damaged global heap behind it unread while
// the real reader, opening its datasets by path, crashed on it (found by
// tests/fuzz/fuzz_h5_bytes.cpp). Objects seen before (by address) are not read again.
void walk_group(hid_t g, double file_bytes, std::set<haddr_t>& seen, int depth) {
  H5G_info_t gi{};
  if (depth > kMaxDepth || H5Gget_info(g, &gi) < 0) return;
  for (hsize_t i = 0; i < std::min<hsize_t>(gi.nlinks, kMaxLinks); ++i) {
    char name[1024];
    const ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, name,
                                           sizeof name, H5P_DEFAULT);
    if (len < 0 || static_cast<size_t>(len) >= sizeof name) continue;
    H5L_info_t li{};
    if (H5Lget_info(g, name, &li, H5P_DEFAULT) < 0 || li.type != H5L_TYPE_HARD) continue;
    const hid_t o = H5Oopen(g, name, H5P_DEFAULT);
    if (o < 0) continue;
    H5O_info_t oi{};
    if (H5Oget_info2(o, &oi, H5O_INFO_BASIC | H5O_INFO_NUM_ATTRS) >= 0 &&
        seen.size() < kMaxObjects && seen.insert(oi.addr).second) {
      read_attributes(o, oi.num_attrs);
      if (oi.type == H5O_TYPE_DATASET) read_dataset(o, file_bytes);
      if (oi.type == H5O_TYPE_GROUP) walk_group(o, file_bytes, seen, depth + 1);
    }
    H5Oclose(o);
  }
}

// The child: every object and attribute of the file, errors silenced.
[[noreturn]] void read_all_and_exit(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) ::_exit(0);  // an ordinary error: the real read says which
  struct stat st {};
  double file_bytes = ::stat(path.c_str(), &st) == 0 ? static_cast<double>(st.st_size) : 0.0;
  const hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
  if (root >= 0) {
    H5O_info_t oi{};
    std::set<haddr_t> seen;
    if (H5Oget_info2(root, &oi, H5O_INFO_BASIC | H5O_INFO_NUM_ATTRS) >= 0) {
      seen.insert(oi.addr);
      read_attributes(root, oi.num_attrs);
    }
    walk_group(root, file_bytes, seen, 0);
    H5Gclose(root);
  }
  H5Fclose(f);
  ::_exit(0);
}

}  // namespace

void probe_readable(const std::string& path, unsigned timeout_s) {
  // A large file may take long to read: one more second per MB.
  struct stat st_file {};
  if (::stat(path.c_str(), &st_file) == 0)
    timeout_s += static_cast<unsigned>(std::min<off_t>(st_file.st_size >> 20, 1 << 20));
  const pid_t pid = ::fork();
  if (pid < 0) return;  // cannot probe: read as before
  if (pid == 0) {
    // The child dies of the signal itself: no handler of the host process (a sanitizer's
    // or fuzzer's report, Python's faulthandler) runs, prints or writes files for a crash
    // that only says "damaged".
    for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGALRM})
      ::signal(sig, SIG_DFL);
    if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);  // nothing the child says matters
    if (null >= 0) ::dup2(null, STDERR_FILENO);
    ::alarm(timeout_s);  // a read that never ends is damage too
    read_all_and_exit(path);
  }
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0) {
    if (errno != EINTR) return;
  }
  const std::string unusable =
      "; it cannot be used (a copy from before the damage, or run the study again)";
  if (WIFEXITED(st)) {
    if (WEXITSTATUS(st) == 0) return;
    throw ConfigError("'" + path + "' is damaged: " +
                      (WEXITSTATUS(st) == kShortCompact
                           ? std::string("a dataset stores fewer bytes than its shape needs")
                           : "reading it fails inside the HDF5 library (exit " +
                                 std::to_string(WEXITSTATUS(st)) + ")") +
                      unusable);
  }
  if (!WIFSIGNALED(st)) return;
  const int sig = WTERMSIG(st);
  // The time limit allows for the file's size (one second per MB beyond the base): a
  // read that outlasts it is HDF5 looping on a damaged heap (a zeroed global-heap object
  // header sends its reader round forever, found by fuzz_h5_bytes), which the real read
  // would repeat.
  if (sig == SIGALRM)
    throw ConfigError("'" + path + "' is damaged: reading it does not end within " +
                      std::to_string(timeout_s) + " s (HDF5 loops on it)" + unusable);
  throw ConfigError("'" + path + "' is damaged: " +
                    std::string("reading it crashes the HDF5 library (") + ::strsignal(sig) +
                    ")" + unusable);
}

}  // namespace quadmc
