#pragma once
/// @file
/// The output file of a search over a study's `[sample]` space (`quadmc rare`,
/// `quadmc worst`): checked apart from the config before any simulation, written under
/// its locked temporary name and renamed when complete; an unfinished search leaves no
/// file (it is rerun from the start). The root holds the provenance and what every
/// search file holds (study name, variants, drawn dimensions, seed, simulations).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "quadmc/study/study_plan.hpp"

namespace H5 {
class Group;
}

namespace quadmc {

class OutputLock;

class SearchOutput {
 public:
  /// `out` may be empty (then results/<study name>_<suffix>.h5); `config` is the input
  /// it must not be; `command_line` goes into the provenance.
  SearchOutput(std::string out, bool force, std::string config, std::string command_line);
  ~SearchOutput();
  SearchOutput(const SearchOutput&) = delete;
  SearchOutput& operator=(const SearchOutput&) = delete;

  /// Resolves the default path, refuses an output that exists without `force`, is the
  /// config, is being written or cannot be written (OutputError), and takes its lock.
  void check(const StudyPlan& plan, const std::string& suffix);
  /// Writes the file: the common root attributes, then `fill(root)`; renames it over
  /// the output. Throws OutputError.
  void write(const StudyPlan& plan, std::uint64_t seed, std::uint64_t simulations,
             const std::function<void(H5::Group&)>& fill);
  const std::string& path() const { return out_; }

 private:
  std::string out_, config_, command_line_;
  bool force_{false};
  std::unique_ptr<OutputLock> lock_;
};

/// Whether `path` is an HDF5 file whose root has attribute `attr` and group `group`.
bool is_search_file(const std::string& path, const std::string& attr,
                    const std::string& group);

}  // namespace quadmc
