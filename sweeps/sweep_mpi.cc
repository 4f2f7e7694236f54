#include "sweeps/sweep_mpi.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <exception>
#include <list>
#include <mutex>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "core/hash.h"
#include "core/io.h"
#include "core/progress.h"
#include "experiments/results_io.h"

#if CIPG_WITH_MPI
// The C API only: Open MPI's and MPICH's deprecated C++ bindings are not linked.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace cipg {
namespace fs = std::filesystem;

bool started_by_mpi_launcher() {
  // Open MPI (mpirun, and srun --mpi=pmix), MPICH / Intel MPI Hydra, srun --mpi=pmi2, MVAPICH
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MV2_COMM_WORLD_RANK"})
    if (std::getenv(name)) return true;
  return false;
}

#if !CIPG_WITH_MPI

bool sweep_mpi_built() { return false; }

MpiSweepReport run_sweep_mpi(const fs::path&, const fs::path&, const SweepOptions&) {
  throw InputError(
      "sweep: this cipg was built without MPI (CMake option CIPG_WITH_MPI=OFF, or libopenmpi-dev was missing at "
      "configure time); run the sweep locally, or in slices with --shard i/N and `cipg sweep merge`");
}

#else

bool sweep_mpi_built() { return true; }

namespace {

enum Tag : int {
  kReady = 11,  // worker -> 0: "n", it has n idle threads
  kWork,        // 0 -> worker: units "cell run\n..."; empty = no more work
  kResult,      // worker -> 0: "cell run\n" + JSON run record
  kFailed,      // worker -> 0: an error message; the sweep stops
  kDone,        // worker -> 0: it finished (or abandoned) all its units and stops
  kStop,        // 0 -> worker: abandon the runs in flight and stop
};

/// An MPI call returned an error (with MPI_ERRORS_RETURN): the job cannot continue.
class MpiFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(rc, text, &len);
  throw MpiFailure(std::string(what) + " failed: " + std::string(text, static_cast<size_t>(std::max(0, len))));
}

// Sleeps a little longer each time nothing happened (20 us doubling to 2 ms); reset on activity.
class Backoff {
 public:
  void reset() { us_ = 20; }
  void wait() {
    std::this_thread::sleep_for(std::chrono::microseconds(us_));
    us_ = std::min(us_ * 2, 2000);
  }

 private:
  int us_ = 20;
};

// Non-blocking point-to-point messages (MPI_CHAR payloads) whose send buffers it owns.
class Channel {
 public:
  explicit Channel(MPI_Comm comm) : comm_(comm) {}

  void send(int dest, int tag, std::string payload) {
    pending_.push_back({MPI_REQUEST_NULL, std::move(payload)});
    Pending& p = pending_.back();
    check(MPI_Isend(p.data.data(), static_cast<int>(p.data.size()), MPI_CHAR, dest, tag, comm_, &p.request),
          "MPI_Isend");
  }

  bool receive(int& source, int& tag, std::string& payload) {
    int flag = 0;
    MPI_Status status;
    check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, comm_, &flag, &status), "MPI_Iprobe");
    if (!flag) return false;
    int count = 0;
    check(MPI_Get_count(&status, MPI_CHAR, &count), "MPI_Get_count");
    payload.assign(static_cast<size_t>(count), '\0');
    check(MPI_Recv(payload.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, comm_, MPI_STATUS_IGNORE),
          "MPI_Recv");
    source = status.MPI_SOURCE;
    tag = status.MPI_TAG;
    return true;
  }

  void progress() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      check(MPI_Test(&it->request, &done, MPI_STATUS_IGNORE), "MPI_Test");
      it = done ? pending_.erase(it) : std::next(it);
    }
  }

  bool drained() const { return pending_.empty(); }

 private:
  struct Pending {
    MPI_Request request;
    std::string data;
  };
  MPI_Comm comm_;
  std::list<Pending> pending_;  // stable addresses while MPI owns the buffers
};

