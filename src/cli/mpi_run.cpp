#include "mpi_run.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#ifdef QUADMC_HAVE_MPI
#include <mpi.h>
#endif

namespace quadmc::cli::mpi {

namespace {

[[maybe_unused]] bool g_started = false;

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Minimal byte (de)serialisation of block results for MPI messages.
class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    buf_.insert(buf_.end(), p, p + sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    const auto* p = reinterpret_cast<const char*>(v.data());
    buf_.insert(buf_.end(), p, p + v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    buf_.insert(buf_.end(), s.begin(), s.end());
  }
  std::vector<char>& bytes() { return buf_; }

 private:
  std::vector<char> buf_;
};

class Reader {
 public:
  explicit Reader(const std::vector<char>& b) : b_(b) {}
  template <class T>
  T pod() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> vec() {
    const auto n = pod<std::uint64_t>();
    need(n * sizeof(T));
    std::vector<T> v(n);
    std::memcpy(v.data(), b_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s(b_.data() + pos_, n);
    pos_ += n;
    return s;
  }

 private:
  void need(std::size_t n) {
    if (pos_ + n > b_.size()) throw std::runtime_error("MPI message truncated");
  }
  const std::vector<char>& b_;
  std::size_t pos_{0};
};

void put_block(Writer& w, const BlockResults& b, double cpu_s) {
  w.pod(b.i0);
  w.pod(b.i1);
  w.pod(cpu_s);
  w.pod(b.rows.sim_steps);
  w.pod(b.rows.simulations);
  w.pod(b.rows.simulated_s);
  w.pod<std::uint64_t>(b.rows.variants.size());
  for (const auto& v : b.rows.variants) {
    w.vec(v.status);
    w.vec(v.metrics);
    for (const auto& m : v.messages) w.str(m);
  }
  w.pod<std::uint64_t>(b.traces.size());
  for (const auto& [row, per_variant] : b.traces) {
    w.pod(row);
    w.pod<std::uint64_t>(per_variant.size());
    for (const Trace& t : per_variant) {
      w.pod<std::uint64_t>(t.columns().size());
      for (const auto& c : t.columns()) {
        w.str(c.name);
        w.pod<std::int32_t>(c.width);
        w.str(c.unit);
        w.vec(c.data);
      }
    }
  }
}

BlockResults get_block(Reader& r, double& cpu_s) {
  BlockResults b;
  b.i0 = r.pod<std::uint64_t>();
  b.i1 = r.pod<std::uint64_t>();
  cpu_s = r.pod<double>();
  b.rows.sim_steps = r.pod<std::uint64_t>();
  b.rows.simulations = r.pod<std::uint64_t>();
  b.rows.simulated_s = r.pod<double>();
  const auto nv = r.pod<std::uint64_t>();
  b.rows.variants.resize(nv);
  for (auto& v : b.rows.variants) {
    v.status = r.vec<std::uint8_t>();
    v.metrics = r.vec<double>();
    v.messages.resize(v.status.size());
    for (auto& m : v.messages) m = r.str();
  }
  const auto nt = r.pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < nt; ++k) {
    const auto row = r.pod<std::uint64_t>();
    std::vector<Trace> per_variant(r.pod<std::uint64_t>());
    for (Trace& t : per_variant) {
      const auto nc = r.pod<std::uint64_t>();
      for (std::uint64_t c = 0; c < nc; ++c) {
        const std::string name = r.str();
        const int width = r.pod<std::int32_t>();
        const std::string unit = r.str();
        const int id = t.add_column(name, width, unit);
        const std::vector<double> data = r.vec<double>();
        const std::size_t rows =
            width > 0 ? data.size() / static_cast<std::size_t>(width) : 0;
        for (std::size_t i = 0; i < rows; ++i) t.put(id, data.data() + i * width);
      }
    }
    b.traces.emplace(row, std::move(per_variant));
  }
  return b;
}

#ifdef QUADMC_HAVE_MPI
enum Tag : int { kRequest = 1, kWork = 2, kStop = 3, kResult = 4 };

// MPI counts are int: refuse (rather than truncate) a message above 2 GiB.
int message_size(const std::vector<char>& bytes) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) {
    throw std::runtime_error("MPI message of " + std::to_string(bytes.size()) +
                             " bytes exceeds 2 GiB; run fewer variants or sweep points");
  }
  return static_cast<int>(bytes.size());
}

