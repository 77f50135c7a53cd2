#pragma once
// Evaluator: owns the parallelism of model evaluation. Algorithms hand it a
// batch of designs and get the results back in the same order; they never
// start threads themselves. Results do not depend on the thread count,
// because each design is evaluated independently and written to its own row.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "solspace/core/evaluation.hpp"
#include "solspace/core/matrix.hpp"
#include "solspace/models/cluster.hpp"
#include "solspace/models/model.hpp"
#include "solspace/store/store.hpp"

namespace solspace {

struct EvaluationProgress {
  std::size_t done = 0;
  std::size_t total = 0;
  double elapsed_s = 0.0;
  // Estimated seconds left, from the rate so far (0 until a first chunk ends).
  double remaining_s() const { return done == 0 ? 0.0 : elapsed_s * static_cast<double>(total - done) / static_cast<double>(done); }
};
using ProgressCallback = std::function<void(const EvaluationProgress&)>;

struct EvaluatorOptions {
  unsigned threads = 0;          // 0: all hardware threads
  std::size_t batch_size = 0;    // designs per model call; 0: the model's preference
  ProgressCallback progress;     // called on the calling thread, about every progress_interval
  std::chrono::milliseconds progress_interval{500};
  // When set, designs are looked up in the store first and every design
  // evaluated is stored (one transaction per chunk), under `model_identity`
  // (what the model's results depend on; required with a store).
  std::shared_ptr<EvaluationStore> store;
  std::string model_identity;
  // When set, with the model's `source`, and the cluster has workers, the
  // designs are computed there (the store stays here); otherwise on this
  // process's threads. `threads` is then each worker's thread count.
  std::shared_ptr<EvaluationCluster> cluster;
  ModelSource source;

  bool IsValid(std::string* why = nullptr) const;
};

class Evaluator {
 public:
  explicit Evaluator(Model model, EvaluatorOptions options = {});

  // Evaluates every row of `designs`. Failed designs are marked with their
  // reason; non-finite QoI values count as failures. Never throws for a
  // model failure.
  EvaluationBatch evaluate(const Matrix& designs);
  EvaluationBatch evaluate_one(std::span<const double> design);

  const Model& model() const { return model_; }
  unsigned threads() const { return threads_; }
  // Designs evaluated through this evaluator so far (found in the store or computed).
  std::size_t evaluations() const { return evaluations_; }
  // Of those, the designs the store held, which the model did not compute.
  std::size_t store_hits() const { return store_hits_; }
  const std::shared_ptr<EvaluationStore>& store() const { return options_.store; }
  void set_progress(ProgressCallback cb) { options_.progress = std::move(cb); }
  const std::shared_ptr<EvaluationCluster>& cluster() const { return options_.cluster; }
  // True when the designs are computed on the cluster's workers.
  bool remote() const { return options_.cluster && !options_.source.empty() && options_.cluster->workers() > 0; }

 private:
  void evaluate_range(const Model& model, const Matrix& designs, std::size_t first, std::size_t count,
                      EvaluationBatch& out) const;
  // Evaluates every row on the model (or the cluster); `chunk_done` is
  // called after each chunk, on the thread that ran it (ChunkDone).
  EvaluationBatch compute(const Matrix& designs, const ChunkDone& chunk_done);
  EvaluationBatch compute_remote(const Matrix& designs, const ChunkDone& chunk_done);
  // The progress callback for a call of n designs, of which `done` are done.
  std::function<void()> progress_for(std::size_t n, const std::atomic<std::size_t>& done) const;

  Model model_;
  EvaluatorOptions options_;
  unsigned threads_ = 1;
  std::vector<Model> copies_;  // one per worker for ThreadSafety::basic
  std::vector<std::string> names_;
  std::size_t evaluations_ = 0;
  std::size_t store_hits_ = 0;
  std::int64_t store_model_ = 0;  // the model's id in the store
};

}  // namespace solspace