void wait_lazily(MPI_Request& request) {
  Backoff backoff;
  int done = 0;
  while (true) {
    check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    if (done) return;
    backoff.wait();
  }
}

long long broadcast_number(MPI_Comm comm, long long value) {
  MPI_Request request;
  check(MPI_Ibcast(&value, 1, MPI_LONG_LONG, 0, comm, &request), "MPI_Ibcast");
  wait_lazily(request);
  return value;
}

void broadcast_text(MPI_Comm comm, std::string& text) {
  const long long n = broadcast_number(comm, static_cast<long long>(text.size()));
  text.resize(static_cast<size_t>(n));
  if (n == 0) return;
  MPI_Request request;
  check(MPI_Ibcast(text.data(), static_cast<int>(n), MPI_CHAR, 0, comm, &request), "MPI_Ibcast");
  wait_lazily(request);
}

int max_over_ranks(MPI_Comm comm, int value) {
  int result = 0;
  MPI_Request request;
  check(MPI_Iallreduce(&value, &result, 1, MPI_INT, MPI_MAX, comm, &request), "MPI_Iallreduce");
  wait_lazily(request);
  return result;
}

// Meets every rank in a barrier without spinning, discarding late messages (e.g. a kStop that
// crossed this rank's kDone).
void barrier_lazily(MPI_Comm comm, Channel& channel) {
  MPI_Request request;
  check(MPI_Ibarrier(comm, &request), "MPI_Ibarrier");
  Backoff backoff;
  int done = 0;
  while (true) {
    int source = 0, tag = 0;
    std::string payload;
    while (channel.receive(source, tag, payload)) {
    }
    channel.progress();
    if (!done) check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    if (done && channel.drained()) return;
    backoff.wait();
  }
}

