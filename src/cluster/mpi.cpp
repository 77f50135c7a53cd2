#include "solspace/cluster/mpi.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "solspace/core/error.hpp"
#include "solspace/core/interrupt.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/problem/load.hpp"
#include "solspace/problem/store.hpp"

namespace solspace::cluster {
namespace {

using Clock = std::chrono::steady_clock;

// The messages between rank 0 and a worker. Every payload is bytes (Writer,
// Reader); both ends run the same binary.
enum Tag : int {
  kModel = 1,       // 0 -> worker: model id, file, identity, threads
  kModelReply = 2,  // worker -> 0: model id, ok, threads, error
  kWork = 3,        // 0 -> worker: model id, job, chunk, designs
  kResult = 4,      // worker -> 0: job, chunk, kind, message, seconds, results
  kStop = 5,        // 0 -> worker: end
};

// How a chunk ended on a worker.
enum class Outcome : std::uint64_t { ok = 0, aborted = 1, interrupted = 2, error = 3 };

// OpenMPI's blocking calls spin; the loops here poll and sleep instead, so
// that a waiting rank leaves its core to the ranks that compute. The sleep
// starts short (a quick model's chunk comes back within microseconds) and
// doubles up to a millisecond while nothing arrives.
constexpr auto kPollSleep = std::chrono::milliseconds(1);
constexpr std::size_t kBatchesPerThread = 8;

class Backoff {
 public:
  void idle() {
    std::this_thread::sleep_for(sleep_);
    sleep_ = std::min<std::chrono::microseconds>(sleep_ * 2, kPollSleep);
  }
  void reset() { sleep_ = kShortest; }

 private:
  static constexpr std::chrono::microseconds kShortest{20};
  std::chrono::microseconds sleep_{kShortest};
};

class Writer {
 public:
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void str(const std::string& s) {
    u64(s.size());
    raw(s.data(), s.size());
  }
  void matrix(const Matrix& m) {
    u64(static_cast<std::uint64_t>(m.rows()));
    u64(static_cast<std::uint64_t>(m.cols()));
    raw(m.data(), static_cast<std::size_t>(m.size()) * sizeof(double));
  }
  void batch(const EvaluationBatch& b) {
    matrix(b.values);
    for (std::size_t i = 0; i < b.size(); ++i) {
      u64(static_cast<std::uint64_t>(b.status[i]));
      str(b.errors[i]);
    }
  }
  std::vector<char> take() { return std::move(bytes_); }

 private:
  void raw(const void* p, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = bytes_.size();
    bytes_.resize(at + n);
    std::memcpy(bytes_.data() + at, p, n);
  }
  std::vector<char> bytes_;
};

class Reader {
 public:
  explicit Reader(const std::vector<char>& bytes) : bytes_(bytes) {}
  std::uint64_t u64() {
    std::uint64_t v = 0;
    raw(&v, sizeof v);
    return v;
  }
  std::string str() {
    const std::uint64_t n = u64();
    need(n);
    std::string s(bytes_.data() + at_, n);
    at_ += n;
    return s;
  }
  Matrix matrix() {
    const std::uint64_t rows = u64(), cols = u64();
    if (cols != 0 && rows > (bytes_.size() - at_) / sizeof(double) / cols) malformed();
    Matrix m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    raw(m.data(), static_cast<std::size_t>(m.size()) * sizeof(double));
    return m;
  }
  EvaluationBatch batch() {
    EvaluationBatch b;
    b.values = matrix();
    const auto n = static_cast<std::size_t>(b.values.rows());
    b.status.resize(n);
    b.errors.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      b.status[i] = u64() == 0 ? EvalStatus::ok : EvalStatus::failed;
      b.errors[i] = str();
    }
    return b;
  }

