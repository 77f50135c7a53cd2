#include "solspace/models/evaluator.hpp"

#include <algorithm>
#include <atomic>
#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "solspace/core/csv.hpp"
#include "solspace/core/enum_names.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/interrupt.hpp"
#include "solspace/core/parallel.hpp"

namespace solspace {

namespace {
constexpr EnumName<ThreadSafety> kThreadSafety[] = {
    {ThreadSafety::none, "none"}, {ThreadSafety::basic, "basic"}, {ThreadSafety::constant, "constant"}};
}  // namespace

std::string to_string(ThreadSafety t) { return std::string(name_of(kThreadSafety, t)); }

std::string time_series_csv(const TimeSeries& s) {
  CsvWriter w(s.names);
  const std::size_t rows = s.columns.empty() ? 0 : s.columns[0].size();
  for (std::size_t i = 0; i < rows; ++i) {
    for (const auto& c : s.columns) w.field(c[i]);
    w.end_row();
  }
  return w.str();
}

const std::vector<double>& TimeSeries::column(std::string_view name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end() || static_cast<std::size_t>(it - names.begin()) >= columns.size())
    throw std::out_of_range(fmt::format("the time series has no column '{}'", name));
  return columns[static_cast<std::size_t>(it - names.begin())];
}

void Model::check_inputs(const Matrix& designs) const {
  const auto columns = static_cast<std::size_t>(designs.cols());
  if (designs.rows() > 0 && columns != inputs())
    throw InputError(fmt::format("{} model: the designs have {} columns, but the model takes {} inputs ({})", name(),
                                 columns, inputs(), fmt::join(input_names(), ", ")));
}

EvaluationBatch Model::evaluate(const Matrix& designs) const {
  check_inputs(designs);
  EvaluationBatch out;
  out.resize(static_cast<std::size_t>(designs.rows()), outputs());
  impl_->evaluate(designs, out);
  return out;
}

bool EvaluatorOptions::IsValid(std::string* why) const {
  if (progress_interval.count() <= 0) {
    if (why) *why = "progress_interval must be positive";
    return false;
  }
  if (store && model_identity.empty()) {
    if (why) *why = "a store needs the model's identity (model_identity)";
    return false;
  }
  return true;
}

Evaluator::Evaluator(Model model, EvaluatorOptions options) : model_(std::move(model)), options_(std::move(options)) {
  std::string why;
  if (model_.empty()) throw std::invalid_argument("Evaluator: empty model");
  if (!options_.IsValid(&why)) throw std::invalid_argument("EvaluatorOptions: " + why);
  threads_ = resolve_threads(options_.threads);
  if (model_.thread_safety() == ThreadSafety::none) threads_ = 1;
  if (model_.thread_safety() == ThreadSafety::basic) {
    copies_.reserve(threads_);
    copies_.push_back(model_);
    for (unsigned t = 1; t < threads_; ++t) copies_.push_back(model_.clone());
  }
  names_ = model_.output_names();
  if (options_.store)
    store_model_ = options_.store->model(options_.model_identity, model_.name(), model_.input_names(), names_);
}

void Evaluator::evaluate_range(const Model& model, const Matrix& designs, std::size_t first, std::size_t count,
                               EvaluationBatch& out) const {
  const Matrix part = designs.middleRows(static_cast<Eigen::Index>(first), static_cast<Eigen::Index>(count));
  EvaluationBatch r;
  r.resize(count, names_.size());
  try {
    model.evaluate(part, r);
  } catch (const EvaluationAborted&) {
    throw;
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& e) {
    if (count == 1) {
      r.resize(1, names_.size());
      r.fail(0, fmt::format("model error: {}", e.what()));
    } else {
      // Isolate the design that threw: only it fails.
      for (std::size_t i = 0; i < count; ++i) evaluate_range(model, designs, first + i, 1, out);
      return;
    }
  } catch (...) {
    r.resize(count, names_.size());
    for (std::size_t i = 0; i < count; ++i) r.fail(i, "model error: unknown exception");
  }
  if (r.size() != count || static_cast<std::size_t>(r.values.cols()) != names_.size()) {
    r.resize(count, names_.size());
    for (std::size_t i = 0; i < count; ++i) r.fail(i, "model returned a result of the wrong shape");
  }
  r.fail_non_finite(names_);
  out.assign_rows(first, r);
}