// MPI_Init_thread / MPI_Finalize, errors returned on the sweep's communicator.
class MpiSession {
 public:
  MpiSession() {
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    if (provided < MPI_THREAD_FUNNELED) {
      MPI_Finalize();
      throw MpiFailure("the MPI library does not support MPI_THREAD_FUNNELED");
    }
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    check(MPI_Comm_dup(MPI_COMM_WORLD, &comm), "MPI_Comm_dup");
    check(MPI_Comm_set_errhandler(comm, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  ~MpiSession() {
    if (comm != MPI_COMM_NULL) MPI_Comm_free(&comm);
    MPI_Finalize();
  }
  MPI_Comm comm = MPI_COMM_NULL;
};

// Ranks sharing this rank's node.
int ranks_on_node(MPI_Comm comm) {
  MPI_Comm local;
  check(MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local), "MPI_Comm_split_type");
  int n = 1;
  check(MPI_Comm_size(local, &n), "MPI_Comm_size");
  MPI_Comm_free(&local);
  return n;
}

struct Unit {
  int cell = 0;
  int run = 0;
};

std::string encode_units(const std::vector<Unit>& units) {
  std::string out;
  for (const Unit& u : units) out += std::to_string(u.cell) + ' ' + std::to_string(u.run) + '\n';
  return out;
}

std::vector<Unit> decode_units(const std::string& text, const SweepPlan& plan) {
  std::vector<Unit> units;
  std::istringstream in(text);
  Unit u;
  while (in >> u.cell >> u.run) {
    if (u.cell < 0 || static_cast<size_t>(u.cell) >= plan.cells.size() || u.run < 0 ||
        u.run >= plan.cells[static_cast<size_t>(u.cell)].spec.runs)
      throw std::logic_error("sweep: a work unit outside the plan (" + std::to_string(u.cell) + ", " +
                             std::to_string(u.run) + ")");
    units.push_back(u);
  }
  return units;
}

// Hash of every cell's folder and resolved configuration: equal on all ranks or the run stops.
long long plan_fingerprint(const SweepPlan& plan) {
  uint64_t h = fnv1a("");
  for (const auto& cell : plan.cells) {
    h = fnv1a(cell.folder, h);
    h = fnv1a(experiment_config_toml(cell.spec), h);
  }
  return static_cast<long long>(h >> 1);
}

// A finished (or abandoned: no result, no error) unit of a LocalPool.
struct Finished {
  Unit unit;
  std::optional<RunResult> result;
  std::string error;
};

// Worker threads computing units pushed by the main thread; the main thread collects what they
// finished with take(). Units left when an interrupt is requested are abandoned unstarted.
class LocalPool {
 public:
  LocalPool(const SweepPlan& plan, int threads) : plan_(plan), threads_(threads) {
    for (int t = 0; t < threads; ++t) pool_.emplace_back([this] { loop(); });
  }
  LocalPool(const LocalPool&) = delete;
  LocalPool& operator=(const LocalPool&) = delete;
  ~LocalPool() {
    {
      std::lock_guard<std::mutex> g(lock_);
      closing_ = true;
    }
    wake_.notify_all();
    for (auto& t : pool_) t.join();
  }

  int free_slots() {
    std::lock_guard<std::mutex> g(lock_);
    return threads_ - running_ - static_cast<int>(queue_.size());
  }
  // Nothing queued, running, or finished and not yet taken. (Without the last: a unit that ended
  // between the caller's take() and this call left the pool "idle" with its result unread, and the
  // coordinator stopped without it: an Open MPI singleton, whose rank 0 has no other rank to wait
  // for, then reported the sweep incomplete as "interrupted by " no signal, exit 130; issue 29.)
  bool idle() {
    std::lock_guard<std::mutex> g(lock_);
    return running_ == 0 && queue_.empty() && done_.empty();
  }
  void push(const Unit& u) {
    {
      std::lock_guard<std::mutex> g(lock_);
      queue_.push_back(u);
    }
    wake_.notify_one();
  }
  std::vector<Finished> take() {
    std::lock_guard<std::mutex> g(lock_);
    return std::exchange(done_, {});
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lk(lock_);
    while (true) {
      wake_.wait(lk, [this] { return closing_ || !queue_.empty(); });
      if (queue_.empty()) return;
      const Unit u = queue_.front();
      queue_.pop_front();
      if (interrupt_requested()) {
        done_.push_back({u, std::nullopt, ""});
        continue;
      }
      ++running_;
      lk.unlock();
      Finished f{u, std::nullopt, ""};
      try {
        bool complete = false;
        RunResult r = run_experiment(plan_.cells[static_cast<size_t>(u.cell)].spec, u.run,
                                     [] { return !interrupt_requested(); }, &complete);
        if (complete) f.result = std::move(r);
      } catch (const std::exception& e) {
        f.error = plan_.cells[static_cast<size_t>(u.cell)].folder + " run " + std::to_string(u.run) + ": " + e.what();
      }
      lk.lock();
      --running_;
      done_.push_back(std::move(f));
    }
  }

  const SweepPlan& plan_;
  const int threads_;
  std::mutex lock_;
  std::condition_variable wake_;
  std::deque<Unit> queue_;
  std::vector<Finished> done_;
  int running_ = 0;
  bool closing_ = false;
  std::vector<std::thread> pool_;
};

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

// Rank 0: hands out units on request, computes on its own threads, writes every result.
struct Coordinator {
  int ranks;
  int threads;
  const SweepPlan& plan;
  const std::vector<ExperimentJob>& jobs;
  JobsProgress& progress;
  const SweepOptions& options;
  Channel& channel;
  bool interrupted = false;
  std::exception_ptr failure;
  std::vector<size_t> per_rank;  // runs computed by each rank

  void fail(std::exception_ptr e) {
    if (!failure) failure = e;
  }

  void run() {
    std::vector<size_t> order(progress.tasks.size());
    std::iota(order.begin(), order.end(), 0);
    std::vector<double> cost(order.size());
    for (size_t i = 0; i < order.size(); ++i) cost[i] = estimated_cost(*progress.tasks[i].spec);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return cost[a] > cost[b]; });
    std::deque<Unit> queue;
    for (size_t i : order) queue.push_back({static_cast<int>(progress.task_job[i]), progress.tasks[i].run});
    const size_t total = queue.size();
    size_t delivered = 0;

    std::vector<std::set<std::pair<int, int>>> assigned(static_cast<size_t>(ranks));
    std::vector<char> active(static_cast<size_t>(ranks), 1);
    active[0] = 0;
    int active_count = ranks - 1;
    LocalPool pool(plan, threads);
    bool stopping = false, stop_sent = false;
    Backoff backoff;
    const auto start = std::chrono::steady_clock::now();
    auto last_line = start;
    const bool tty = options.runner.progress && isatty(STDERR_FILENO);
    const double line_interval = progress_options(true).interval_seconds;  // off a terminal (core/progress.h)

    per_rank.assign(static_cast<size_t>(ranks), 0);
    auto deliver = [&](const Unit& u, RunResult&& r, int from) {
      try {
        store_finished_run(jobs, static_cast<size_t>(u.cell), std::move(r), progress);
        ++delivered;
        ++per_rank[static_cast<size_t>(from)];
      } catch (...) {
        fail(std::current_exception());
        stopping = true;
      }
      const auto now = std::chrono::steady_clock::now();
      const double elapsed = std::chrono::duration<double>(now - start).count();
      if (tty) {
        std::fprintf(stderr, "\r\033[Ksweep: runs %zu/%zu on %d ranks  elapsed %s", delivered, total, ranks,
                     clock_text(elapsed).c_str());
      } else if (options.runner.progress && std::chrono::duration<double>(now - last_line).count() >= line_interval) {
        std::fprintf(stderr, "cipg sweep: %zu/%zu runs done on %d ranks, elapsed %s\n", delivered, total, ranks,
                     clock_text(elapsed).c_str());
        last_line = now;
      }
    };

    while (true) {
      bool activity = false;
      int source = 0, tag = 0;
      std::string payload;
      while (channel.receive(source, tag, payload)) {
        activity = true;
        const size_t src = static_cast<size_t>(source);
        if (tag == kReady) {
          const int want = std::max(1, std::atoi(payload.c_str()));
          std::vector<Unit> give;
          while (!stopping && !queue.empty() && static_cast<int>(give.size()) < want) {
            give.push_back(queue.front());
            queue.pop_front();
          }
          for (const Unit& u : give) assigned[src].insert({u.cell, u.run});
          channel.send(source, kWork, encode_units(give));
        } else if (tag == kResult) {
          try {
            const size_t nl = payload.find('\n');
            const std::vector<Unit> header = decode_units(payload.substr(0, nl), plan);
            if (nl == std::string::npos || header.size() != 1)
              throw std::logic_error("malformed result from rank " + std::to_string(source));
            const Unit u = header[0];
            assigned[src].erase({u.cell, u.run});
            const SweepCell& cell = plan.cells[static_cast<size_t>(u.cell)];
            RunResult r = parse_run_record(payload.substr(nl + 1), cell.spec,
                                           "the record of " + cell.folder + " run " + std::to_string(u.run) +
                                               " from rank " + std::to_string(source));
            if (r.run != u.run) throw std::logic_error("rank " + std::to_string(source) + " returned the wrong run");
            deliver(u, std::move(r), source);
          } catch (...) {
            fail(std::current_exception());
            stopping = true;
          }
        } else if (tag == kFailed) {
          fail(std::make_exception_ptr(std::runtime_error("rank " + std::to_string(source) + ": " + payload)));
          stopping = true;
        } else if (tag == kDone) {
          if (active[src]) {
            active[src] = 0;
            --active_count;
          }
          // a rank that stopped on its own signal returns what it did not finish
          for (const auto& [c, r] : assigned[src]) queue.push_front({c, r});
          assigned[src].clear();
        } else {
          fail(std::make_exception_ptr(std::logic_error("unexpected MPI message tag " + std::to_string(tag))));
          stopping = true;
        }
      }
      for (Finished& f : pool.take()) {
        activity = true;
        if (!f.error.empty()) {
          fail(std::make_exception_ptr(std::runtime_error("rank 0: " + f.error)));
          stopping = true;
        } else if (f.result) {
          deliver(f.unit, std::move(*f.result), 0);
        }
      }
      if (interrupt_requested() && !stopping) {
        stopping = true;
        interrupted = true;
      }
      if (stopping && !stop_sent) {
        request_interrupt();  // this rank's threads abandon their runs
        for (int k = 1; k < ranks; ++k)
          if (active[static_cast<size_t>(k)]) channel.send(k, kStop, "");
        stop_sent = true;
      }
      if (!stopping)
        while (!queue.empty() && pool.free_slots() > 0) {
          pool.push(queue.front());
          queue.pop_front();
        }
      channel.progress();
      if (active_count == 0 && pool.idle() && (queue.empty() || stopping) && channel.drained()) break;
      if (activity)
        backoff.reset();
      else
        backoff.wait();
    }
    if (tty) std::fprintf(stderr, "\n");
  }
};

