#pragma once
// EvaluationCluster: evaluation on other processes (the MPI ranks of module
// `cluster`, docs/cluster.md), behind the Evaluator. Nothing here knows MPI.
// The Evaluator keeps the store and hands the cluster only what the store
// lacks; the cluster hands the designs out in chunks, the next chunk to
// whichever worker is free, and each worker rebuilds the model from its
// source. Per-design results do not depend on the chunks, so results are the
// same on any number of processes.
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

#include "solspace/core/evaluation.hpp"
#include "solspace/core/matrix.hpp"

namespace solspace {

// What another process needs to rebuild a model: the problem (or component)
// file it was loaded from, as an absolute path, and the model's identity
// (problem/store.hpp), which the rebuilt model must have too.
struct ModelSource {
  std::filesystem::path file;
  std::string identity;
  bool empty() const { return file.empty(); }
};

// `chunk_done(results, first, count, seconds)`: rows [first, first + count)
// of `results` are final; `seconds` is the time the chunk took.
using ChunkDone = std::function<void(const EvaluationBatch& results, std::size_t first, std::size_t count, double seconds)>;

struct ClusterJob {
  ModelSource source;
  unsigned threads = 0;         // per worker; 0: all of its hardware threads
  std::size_t batch_size = 1;   // designs per model call (bounds a chunk: a few batches per thread of a worker)
  std::size_t outputs = 0;      // QoIs per design
  std::chrono::milliseconds progress_interval{500};
};

class EvaluationCluster {
 public:
  virtual ~EvaluationCluster() = default;
  // The processes that evaluate (0: none, the Evaluator uses its own threads).
  virtual std::size_t workers() const = 0;
  // Evaluates every row of `designs` on the workers; `chunk_done` and
  // `progress(designs done)` (about every progress_interval) are called on
  // the calling thread. Throws EvaluationAborted (the lowest-numbered
  // aborted chunk's, after every chunk handed out has come back),
  // Interrupted (at once), and RuntimeError when a worker cannot rebuild the
  // model (naming the worker and the file).
  virtual EvaluationBatch compute(const ClusterJob& job, const Matrix& designs, const ChunkDone& chunk_done,
                                  const std::function<void(std::size_t done)>& progress) = 0;
};

}  // namespace solspace