 private:
  [[noreturn]] static void malformed() { throw RuntimeError("cluster: a malformed message between ranks"); }
  void need(std::uint64_t n) const {
    if (n > bytes_.size() - at_) malformed();
  }
  void raw(void* p, std::size_t n) {
    need(n);
    if (n) std::memcpy(p, bytes_.data() + at_, n);
    at_ += n;
  }
  const std::vector<char>& bytes_;
  std::size_t at_ = 0;
};

struct Message {
  int source = 0;
  int tag = 0;
  std::vector<char> bytes;
};

// A message that has arrived from `source` (any rank by default), or nullopt.
std::optional<Message> poll(int source = MPI_ANY_SOURCE) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return std::nullopt;
  int count = 0;
  MPI_Get_count(&st, MPI_BYTE, &count);
  Message m{st.MPI_SOURCE, st.MPI_TAG, std::vector<char>(static_cast<std::size_t>(count))};
  MPI_Recv(m.bytes.data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return m;
}

// Sends that have not completed yet, with their buffers.
class Outbox {
 public:
  void send(int dest, Tag tag, Writer& w) {
    auto& p = pending_.emplace_back();
    p.bytes = w.take();
    if (p.bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw RuntimeError("cluster: a message of more than 2 GB; use smaller batches");
    MPI_Isend(p.bytes.data(), static_cast<int>(p.bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD, &p.request);
  }
  // Forgets the sends that have completed.
  void progress() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? pending_.erase(it) : std::next(it);
    }
  }
  // True when every send completed before `deadline`.
  bool flush(Clock::time_point deadline) {
    for (progress(); !pending_.empty() && Clock::now() < deadline; progress()) std::this_thread::sleep_for(kPollSleep);
    return pending_.empty();
  }

 private:
  struct Pending {
    std::vector<char> bytes;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  std::list<Pending> pending_;  // a list: the buffers must not move
};

struct Result {
  std::uint64_t job = 0, chunk = 0;
  Outcome outcome = Outcome::ok;
  std::string message;
  double seconds = 0.0;
  EvaluationBatch batch;
};

Result read_result(const Message& m) {
  Reader r(m.bytes);
  Result res;
  res.job = r.u64();
  res.chunk = r.u64();
  res.outcome = static_cast<Outcome>(r.u64());
  res.message = r.str();
  const std::uint64_t ms = r.u64();
  res.seconds = static_cast<double>(ms) * 1e-6;
  if (res.outcome == Outcome::ok) res.batch = r.batch();
  return res;
}

}  // namespace

bool started_by_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (const char* s = std::getenv(v); s != nullptr && *s != '\0') return true;
  return false;
}

// Rank 0's view of the other ranks.
class MpiSession::Workers final : public EvaluationCluster {
 public:
  explicit Workers(int size) : workers_(static_cast<std::size_t>(size - 1)) {}
  std::size_t workers() const override { return workers_.size(); }

  EvaluationBatch compute(const ClusterJob& job, const Matrix& designs, const ChunkDone& chunk_done,
                          const std::function<void(std::size_t)>& progress) override {
    std::lock_guard lock(mutex_);  // MPI_THREAD_SERIALIZED: one thread at a time
    const auto n = static_cast<std::size_t>(designs.rows());
    EvaluationBatch out;
    out.resize(n, job.outputs);
    if (n == 0) return out;
    const Loaded& model = load(job);
    // Chunks: about 16 per worker, so that the load balances to the end,
    // and at most 8 model batches per thread of a worker: large enough that
    // a round trip (a millisecond or so) costs little against a model that
    // takes one design per call (an mbs model: ~10 ms a design).
    const std::size_t w = workers_.size();
    const std::size_t most = kBatchesPerThread * std::max<std::size_t>(1, job.batch_size) * model.threads;
    const std::size_t chunk = std::max<std::size_t>(1, std::min(most, (n + 16 * w - 1) / (16 * w)));
    const std::size_t chunks = (n + chunk - 1) / chunk;
    const std::uint64_t id = ++jobs_;

    std::size_t next = 0, outstanding = 0, done = 0;
    std::optional<std::pair<std::uint64_t, std::string>> aborted, failed;  // the lowest-numbered chunk's
    int interrupted = 0;
    auto last_progress = Clock::now();
    Backoff backoff;
    for (;;) {
      throw_if_interrupted();  // the running chunks' results are discarded when they arrive
      const bool stopping = aborted || failed || interrupted != 0;
      bool busy = false;
      for (std::size_t k = 0; k < w && next < chunks && !stopping; ++k) {
        if (workers_[k].job != 0) continue;
        const std::size_t first = next * chunk, count = std::min(chunk, n - first);
        Writer msg;
        msg.u64(model.id);
        msg.u64(id);
        msg.u64(next);
        msg.matrix(designs.middleRows(static_cast<Eigen::Index>(first), static_cast<Eigen::Index>(count)));
        outbox_.send(static_cast<int>(k + 1), kWork, msg);
        workers_[k].job = id;
        ++next, ++outstanding, busy = true;
      }
      outbox_.progress();
      if (auto m = poll()) {
        busy = true;
        if (m->tag != kResult) continue;  // a late reply to an abandoned model message
        Result r = read_result(*m);
        workers_[static_cast<std::size_t>(m->source - 1)].job = 0;
        if (r.job != id) continue;  // from an abandoned call
        --outstanding;
        auto lowest = [&r](auto& slot, std::string message) {
          if (!slot || r.chunk < slot->first) slot.emplace(r.chunk, std::move(message));
        };
        switch (r.outcome) {
          case Outcome::ok: {
            const std::size_t first = r.chunk * chunk, count = std::min(chunk, n - first);
            if (r.batch.size() != count || static_cast<std::size_t>(r.batch.values.cols()) != job.outputs)
              throw RuntimeError(fmt::format("cluster: rank {} returned {} results for {} designs", m->source,
                                             r.batch.size(), count));
            out.assign_rows(first, r.batch);
            chunk_done(out, first, count, r.seconds);
            done += count;
            break;
          }
          case Outcome::aborted: lowest(aborted, r.message); break;
          case Outcome::interrupted: interrupted = std::atoi(r.message.c_str()); break;
          case Outcome::error: lowest(failed, fmt::format("rank {}: {}", m->source, r.message)); break;
        }
      }
      if (outstanding == 0 && (next == chunks || aborted || failed || interrupted != 0)) break;
      if (progress && Clock::now() - last_progress >= job.progress_interval) {
        progress(done);
        last_progress = Clock::now();
      }
      if (busy) backoff.reset();
      else backoff.idle();
    }
    if (interrupted != 0) throw Interrupted(interrupted);
    if (aborted) throw EvaluationAborted(aborted->second);
    if (failed) throw RuntimeError(failed->second);
    if (progress) progress(done);
    return out;
  }

