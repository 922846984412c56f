// Fuzz harness of every study-file reader on damaged HDF5 bytes (issue 38.9): a real
// study file (2 variants x 4 samples x 2 sweep points, with traces and result rows) is
// damaged as the input says -- bytes flipped at chosen offsets (superblock, object
// headers, B-trees, the global heap of the message strings, raw data alike), runs of
// bytes overwritten, the file truncated -- and then read the way the commands read it:
// the damage probe first (summarize, export, diff, merge and quadmc.open call it), then
// the summary, the result rows and the sensitivity tables. Each must read the file or
// refuse it with an exception; a crash, a hang or an out-of-bounds access fails the
// fuzzer. The other study harness (fuzz_study_reader) edits attributes and datasets
// through HDF5; this one works below HDF5, on the bytes.
//
// Input: a sequence of 6-byte edits (u32 little-endian offset modulo the file size,
// one op byte, one value byte); op 0-5 XOR the value into the byte, 6 overwrites 16 bytes
// with the value, 7 truncates the file at the offset.

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/damage_probe.hpp"
#include "io/h5.hpp"
#include "quadmc/io/study_reader.hpp"
#include "quadmc/io/study_writer.hpp"
#include "quadmc/study/config.hpp"
#include "quadmc/study/parameters.hpp"
#include "study_template.hpp"

using namespace quadmc;


extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The damaged file of the last input stays in `dir` after a crash; a run that ends
  // normally removes it.
  static const std::string dir = [] {
    char tmpl[] = "/tmp/quadmc_fuzz_h5_XXXXXX";
    return std::string(::mkdtemp(tmpl));
  }();
  // Registered after dir's destructor, so it runs before it.
  static const bool cleanup = [] {
    return std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }) == 0;
  }();
  (void)cleanup;
  static const StudyPlan plan = fuzz::template_plan();
  static const std::string original = [] {
    h5::silence_errors();
    return fuzz::write_template(dir + "/template.h5", plan);
  }();
  std::string bytes = original;
  for (std::size_t k = 0; k + 6 <= size && !bytes.empty(); k += 6) {
    const std::uint32_t at = static_cast<std::uint32_t>(data[k]) |
                             static_cast<std::uint32_t>(data[k + 1]) << 8 |
                             static_cast<std::uint32_t>(data[k + 2]) << 16 |
                             static_cast<std::uint32_t>(data[k + 3]) << 24;
    const std::size_t pos = at % bytes.size();
    const unsigned op = data[k + 4] % 8;
    const char value = static_cast<char>(data[k + 5]);
    if (op <= 5)
      bytes[pos] = static_cast<char>(bytes[pos] ^ (value == 0 ? 1 : value));
    else if (op == 6)
      for (std::size_t j = pos; j < bytes.size() && j < pos + 16; ++j) bytes[j] = value;
    else
      bytes.resize(pos);
  }
  const std::string path = dir + "/study.h5";
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  try {
    probe_readable(path, 2);  // a healthy read takes milliseconds; a hang costs 2 s
  } catch (const ConfigError&) {
    return 0;  // refused as damaged: what every reader command then reports (exit 2)
  }
  try {
    const StudyFileSummary s = read_study_summary(path);
    (void)s.point_label(s.n_points > 0 ? s.n_points - 1 : 0);
  } catch (const std::exception&) {
  } catch (const H5::Exception&) {
  }
  try {
    StudyResults r;
    r.reset(plan.variants.size(), plan.n_samples * plan.n_points());
    read_result_rows(path, plan, 0, plan.n_samples, r);
  } catch (const std::exception&) {
  } catch (const H5::Exception&) {
  }
  try {
    (void)read_sensitivity(path);
  } catch (const std::exception&) {
  } catch (const H5::Exception&) {
  }
  return 0;
}
