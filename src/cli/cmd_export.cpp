// quadmc export: the tidy long table of a study file (workflow/study_table.hpp) as CSV.

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "cli_args.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "io/damage_probe.hpp"
#include "quadmc/workflow/errors.hpp"
#include "quadmc/workflow/output_file.hpp"
#include "quadmc/workflow/study_table.hpp"

namespace quadmc::cli {

int cmd_export(int argc, char** argv) {
  po::options_description desc(
      "usage: quadmc export FILE.h5 [--out table.csv]\n\nWrites the per-sample results "
      "of "
      "a study file as one tidy CSV table: a row per\n(variant, point, sample) with the "
      "sweep values, every sampled parameter, every\nmetric, status and message (one "
      "header line; NaN, Inf and -Inf as numbers).\nWithout --out the table goes to "
      "stdout.\n\noptions");
  std::string file, out;
  desc.add_options()("help,h", "show this help")(
      "out,o", po::value(&out),
      "CSV file to write (written under a temporary name, then "
      "renamed)");
  po::options_description hidden;
  hidden.add_options()("file", po::value(&file));
  po::variables_map vm;
  if (!parse_args(argc, argv, desc, hidden, {{"file", 1}}, "export", vm)) return kExitOk;
  if (file.empty()) throw CliError{kExitInvalid, "FILE.h5 is required"};
  if (!file_exists(file) && file_exists(partial_path(file))) {
    check_not_being_written(partial_path(file));
    throw CliError{kExitInvalid, "'" + file + "' does not exist yet: '" +
                                     partial_path(file) +
                                     "' holds an interrupted study (export it by that "
                                     "name, or finish it with quadmc run STUDY.ini "
                                     "--resume --out " +
                                     file + ")"};
  }
  // --out, or its temporary, onto the input (`export x.h5.partial --out x.h5`) would
  // destroy the study (issue 38.5); checked, with the path itself, before reading.
  if (!out.empty()) check_output_apart("--out", out, {{"the study file", file}});
  probe_readable(file);  // a damaged file: exit 2, not a crash (issue 38.9)
  const StudyTable table = read_study_table(file);
  if (!table.complete)
    std::fprintf(stderr,
                 "quadmc export: warning: '%s' is an incomplete study: %llu rows not run "
                 "yet are left out\n",
                 file.c_str(), static_cast<unsigned long long>(table.not_run));
  if (out.empty()) {
    write_csv(table, std::cout, "stdout");
    return kExitOk;
  }
  const std::string tmp = partial_path(out);
  // Created exclusively (or a regular file of one name), locked: a second export to the
  // same --out is refused instead of interleaving (issue 38.7).
  const OutputLock lock(tmp);
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    try {
      if (!f) throw OutputError("cannot create '" + tmp + "'");
      write_csv(table, f, "'" + tmp + "'");
      f.close();
      if (!f) throw OutputError("cannot write '" + tmp + "'");
    } catch (...) {
      std::remove(tmp.c_str());
      throw;
    }
  }
  if (std::rename(tmp.c_str(), out.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw OutputError("cannot move '" + tmp + "' to '" + out + "': " + why);
  }
  std::fprintf(stderr, "quadmc export: %zu rows x %zu columns -> %s\n", table.rows,
               table.columns.size(), out.c_str());
  return kExitOk;
}

}  // namespace quadmc::cli