// Samples [i0, i1) and, per variant, their items (point-major) not yet run.
struct Block {
  std::uint64_t i0{0}, i1{0};
  std::vector<std::vector<std::uint8_t>> todo;
};

// The items of samples [i0, i1) that `results` has not run; false when there are none.
bool unfinished_block(const StudyPlan& plan, const StudyResults& results, std::uint64_t i0,
                      std::uint64_t i1, Block& out) {
  const std::uint64_t N = plan.n_samples, P = plan.n_points(), nb = i1 - i0;
  const std::size_t V = plan.variants.size();
  const auto not_run = static_cast<std::uint8_t>(Status::kNotRun);
  out = Block{i0, i1, std::vector<std::vector<std::uint8_t>>(
                          V, std::vector<std::uint8_t>(P * nb, 0))};
  bool any = false;
  for (std::size_t v = 0; v < V; ++v)
    for (std::uint64_t p = 0; p < P; ++p)
      for (std::uint64_t i = i0; i < i1; ++i)
        if (results.variants[v].status[p * N + i] == not_run) {
          out.todo[v][p * nb + (i - i0)] = 1;
          any = true;
        }
  return any;
}

// Rank 0 of a distributed study: hands blocks out to the workers on request, computes
// blocks itself on a second thread (the traced ones always: time series never travel
// over MPI), and stores every result through the session's sink from this (main) thread,
// the only one that calls MPI and HDF5.
class Coordinator {
 public:
  Coordinator(const StudyPlan& plan, const SampleGenerator& gen, int threads,
              const StudyResults& results, const BlockSink& sink,
              const std::atomic<bool>* cancel)
      : plan_(plan), gen_(gen), threads_(threads), results_(results), sink_(sink),
        cancel_(cancel), workers_(size() - 1) {}

  /// Runs samples [first, last) in blocks of B; throws the first storing error.
  void run(std::uint64_t first, std::uint64_t last, std::uint64_t B) {
    // Every block with a not-yet-run item, prepared up front so that handing a block out
    // never reads `results` while it is being updated.
    for (std::uint64_t i0 = first; i0 < last; i0 += B) {
      Block blk;
      if (unfinished_block(plan_, results_, i0, std::min(last, i0 + B), blk))
        queue_.push_back(std::move(blk));
    }
    std::thread local([this] { compute_locally(); });
    while (workers_ > 0 || local_running_.load() || local_pending()) {
      const bool stored = drain_local();
      const bool received = workers_ > 0 && poll_worker();
      if (!stored && !received) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    local.join();
    if (!failure_.empty()) throw std::runtime_error(failure_);
  }

 private:
  bool stopped() const { return cancel_ && cancel_->load(std::memory_order_relaxed); }

  // The next block (for a worker: one that is not traced); false when none is left.
  bool take(Block& out, bool local) {
    std::lock_guard<std::mutex> lock(mu_);
    if (stopped()) return false;
    const auto n_traces = static_cast<std::uint64_t>(plan_.config.study.traces);
    for (auto it = queue_.begin(); it != queue_.end(); ++it) {
      if (!local && it->i0 < n_traces) continue;
      out = std::move(*it);
      queue_.erase(it);
      return true;
    }
    return false;
  }

  // Rank 0's own thread: its CPU time is measured for the whole process by the caller.
  void compute_locally() {
    Block blk;
    while (take(blk, true)) {
      BlockResults out;
      run_block(plan_, gen_, blk.i0, blk.i1, blk.todo, threads_,
                [this] { return stopped(); }, {}, out);
      std::lock_guard<std::mutex> lock(mu_);
      local_done_.emplace_back(std::move(out), 0.0);
    }
    local_running_.store(false);
  }

  // The session stores the block in `results` and writes it (CPU time of a remote rank;
  // 0 for rank 0's own blocks). After a failure nothing more is stored.
  void store(BlockResults& b, double cpu) {
    if (!failure_.empty()) return;
    try {
      sink_(b, cpu);
    } catch (const std::exception& e) {
      failure_ = e.what();
    }
  }

  bool local_pending() {
    std::lock_guard<std::mutex> lock(mu_);
    return !local_done_.empty();
  }

  // Stores the blocks rank 0 has computed; whether there were any.
  bool drain_local() {
    bool any = false;
    std::unique_lock<std::mutex> lock(mu_);
    while (!local_done_.empty()) {
      auto item = std::move(local_done_.front());
      local_done_.pop_front();
      lock.unlock();
      store(item.first, item.second);
      lock.lock();
      any = true;
    }
    return any;
  }

  void send_next(int dest) {
    Block blk;
    if (!take(blk, false)) {
      MPI_Send(nullptr, 0, MPI_BYTE, dest, kStop, MPI_COMM_WORLD);
      --workers_;
      return;
    }
    Writer w;
    w.pod(blk.i0);
    w.pod(blk.i1);
    for (const auto& t : blk.todo) w.vec(t);
    MPI_Send(w.bytes().data(), message_size(w.bytes()), MPI_BYTE, dest, kWork,
             MPI_COMM_WORLD);
  }

  // Items of a block a stopping worker left unfinished go back into the queue.
  void requeue_unfinished(const BlockResults& b) {
    Block again;
    if (!unfinished_block(plan_, results_, b.i0, b.i1, again)) return;
    std::lock_guard<std::mutex> lock(mu_);
    queue_.push_front(std::move(again));
  }

  // One message from a worker (a request or a result), answered with the next block or
  // a stop; whether there was one.
  bool poll_worker() {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) return false;
    int count = 0;
    MPI_Get_count(&st, MPI_BYTE, &count);
    buf_.resize(static_cast<std::size_t>(count));
    MPI_Recv(buf_.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    // The first byte of a result says whether that worker is leaving (read even if the
    // rest cannot be stored, so the loop never waits for a worker that has left).
    const bool worker_stops = st.MPI_TAG == kResult && !buf_.empty() && buf_[0] != 0;
    if (st.MPI_TAG == kResult && failure_.empty()) {
      try {
        Reader r(buf_);
        r.pod<std::uint8_t>();
        double cpu = 0.0;
        BlockResults b = get_block(r, cpu);
        store(b, cpu);
        if (worker_stops) requeue_unfinished(b);
      } catch (const std::exception& e) {
        failure_ = e.what();
      }
    }
    if (!failure_.empty()) {
      std::lock_guard<std::mutex> lock(mu_);
      queue_.clear();  // results can no longer be stored: hand out no more work
    }
    if (worker_stops) {
      --workers_;  // it has left the loop; send it nothing more
    } else {
      send_next(st.MPI_SOURCE);
    }
    return true;
  }

  const StudyPlan& plan_;
  const SampleGenerator& gen_;
  const int threads_;
  const StudyResults& results_;
  const BlockSink& sink_;
  const std::atomic<bool>* cancel_;
  int workers_;
  std::mutex mu_;  // guards queue_ and local_done_
  std::deque<Block> queue_;
  std::deque<std::pair<BlockResults, double>> local_done_;
  std::atomic<bool> local_running_{true};
  std::vector<char> buf_;
  std::string failure_;
};
#endif

}  // namespace

