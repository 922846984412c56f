#pragma once
/// @file
/// The study workflow as a library (docs/design.md, "Study session"): build the plan,
/// create or resume the output file (or one shard of it), run the remaining (sample,
/// variant) items block by block in this process or through a distributor (MPI), and
/// finish the file with its summaries. Every front end drives a study through a
/// StudySession: the CLI (`quadmc run`) only parses options and prints.
///
///   StudySession s(request);      // plan; throws ConfigError; touches no file
///   s.open();                     // create / resume the file; ConfigError, OutputError
///   s.run();                      // or s.run(distributor); polls s.stop_flag()
///   StudyReport r = s.finish();   // summaries when complete; OutputError
///
/// Single-threaded use of one session (its simulations run on OpenMP threads).

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "quadmc/io/study_writer.hpp"
#include "quadmc/study/criteria.hpp"
#include "quadmc/study/runner.hpp"
#include "quadmc/study/shard.hpp"
#include "quadmc/study/study_plan.hpp"
#include "quadmc/workflow/output_file.hpp"

namespace quadmc {

/// Memory of one result row (point, sample, variant) of a study: status, metrics and the
/// message string. A study whose rows need more than 80 % of the machine's memory is
/// refused (ConfigError) before any set-up.
inline constexpr std::size_t kStudyRowBytes =
    1 + kMetricSlots * sizeof(double) + sizeof(std::string);

/// What a front end asks for (the options of `quadmc run`).
struct StudyRequest {
  std::string config;             ///< STUDY.ini
  std::vector<std::string> sets;  ///< `section.key=value` overrides, in order
  /// `--require 'VARIANT: EXPR'` criteria, added to the config's [criteria].
  std::vector<std::string> requirements;
  std::optional<long> samples;      ///< overrides study.samples (>= 1)
  std::optional<std::string> seed;  ///< overrides study.seed
  /// Output file; empty: results/<study.name>[.shard-k-of-n].h5.
  std::string out;
  /// kCreate refuses an existing file, kResume finishes one, kForce overwrites one.
  enum class Mode { kCreate, kResume, kForce } mode{Mode::kCreate};
  std::string shard;            ///< "k/n" (job arrays) or empty
  int threads{0};               ///< OpenMP threads, >= 1; 0: all cores
  std::uint64_t stop_after{0};  ///< testing aid: stop after this many simulations
  /// Testing aid: end the process at once (exit 137, no flush, as kill -9 would) once
  /// this many simulations are done.
  std::uint64_t crash_after{0};
  /// Finished rows are written and flushed at most this often [s] (and at the end and on
  /// a stop request); a crash loses at most this much work. 0: after every block.
  double flush_interval_s{1.0};
  std::string command_line;  ///< provenance (root attribute command_line)
};

/// What one invocation did.
struct StudyReport {
  std::string out;           ///< the study file (once complete)
  std::string partial;       ///< where it is while incomplete: out + ".partial"
  bool complete{false};      ///< every item of the (shard's) samples ran
  Throughput throughput;     ///< this invocation, every rank
  std::uint64_t not_run{0};  ///< items left when not complete
  std::uint64_t errors{0};   ///< simulations with status error
  /// Sampled cases with status invalid (rows of the first variant; every variant has
  /// the same), and the rows run (valid or not) they are counted among.
  std::uint64_t invalid{0}, cases{0};
  /// The keys the invalid cases violate, with their counts ("vehicle.mass (12)").
  std::string invalid_keys;
  /// The first invalid case: "sample 3: vehicle.mass = -0.31 violates mass > 0".
  std::string invalid_example;
  /// "12 of 200 sampled cases are invalid ..." ("" when none), the warning of `run`.
  std::string invalid_warning() const;
  int threads{1};  ///< OpenMP threads per rank
  int ranks{1};    ///< MPI ranks (1 without a distributor)
  /// The study's criteria, evaluated when it is complete (not on a shard).
  std::vector<CriterionResult> criteria;
  /// The one-line throughput summary ("quadmc run: N simulations, ... -> FILE").
  std::string brief() const;
};

/// Called with each finished block and the CPU seconds it cost on another rank (0 for
/// work done in this process); on the session's thread.
using BlockSink = std::function<void(BlockResults&, double remote_cpu_s)>;

/// Distribution of a study's blocks over processes (the MPI master of the CLI).
class StudyDistributor {
 public:
  virtual ~StudyDistributor() = default;
  /// Number of processes taking part.
  virtual int ranks() const = 0;
  /// Runs every not-yet-run item (per `done`) of the shard's samples in blocks of at most
  /// `block_samples` samples and hands each finished block to `sink` on the calling
  /// thread; hands out no more work once *stop is set. Returns true when every item
  /// ran. Throws std::runtime_error when a block cannot be stored.
  virtual bool run(const StudyPlan& plan, const SampleGenerator& gen, int threads,
                   const Shard& shard, std::uint64_t block_samples,
                   const StudyResults& done, const BlockSink& sink,
                   const std::atomic<bool>* stop) = 0;
};

/// One study run (see the file comment).
class StudySession {
 public:
  /// Builds the plan from the request. Throws ConfigError naming the key and the value
  /// for invalid input; creates no file.
  explicit StudySession(const StudyRequest& request);
  ~StudySession();
  StudySession(const StudySession&) = delete;  ///< holds a file and a stop flag
  StudySession& operator=(const StudySession&) = delete;

