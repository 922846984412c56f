#include "io/damage_probe.hpp"

#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "quadmc/study/parameters.hpp"

namespace quadmc {

namespace {

// Reads an attribute or a dataset whole in its own (native) memory type; the
// variable-length parts (strings) are read and released as HDF5 allocates them.
herr_t read_attribute(hid_t obj, const char* name, const H5A_info_t*, void*) {
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0) return 0;
  const hid_t ft = H5Aget_type(a), mt = H5Tget_native_type(ft, H5T_DIR_DEFAULT);
  const hid_t sp = H5Aget_space(a);
  const hssize_t n = H5Sget_simple_extent_npoints(sp);
  const size_t sz = mt >= 0 ? H5Tget_size(mt) : 0;
  if (n > 0 && sz > 0 && static_cast<double>(n) * static_cast<double>(sz) < 1e9) {
    std::vector<unsigned char> buf(static_cast<size_t>(n) * sz);
    // variable-length parts (strings) are allocated by HDF5: released again
    if (H5Aread(a, mt, buf.data()) >= 0) H5Dvlen_reclaim(mt, sp, H5P_DEFAULT, buf.data());
  }
  H5Sclose(sp);
  if (mt >= 0) H5Tclose(mt);
  H5Tclose(ft);
  H5Aclose(a);
  return 0;
}

herr_t read_object(hid_t loc, const char* name, const H5O_info_t* info, void*) {
  const hid_t o = H5Oopen(loc, name, H5P_DEFAULT);
  if (o < 0) return 0;
  H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, read_attribute, nullptr);
  if (info->type == H5O_TYPE_DATASET) {
    const hid_t ft = H5Dget_type(o), mt = H5Tget_native_type(ft, H5T_DIR_DEFAULT);
    const hid_t sp = H5Dget_space(o);
    const hssize_t n = H5Sget_simple_extent_npoints(sp);
    const size_t sz = mt >= 0 ? H5Tget_size(mt) : 0;
    if (n > 0 && sz > 0 && static_cast<double>(n) * static_cast<double>(sz) < 4e9) {
      std::vector<unsigned char> buf(static_cast<size_t>(n) * sz);
      if (H5Dread(o, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) >= 0)
        H5Dvlen_reclaim(mt, sp, H5P_DEFAULT, buf.data());
    }
    H5Sclose(sp);
    if (mt >= 0) H5Tclose(mt);
    H5Tclose(ft);
  }
  H5Oclose(o);
  return 0;
}

// The child: every object and attribute of the file, errors silenced.
[[noreturn]] void read_all_and_exit(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) ::_exit(1);  // an ordinary error: the real read says which
  H5Aiterate2(f, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, read_attribute, nullptr);
  H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_NATIVE, read_object, nullptr, H5O_INFO_BASIC);
  H5Fclose(f);
  ::_exit(0);
}

}  // namespace

void probe_readable(const std::string& path, unsigned timeout_s) {
  const pid_t pid = ::fork();
  if (pid < 0) return;  // cannot probe: read as before
  if (pid == 0) {
    ::alarm(timeout_s);  // a read that never ends is damage too
    read_all_and_exit(path);
  }
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0) {
    if (errno != EINTR) return;
  }
  if (!WIFSIGNALED(st)) return;
  const int sig = WTERMSIG(st);
  throw ConfigError(
      "'" + path + "' is damaged: " +
      (sig == SIGALRM ? "reading it does not end (more than " + std::to_string(timeout_s) + " s)"
                      : std::string("reading it crashes the HDF5 library (") +
                            ::strsignal(sig) + ")") +
      "; it cannot be used (a copy from before the damage, or run the study again)");
}

}  // namespace quadmc