void init(int* argc, char*** argv) {
#ifdef QUADMC_HAVE_MPI
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  g_started = true;
  if (provided < MPI_THREAD_FUNNELED && rank() == 0) {
    std::fprintf(
        stderr,
        "quadmc: warning: the MPI library grants thread level %d < FUNNELED; quadmc "
        "calls MPI from the main thread only, but runs OpenMP threads beside it\n",
        provided);
  }
#else
  (void)argc;
  (void)argv;
  (void)launched_by_mpi;
#endif
}

void finalize() {
#ifdef QUADMC_HAVE_MPI
  if (g_started) MPI_Finalize();
  g_started = false;
#endif
}

int rank() {
#ifdef QUADMC_HAVE_MPI
  if (!g_started) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
#else
  return 0;
#endif
}

int size() {
#ifdef QUADMC_HAVE_MPI
  if (!g_started) return 1;
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
#else
  return 1;
#endif
}

void barrier() {
#ifdef QUADMC_HAVE_MPI
  if (g_started) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

void broadcast(int& value) {
#ifdef QUADMC_HAVE_MPI
  if (g_started) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
#else
  (void)value;
#endif
}

std::pair<std::size_t, std::size_t> Cases::share(std::size_t n) const {
  const std::size_t r = static_cast<std::size_t>(rank()), k = static_cast<std::size_t>(size());
  return {n * r / k, n * (r + 1) / k};
}

bool Cases::gather(double* values, std::size_t n, bool stopped) {
#ifdef QUADMC_HAVE_MPI
  if (g_started) {
    const int k = size();
    std::vector<int> counts(static_cast<std::size_t>(k)), displs(static_cast<std::size_t>(k));
    for (int r = 0; r < k; ++r) {
      const std::size_t lo = n * static_cast<std::size_t>(r) / static_cast<std::size_t>(k);
      const std::size_t hi = n * static_cast<std::size_t>(r + 1) / static_cast<std::size_t>(k);
      counts[static_cast<std::size_t>(r)] = static_cast<int>(hi - lo);
      displs[static_cast<std::size_t>(r)] = static_cast<int>(lo);
    }
    MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, values, counts.data(), displs.data(),
                   MPI_DOUBLE, MPI_COMM_WORLD);
    int any = stopped ? 1 : 0, all = 0;
    MPI_Allreduce(&any, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return all != 0;
  }
#endif
  (void)values;
  (void)n;
  return stopped;
}

bool Cases::agree(bool ok) {
#ifdef QUADMC_HAVE_MPI
  if (g_started) {
    int mine = ok ? 1 : 0, all = 0;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    return all != 0;
  }
#endif
  return ok;
}

void Cases::broadcast(std::vector<double>& values) {
#ifdef QUADMC_HAVE_MPI
  if (g_started) {
    unsigned long long n = values.size();
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    values.resize(static_cast<std::size_t>(n));
    if (n > 0)
      MPI_Bcast(values.data(), static_cast<int>(n), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  }
#else
  (void)values;
#endif
}

void Agreement::broadcast() {
  mpi::broadcast(code_);
  if (code_ == 0) return;
  if (error_) std::rethrow_exception(error_);
  throw CliError{code_, ""};
}

void Agreement::release_workers() {
  if (distributed()) barrier();
  if (error_) std::rethrow_exception(error_);
}

bool Distributor::run(const StudyPlan& plan, const SampleGenerator& gen, int threads,
                      const Shard& shard, std::uint64_t block_samples,
                      const StudyResults& results, const BlockSink& sink,
                      const std::atomic<bool>* cancel) {
#ifdef QUADMC_HAVE_MPI
  const std::uint64_t N = plan.n_samples;
  const std::uint64_t first = shard.active() ? shard.begin : 0;
  const std::uint64_t last = shard.active() ? shard.end : N;
  // Several blocks per rank so the dynamic hand-out balances the load.
  const std::uint64_t B = std::clamp<std::uint64_t>(
      (last - first) / (8 * static_cast<std::uint64_t>(size())), 1, block_samples);
  Coordinator(plan, gen, threads, results, sink, cancel).run(first, last, B);
  Block rest;
  return !unfinished_block(plan, results, first, last, rest);
#else
  (void)plan, (void)gen, (void)threads, (void)shard, (void)block_samples, (void)results,
      (void)sink, (void)cancel;
  (void)put_block, (void)get_block, (void)cpu_seconds;
  return false;
#endif
}

void run_worker(const StudyPlan& plan, const SampleGenerator& gen, int threads,
                const std::atomic<bool>* cancel) {
#ifdef QUADMC_HAVE_MPI
  const std::size_t V = plan.variants.size();
  auto stopped = [cancel] { return cancel && cancel->load(std::memory_order_relaxed); };
  MPI_Send(nullptr, 0, MPI_BYTE, 0, kRequest, MPI_COMM_WORLD);
  std::vector<char> buf;
  BlockResults block;
  while (true) {
    MPI_Status st;
    MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    int count = 0;
    MPI_Get_count(&st, MPI_BYTE, &count);
    buf.resize(static_cast<std::size_t>(count));
    MPI_Recv(buf.data(), count, MPI_BYTE, 0, st.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (st.MPI_TAG == kStop) return;
    Reader r(buf);
    const auto i0 = r.pod<std::uint64_t>(), i1 = r.pod<std::uint64_t>();
    std::vector<std::vector<std::uint8_t>> todo(V);
    for (auto& t : todo) t = r.vec<std::uint8_t>();
    const double c0 = cpu_seconds();
    run_block(plan, gen, i0, i1, todo, threads, stopped, {}, block);
    // A signalled worker says so with its last result and leaves: rank 0 hands the
    // unfinished items to the other ranks.
    const std::uint8_t stopping = stopped() ? 1 : 0;
    Writer w;
    w.pod(stopping);
    put_block(w, block, cpu_seconds() - c0);
    MPI_Send(w.bytes().data(), message_size(w.bytes()), MPI_BYTE, 0, kResult,
             MPI_COMM_WORLD);
    if (stopping) return;
  }
#else
  (void)plan, (void)gen, (void)threads, (void)cancel;
#endif
}

}  // namespace quadmc::cli::mpi
