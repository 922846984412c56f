// Fuzz harness of the study-file reader (summarize, merge): a valid study file is edited
// as the input says — root attributes removed or given other types and values, datasets
// removed or replaced by ones of another size — and read back. Every such file must be
// read or refused with an error, never crash or read out of bounds. The edits work at the
// level of attributes and datasets: the reader's own checks are under test, not HDF5's
// byte-level parser.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/h5.hpp"
#include "quadmc/io/study_reader.hpp"
#include "quadmc/io/study_writer.hpp"
#include "quadmc/study/config.hpp"
#include "study_template.hpp"

using namespace quadmc;

namespace {

const char* kAttrs[] = {"variants",  "n_samples",   "n_points",   "plant",
                        "reference", "sampler",     "study_name", "seed",
                        "sim_steps", "simulations", "complete",   "wall_time_s",
                        "cpu_time_s"};
const char* kSets[] = {"variants/rteel+sbs/failures/n_run",
                       "variants/rteel+sbs/failures/counts",
                       "variants/rteel+sbs/failures/failure_rate",
                       "variants/rteel+sbs/failures/failure_ci_lo",
                       "variants/rteel+sbs/failures/failure_ci_hi",
                       "variants/rteel+sbs/summary",
                       "variants/teel+sbs/summary",
                       "variants/teel+sbs/failures",
                       "comparison/rteel+sbs/pos_rms",
                       "comparison/rteel+sbs",
                       "sweep/point",
                       "sweep",
                       "variants/rteel+sbs"};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/quadmc_fuzz_XXXXXX";
    return std::string(::mkdtemp(tmpl));
  }();
  static const std::string bytes = [] {
    h5::silence_errors();
    return fuzz::write_template(dir + "/template.h5", fuzz::template_plan());
  }();
  const std::string path = dir + "/study.h5";
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  try {
    h5::File f = h5::File::open(path, true);
    H5::Group root = f.root();
    std::size_t k = 0;
    auto next = [&]() -> unsigned { return k < size ? data[k++] : 0u; };
    while (k < size) {
      const unsigned op = next() % 6, target = next();
      const std::string attr = kAttrs[target % (sizeof kAttrs / sizeof *kAttrs)];
      const std::string set = kSets[target % (sizeof kSets / sizeof *kSets)];
      try {
        switch (op) {
          case 0:
            if (h5::has_attr(root, attr)) root.removeAttr(attr);
            break;
          case 1: {
            std::string s;
            for (unsigned n = next() % 12; n > 0 && k < size; --n)
              s += static_cast<char>(next());
            h5::set_attr(root, attr, s);
            break;
          }
          case 2: {
            const unsigned v = next();
            h5::set_attr(root, attr,
                         static_cast<std::uint64_t>(v < 250 ? v : (1ull << (v % 64))));
            break;
          }
          case 3:
            h5::remove_if_exists(root, set);
            break;
          case 4: {
            h5::remove_if_exists(root, set);
            const auto slash = set.rfind('/');
            const H5::Group g = slash == std::string::npos
                                    ? root
                                    : h5::ensure_group(root, set.substr(0, slash));
            std::vector<double> v(next() % 40, 0.5);
            h5::write_doubles(g, set.substr(slash == std::string::npos ? 0 : slash + 1),
                              v);
            break;
          }
          default:
            h5::set_attr(root, attr, static_cast<double>(static_cast<int>(next()) - 128));
        }
      } catch (const h5::Error&) {
      } catch (const H5::Exception&) {
      }
    }
    f.flush();
  } catch (const h5::Error&) {
    return 0;
  }
  try {
    const StudyFileSummary s = read_study_summary(path);
    (void)s.point_label(s.n_points > 0 ? s.n_points - 1 : 0);
  } catch (const std::exception&) {
  } catch (const H5::Exception&) {
  }
  return 0;
}