// Ranks 1..N-1: ask for units while threads are idle, compute them, send the records back.
bool work(int threads, const SweepPlan& plan, Channel& channel) {
  LocalPool pool(plan, threads);
  bool awaiting = false, no_more = false, stop = false, interrupted = false;
  Backoff backoff;
  while (true) {
    bool activity = false;
    int source = 0, tag = 0;
    std::string payload;
    while (channel.receive(source, tag, payload)) {
      activity = true;
      if (tag == kWork) {
        awaiting = false;
        const std::vector<Unit> units = decode_units(payload, plan);
        if (units.empty()) no_more = true;
        if (!stop)
          for (const Unit& u : units) pool.push(u);
      } else if (tag == kStop) {
        stop = true;
        request_interrupt();
      }
    }
    for (Finished& f : pool.take()) {
      activity = true;
      if (!f.error.empty()) {
        channel.send(0, kFailed, f.error);
        stop = true;
        request_interrupt();
      } else if (f.result) {
        channel.send(0, kResult,
                     encode_units({f.unit}) +
                         run_record_json(plan.cells[static_cast<size_t>(f.unit.cell)].spec, *f.result));
      }
    }
    if (interrupt_requested() && !stop) {
      stop = true;
      interrupted = true;
    }
    if (!stop && !no_more && !awaiting && pool.free_slots() > 0) {
      channel.send(0, kReady, std::to_string(pool.free_slots()));
      awaiting = true;
    }
    channel.progress();
    if ((stop || no_more) && pool.idle()) {
      channel.send(0, kDone, "");
      return interrupted;
    }
    if (activity)
      backoff.reset();
    else
      backoff.wait();
  }
}

}  // namespace