  // Waits (a while) for the results still running, then stops every worker.
  // Returns false when some worker did not answer (MPI_Abort is then the way out).
  bool stop() {
    std::lock_guard lock(mutex_);
    const auto deadline = Clock::now() + std::chrono::seconds(10);
    auto running = [this] {
      return std::any_of(workers_.begin(), workers_.end(), [](const Worker& w) { return w.job != 0; });
    };
    while (running() && Clock::now() < deadline) {
      outbox_.progress();
      if (auto m = poll()) {
        if (m->tag == kResult) workers_[static_cast<std::size_t>(m->source - 1)].job = 0;
      } else {
        std::this_thread::sleep_for(kPollSleep);
      }
    }
    if (running()) return false;
    for (std::size_t k = 0; k < workers_.size(); ++k) {
      Writer none;
      outbox_.send(static_cast<int>(k + 1), kStop, none);
    }
    return outbox_.flush(Clock::now() + std::chrono::seconds(10));
  }

 private:
  struct Worker {
    std::uint64_t job = 0;  // the call whose chunk it computes; 0: free
  };
  struct Loaded {
    std::uint64_t id = 0;
    std::size_t threads = 1;  // the fewest threads of any worker
  };

  // Every worker rebuilds the model once (per thread count); a worker that
  // cannot, or rebuilds another model, is an error naming it.
  const Loaded& load(const ClusterJob& job) {
    const auto key = std::make_tuple(job.source.file.string(), job.source.identity, job.threads);
    if (const auto it = models_.find(key); it != models_.end()) return it->second;
    Loaded loaded{++model_ids_, std::numeric_limits<std::size_t>::max()};
    for (std::size_t k = 0; k < workers_.size(); ++k) {
      Writer msg;
      msg.u64(loaded.id);
      msg.str(job.source.file.string());
      msg.str(job.source.identity);
      msg.u64(job.threads);
      outbox_.send(static_cast<int>(k + 1), kModel, msg);
    }
    std::size_t replies = 0;
    std::optional<std::pair<int, std::string>> error;  // the lowest rank's
    Backoff backoff;
    while (replies < workers_.size()) {
      throw_if_interrupted();
      outbox_.progress();
      auto m = poll();
      if (!m) {
        backoff.idle();
        continue;
      }
      if (m->tag == kResult) {  // a stale result of an abandoned call
        workers_[static_cast<std::size_t>(m->source - 1)].job = 0;
        continue;
      }
      if (m->tag != kModelReply) continue;
      Reader r(m->bytes);
      if (r.u64() != loaded.id) continue;
      ++replies;
      const bool ok = r.u64() != 0;
      const auto threads = static_cast<std::size_t>(r.u64());
      const std::string why = r.str();
      if (ok) loaded.threads = std::min(loaded.threads, std::max<std::size_t>(1, threads));
      else if (!error || m->source < error->first) error.emplace(m->source, why);
    }
    if (error)
      throw RuntimeError(fmt::format("rank {} cannot evaluate the model of {}: {} (docs/cluster.md: every rank needs the "
                                     "binary, the problem folder at the same path and the simulator)",
                                     error->first, job.source.file.string(), error->second));
    return models_.emplace(key, loaded).first->second;
  }