  const StudyPlan& plan() const { return *plan_; }
  const SampleGenerator& generator() const { return *gen_; }
  /// Non-fatal problems of the config (e.g. a value a [sample] entry replaces).
  const std::vector<std::string>& warnings() const { return plan_->warnings; }
  const std::string& output() const { return out_; }
  const Shard& shard() const { return shard_; }
  int threads() const { return threads_; }

  /// Called from the session's thread at most every ~0.2 s: (done, total) simulations.
  void set_progress(std::function<void(std::uint64_t, std::uint64_t)> f) {
    progress_ = std::move(f);
  }
  /// Setting this flag (a signal handler may) stops the run after the simulations in
  /// flight; their results are written and the file stays resumable.
  std::atomic<bool>& stop_flag() { return stop_; }

  /// Creates the output (or resumes it). The study is written to FILE.partial under an
  /// exclusive lock and renamed over FILE when complete (a previous FILE stays intact
  /// until then); --resume continues FILE.partial (or a copy of FILE). Throws
  /// ConfigError for a --resume that does not fit the file (message names the
  /// difference) and OutputError when FILE exists without kResume/kForce, another
  /// process writes it ("in use by pid N") or it cannot be written. Leaves a refused
  /// file untouched.
  void open();
  /// Removes the output this session created (a stop before any simulation ran).
  void discard();
  /// Runs the remaining items in this process (OpenMP), writing every block. Returns
  /// true when complete, false when stopped.
  bool run();
  /// Runs them through a distributor (MPI), this process writing every block.
  bool run(StudyDistributor& distributor);
  /// Adds this invocation's throughput to the file, writes the summaries, failures and
  /// comparisons when complete, and reports. Throws OutputError when a block or the
  /// summaries could not be written.
  StudyReport finish();

 private:
  void start_clock();
  /// Queues the finished samples [i0, i1) and their traces; writes and flushes every
  /// queued row when the flush interval has passed (or `force`).
  void finished_block(std::uint64_t i0, std::uint64_t i1,
                      std::map<std::uint64_t, std::vector<Trace>>& traces);
  void flush_pending();
  std::uint64_t remaining() const;

  StudyRequest request_;
  std::unique_ptr<StudyPlan> plan_;
  std::unique_ptr<SampleGenerator> gen_;
  Shard shard_;
  std::string out_;
  int threads_{1};
  int ranks_{1};
  std::string partial_;
  std::unique_ptr<OutputLock> lock_;
  std::optional<StudyWriter> writer_;
  StudyResults results_;
  std::function<void(std::uint64_t, std::uint64_t)> progress_;
  std::atomic<bool> stop_{false};
  bool complete_{false};
  std::string write_error_;
  double wall0_{0.0}, cpu0_{0.0}, remote_cpu_{0.0};
  // Rows finished but not yet written: sample ranges [i0, i1) (every point), traces.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> pending_rows_;
  std::map<std::uint64_t, std::vector<Trace>> pending_traces_;
  double last_flush_{0.0};
};

/// CPU seconds of this process (all threads).
double process_cpu_seconds();

}  // namespace quadmc
