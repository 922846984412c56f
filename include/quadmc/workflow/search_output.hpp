#pragma once
/// @file
/// The output file of a search over a study's `[sample]` space (`quadmc rare`,
/// `quadmc worst`): checked apart from the config before any simulation, written under
/// its locked temporary name and renamed when complete. The root holds the provenance
/// and what every search file holds (study name, variants, drawn dimensions, seed,
/// simulations).
///
/// Resume: the temporary file keeps a journal, /journal/<variant>, every value the
/// search has evaluated, in evaluation order, flushed after each batch. A search is a
/// pure function of its definition (`fingerprint`) and of these values, so `--resume`
/// replays the journal in place of the simulations it holds and then goes on: the same
/// file bit for bit as an uninterrupted search. An interrupted search keeps its
/// temporary file once it holds a batch; one stopped before leaves nothing.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "quadmc/study/study_plan.hpp"

namespace H5 {
class Group;
}

namespace quadmc {

class OutputLock;

class SearchOutput {
 public:
  /// `out` may be empty (then results/<study name>_<suffix>.h5); `config` is the input
  /// it must not be; `command_line` goes into the provenance; `resume` continues the
  /// interrupted search in FILE.partial.
  SearchOutput(std::string out, bool force, bool resume, std::string config,
               std::string command_line);
  ~SearchOutput();
  SearchOutput(const SearchOutput&) = delete;
  SearchOutput& operator=(const SearchOutput&) = delete;

  /// Resolves the default path, refuses an output that exists without `force`, is the
  /// config, is being written or cannot be written (OutputError), an interrupted search
  /// there without `--resume` or `--force` (OutputError) and `--resume` without one
  /// (ConfigError), and takes its lock.
  void check(const StudyPlan& plan, const std::string& suffix);
  /// Starts the temporary file: a new one recording `fingerprint`, or with resume the
  /// interrupted one, whose fingerprint must be the same (ConfigError naming what
  /// differs otherwise). Returns its journal: the values evaluated so far per variant.
  std::map<std::string, std::vector<double>> begin(const std::string& fingerprint);
  /// Appends n values to the journal of `variant` and flushes the file (OutputError).
  void journal(const std::string& variant, const double* values, std::size_t n);
  /// Writes the results into the temporary file: the common root attributes, then
  /// `fill(root)`; renames it over the output. Throws OutputError.
  void write(const StudyPlan& plan, std::uint64_t seed, std::uint64_t simulations,
             const std::function<void(H5::Group&)>& fill);
  const std::string& path() const { return out_; }

 private:
  std::string out_, config_, command_line_;
  bool force_{false}, resume_{false};
  std::unique_ptr<OutputLock> lock_;
  struct Journal;
  std::unique_ptr<Journal> journal_;  ///< the open temporary file, after begin()
  std::uint64_t journaled_{0};        ///< values written to it by this process or before
};

/// One variant's journal during a search: replays the values an interrupted search
/// evaluated (in whole batches, as they were journalled), then records the new ones.
class JournalReplay {
 public:
  JournalReplay(SearchOutput& out, std::string variant, std::vector<double> done)
      : out_(&out), variant_(std::move(variant)), done_(std::move(done)) {}
  /// Fills v[0..n) from the journal when it holds the next n values (true); false when
  /// the journal is used up (the caller evaluates them, then calls record()). Throws
  /// ConfigError when the journal ends inside the batch (not a file this search wrote).
  bool replay(std::size_t n, double* v);
  /// Journals n newly evaluated values (flushed).
  void record(const double* v, std::size_t n) { out_->journal(variant_, v, n); }

 private:
  SearchOutput* out_;
  std::string variant_;
  std::vector<double> done_;
  std::size_t cursor_{0};
};

/// The message of an interrupted search after `simulations` (journalled in the temporary
/// file of `out` when > 0: the same command with --resume continues it).
std::string interrupted_message(std::uint64_t simulations, const std::string& out);

/// Whether `path` is an HDF5 file whose root has attribute `attr` and group `group`.
bool is_search_file(const std::string& path, const std::string& attr,
                    const std::string& group);

}  // namespace quadmc