  std::mutex mutex_;
  std::vector<Worker> workers_;  // rank k + 1
  Outbox outbox_;
  std::uint64_t jobs_ = 0, model_ids_ = 0;
  std::map<std::tuple<std::string, std::string, unsigned>, Loaded> models_;
};

MpiSession::MpiSession(int& argc, char**& argv) {
  if (!started_by_launcher()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  initialized_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (rank_ == 0 && size_ > 1) workers_ = std::make_shared<Workers>(size_);
}

MpiSession::~MpiSession() {
  if (!initialized_) return;
  if (workers_ && !workers_->stop()) {
    std::fprintf(stderr, "solspace: a rank did not answer; ending every rank (MPI_Abort)\n");
    MPI_Abort(MPI_COMM_WORLD, interrupt_signal() ? 128 + interrupt_signal() : 1);
  }
  MPI_Finalize();
}

std::shared_ptr<EvaluationCluster> MpiSession::cluster() const { return workers_; }

int MpiSession::serve() {
  install_interrupt_handlers();
  struct Served {
    LoadedProblem problem;
    std::unique_ptr<Evaluator> evaluator;
  };
  std::map<std::uint64_t, Served> models;
  Outbox outbox;
  Backoff backoff;
  for (;;) {
    outbox.progress();
    auto m = poll(0);
    if (!m) {
      backoff.idle();
      continue;
    }
    backoff.reset();
    Reader in(m->bytes);
    Writer reply;
    if (m->tag == kStop) {
      outbox.flush(Clock::now() + std::chrono::seconds(10));
      return 0;
    }
    if (m->tag == kModel) {
      const std::uint64_t id = in.u64();
      const std::string file = in.str(), identity = in.str();
      const auto threads = static_cast<unsigned>(in.u64());
      reply.u64(id);
      try {
        Served s{load_problem(file), nullptr};
        if (const std::string mine = model_identity(s.problem.problem); mine != identity)
          throw RuntimeError(fmt::format("{} gives another model here (identity {}, rank 0's {}): is the problem folder "
                                         "the same on every node?",
                                         file, mine, identity));
        EvaluatorOptions eo;
        eo.threads = threads;
        s.evaluator = std::make_unique<Evaluator>(s.problem.model, eo);
        reply.u64(1);
        reply.u64(s.evaluator->threads());
        reply.str("");
        models.insert_or_assign(id, std::move(s));
      } catch (const std::exception& e) {
        reply.u64(0);
        reply.u64(0);
        reply.str(e.what());
      }
      outbox.send(0, kModelReply, reply);
    } else if (m->tag == kWork) {
      const std::uint64_t id = in.u64();
      reply.u64(in.u64());  // the job
      reply.u64(in.u64());  // the chunk
      const Matrix designs = in.matrix();
      const auto t0 = Clock::now();
      Outcome outcome = Outcome::ok;
      std::string message;
      EvaluationBatch results;
      try {
        const auto it = models.find(id);
        if (it == models.end()) throw RuntimeError("no such model (its loading failed)");
        results = it->second.evaluator->evaluate(designs);
      } catch (const EvaluationAborted& e) {
        outcome = Outcome::aborted, message = e.what();
      } catch (const Interrupted& e) {
        outcome = Outcome::interrupted, message = std::to_string(e.signal());
      } catch (const std::exception& e) {
        outcome = Outcome::error, message = e.what();
      }
      reply.u64(static_cast<std::uint64_t>(outcome));
      reply.str(message);
      reply.u64(static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0).count()));
      if (outcome == Outcome::ok) reply.batch(results);
      outbox.send(0, kResult, reply);
    }
  }
}

}  // namespace solspace::cluster