EvaluationBatch Evaluator::evaluate(const Matrix& designs) {
  model_.check_inputs(designs);
  const auto n = static_cast<std::size_t>(designs.rows());
  if (!options_.store) {
    EvaluationBatch out = compute(designs, {});
    evaluations_ += n;
    return out;
  }
  // The store first; the model computes only what it lacks (each distinct
  // design once), and each chunk it finishes is stored at once, so that a
  // kill loses at most the chunks running at the time. Failures are stored
  // only when the whole call completes: a call that ends in EvaluationAborted
  // (a simulator failing systematically) or Interrupted stores none of its
  // failures, which may have been the environment's, not the design's.
  EvaluationBatch out;
  out.resize(n, names_.size());
  const std::vector<bool> found = options_.store->lookup(store_model_, designs, out);
  const auto d = static_cast<std::size_t>(designs.cols());
  std::map<std::string, std::size_t> distinct;  // a design's bytes -> its row in `todo`
  std::vector<std::size_t> missing, todo_row;    // rows of `designs` to compute, and their rows in `todo`
  std::vector<std::size_t> todo_source;          // the first row of `designs` of each row of `todo`
  std::vector<double> x(d);
  for (std::size_t i = 0; i < n; ++i) {
    if (found[i]) continue;
    for (std::size_t j = 0; j < d; ++j) x[j] = designs(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    const auto [it, added] = distinct.emplace(std::string(reinterpret_cast<const char*>(x.data()), d * sizeof(double)), todo_source.size());
    if (added) todo_source.push_back(i);
    missing.push_back(i);
    todo_row.push_back(it->second);
  }
  Matrix todo(static_cast<Eigen::Index>(todo_source.size()), designs.cols());
  for (std::size_t k = 0; k < todo_source.size(); ++k)
    todo.row(static_cast<Eigen::Index>(k)) = designs.row(static_cast<Eigen::Index>(todo_source[k]));
  std::vector<double> seconds(todo_source.size(), 0.0);  // the chunk's time, shared evenly by its designs
  auto store_rows = [&](const EvaluationBatch& results, std::size_t first, std::size_t count, bool ok) {
    std::vector<std::size_t> rows;
    std::vector<double> took;
    for (std::size_t k = first; k < first + count; ++k)
      if (results.ok(k) == ok) rows.push_back(k), took.push_back(seconds[k]);
    if (rows.empty()) return;
    EvaluationBatch part;
    part.resize(rows.size(), names_.size());
    for (std::size_t k = 0; k < rows.size(); ++k) {
      part.values.row(static_cast<Eigen::Index>(k)) = results.values.row(static_cast<Eigen::Index>(rows[k]));
      part.status[k] = results.status[rows[k]];
      part.errors[k] = results.errors[rows[k]];
    }
    options_.store->insert(store_model_, todo, rows, part, took);
  };
  const EvaluationBatch computed = compute(todo, [&](const EvaluationBatch& computing, std::size_t first, std::size_t count,
                                                     double chunk_seconds) {
    for (std::size_t k = first; k < first + count; ++k) seconds[k] = chunk_seconds / static_cast<double>(count);
    store_rows(computing, first, count, true);
  });
  store_rows(computed, 0, todo_source.size(), false);
  for (std::size_t k = 0; k < missing.size(); ++k) {
    const auto from = static_cast<Eigen::Index>(todo_row[k]);
    out.values.row(static_cast<Eigen::Index>(missing[k])) = computed.values.row(from);
    out.status[missing[k]] = computed.status[todo_row[k]];
    out.errors[missing[k]] = computed.errors[todo_row[k]];
  }
  evaluations_ += n;
  store_hits_ += n - missing.size();
  return out;
}

std::function<void()> Evaluator::progress_for(std::size_t n, const std::atomic<std::size_t>& done) const {
  if (!options_.progress) return {};
  return [this, n, &done, t0 = std::chrono::steady_clock::now()] {
    EvaluationProgress p;
    p.done = done.load();
    p.total = n;
    p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    options_.progress(p);
  };
}

EvaluationBatch Evaluator::compute_remote(const Matrix& designs, const ChunkDone& chunk_done) {
  ClusterJob job;
  job.source = options_.source;
  job.threads = options_.threads;
  job.batch_size = options_.batch_size ? options_.batch_size : std::max<std::size_t>(1, model_.preferred_batch_size());
  job.outputs = names_.size();
  job.progress_interval = options_.progress_interval;
  std::atomic<std::size_t> done{0};
  const auto progress = progress_for(static_cast<std::size_t>(designs.rows()), done);
  return options_.cluster->compute(job, designs, chunk_done ? chunk_done : ChunkDone([](auto&&...) {}),
                                   [&](std::size_t d) {
                                     done = d;
                                     if (progress) progress();
                                   });
}

EvaluationBatch Evaluator::compute(const Matrix& designs,
                                   const ChunkDone& chunk_done) {
  const auto n = static_cast<std::size_t>(designs.rows());
  EvaluationBatch out;
  out.resize(n, names_.size());
  if (n == 0) return out;
  if (remote()) return compute_remote(designs, chunk_done);

  std::size_t chunk = options_.batch_size ? options_.batch_size : std::max<std::size_t>(1, model_.preferred_batch_size());
  // Enough chunks that every worker gets work and the load balances.
  chunk = std::max<std::size_t>(1, std::min(chunk, (n + 4 * threads_ - 1) / (4 * threads_)));
  const std::size_t chunks = (n + chunk - 1) / chunk;

  std::atomic<std::size_t> done{0};
  ParallelOptions po;
  po.threads = threads_;
  po.progress_interval = options_.progress_interval;
  po.progress = progress_for(n, done);
  // An abort or an interrupt stops every worker; parallel_for rethrows it.
  parallel_for(chunks, po, [&](std::size_t c, unsigned worker) {
    const std::size_t first = c * chunk;
    const std::size_t count = std::min(chunk, n - first);
    const auto t0 = std::chrono::steady_clock::now();
    evaluate_range(copies_.empty() ? model_ : copies_[worker], designs, first, count, out);
    if (chunk_done) chunk_done(out, first, count, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    done.fetch_add(count);
  });
  return out;
}

EvaluationBatch Evaluator::evaluate_one(std::span<const double> design) {
  Matrix x(1, static_cast<Eigen::Index>(design.size()));
  std::copy(design.begin(), design.end(), x.data());
  return evaluate(x);
}

}  // namespace solspace