MpiSweepReport run_sweep_mpi(const fs::path& spec_file, const fs::path& out, const SweepOptions& options) {
  MpiSession session;
  const MPI_Comm comm = session.comm;
  MpiSweepReport report;
  SweepPlan plan;
  std::vector<ExperimentJob> jobs;
  JobsProgress progress;
  std::optional<SweepFolderLock> lock;
  bool prepared = false;
  try {
    install_interrupt_handlers();  // again, after MPI_Init, in case the library installed its own
    check(MPI_Comm_rank(comm, &report.rank), "MPI_Comm_rank");
    check(MPI_Comm_size(comm, &report.ranks), "MPI_Comm_size");
    const int local_ranks = ranks_on_node(comm);
    const int requested = options.runner.threads;
    report.threads = requested > 0    ? requested
                     : requested == 0 ? resolve_threads(0)
                                      : std::max(1, resolve_threads(0) / std::max(1, local_ranks));
    const bool root = report.rank == 0;

    // rank 0 reads the file and prepares the folder; everyone learns whether that worked
    std::exception_ptr error;
    bool interrupted_planning = false;  // SIGINT/SIGTERM while the cells were resolved
    std::string text, origin = spec_file.string();
    if (root) {
      try {
        text = read_input_file(spec_file, "sweep file");
        plan = parse_sweep(text, origin);
        lock.emplace(prepare_sweep_folder(plan, out, options.resume, options.shard));
        jobs = sweep_jobs(plan, out);
        RunOwnership owned;
        if (options.shard.enabled)
          owned = [&](size_t cell, int run) { return options.shard.owns(plan, cell, run); };
        progress = prepare_jobs(jobs, options.resume, owned);
        prepared = true;
      } catch (const Interrupted&) {
        error = std::current_exception();
        interrupted_planning = true;
      } catch (...) {
        error = std::current_exception();
      }
    }
    // 1: prepared; 0: failed; 2: interrupted while planning (every rank then exits 130)
    const long long prepared_code = broadcast_number(comm, error ? (interrupted_planning ? 2 : 0) : 1);
    if (prepared_code != 1) {
      if (root) std::rethrow_exception(error);
      (prepared_code == 2 ? report.interrupted : report.failed) = true;
      return report;
    }
    broadcast_text(comm, text);
    broadcast_text(comm, origin);
    if (!root) {
      try {
        plan = parse_sweep(text, origin);
      } catch (const Interrupted&) {
        interrupted_planning = true;
      } catch (...) {
        error = std::current_exception();
      }
    }
    const long long fingerprint = broadcast_number(comm, root ? plan_fingerprint(plan) : 0);
    // 2: some rank was interrupted while planning (not a mismatch); 1: the cells differ
    const int mismatch = interrupted_planning ? 2 : !root && (error || plan_fingerprint(plan) != fingerprint) ? 1 : 0;
    Channel channel(comm);
    const int worst = max_over_ranks(comm, mismatch);
    if (worst == 2) {  // no rank computes; rank 0 has prepared the folder: its STATUS says what is missing
      report.interrupted = true;
      if (root) report.outcome = finish_sweep(plan, out, jobs, progress, options);
      return report;
    }
    if (worst != 0) {
      if (root)
        throw std::runtime_error(
            "sweep: the ranks resolved the sweep file into different cells (different cipg builds or math "
            "libraries on the nodes?); run the same build everywhere");
      report.failed = true;
      return report;
    }

    if (root) {
      Coordinator coordinator{report.ranks, report.threads, plan, jobs, progress, options, channel, false, nullptr, {}};
      coordinator.run();
      report.runs_per_rank = coordinator.per_rank;
      report.interrupted = coordinator.interrupted;
      if (!coordinator.failure) report.outcome = finish_sweep(plan, out, jobs, progress, options);
      barrier_lazily(comm, channel);
      // a full disk while storing a run: the cells and the sweep say "incomplete" with the reason
      if (coordinator.failure) fail_sweep(plan, out, jobs, progress, coordinator.failure);
    } else {
      report.interrupted = work(report.threads, plan, channel);
      barrier_lazily(comm, channel);
    }
    return report;
  } catch (const MpiFailure& e) {
    // communication is broken (typically a rank died): records on disk stay valid; say what is
    // missing in STATUS and stop the job
    if (report.rank == 0 && prepared) {
      try {
        finish_sweep(plan, out, jobs, progress, options);
      } catch (...) {
      }
    }
    std::fprintf(stderr,
                 "cipg: error: rank %d: %s; aborting the MPI job (finished runs are kept: rerun the same command "
                 "with --resume)\n",
                 report.rank, e.what());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
    std::_Exit(1);
  }
}

#endif

}  // namespace cipg
