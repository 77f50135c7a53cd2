#pragma once
// Model: the type-erased system model (in the manner of pagmo2's `problem`).
// It maps a batch of designs (rows, one column per input, in the problem's
// variable order) to QoI values, or to a failure with its reason, per design.
//
// Any type T with these members can be wrapped in a Model:
//   std::vector<std::string> input_names() const;      // the design variables it takes, in column order
//   std::vector<std::string> output_names() const;     // the QoIs it computes
//   void evaluate(const Matrix& designs, EvaluationBatch& out) const;
//        // `designs` has one column per input (the Evaluator checks);
//        // `out` is already sized designs.rows() x output_names().size(), all ok
//        // with NaN values; write values, or call out.fail(i, reason).
// and optionally
//   ThreadSafety thread_safety() const;   // default: ThreadSafety::basic
//   std::string name() const;             // default: "model"
//   std::size_t preferred_batch_size() const;  // default: 1024
//   bool expensive() const;               // default: false. An expensive model's
//        // evaluations are kept in the evaluation store (store/store.hpp)
//   TimeSeries time_series(std::span<const double> design) const;
//        // dynamic models: the simulated signals of one design, for
//        // `solspace simulate` and the report's time plots
//
// An exception thrown by evaluate() fails the designs of that call; the
// Evaluator then retries them one by one so that only the culprit fails.
// Two exceptions stop the whole evaluation instead: EvaluationAborted (the
// model found that every design will fail the same way, a missing simulator)
// and Interrupted (Ctrl-C, kill).
#include <concepts>
#include <cstddef>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "solspace/core/evaluation.hpp"
#include "solspace/core/matrix.hpp"

namespace solspace {

// Thrown by a model that finds it cannot evaluate anything (a simulator that
// fails every design the same way): the Evaluator stops and rethrows it.
class EvaluationAborted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The thread-safety levels of pagmo2:
//   none     - one instance at a time; the Evaluator serialises calls;
//   basic    - distinct copies may run concurrently; the Evaluator gives each
//              worker thread its own copy;
//   constant - concurrent evaluate() calls on one instance are safe.
enum class ThreadSafety { none, basic, constant };
std::string to_string(ThreadSafety t);

// Signals of one simulated design: columns[0] is time in s; every column has
// the same length.
struct TimeSeries {
  std::vector<std::string> names;
  std::vector<std::string> units;
  std::vector<std::vector<double>> columns;
  std::string note;  // e.g. the steady-state window used for the QoIs

  // The column called `name`; std::out_of_range naming it when there is none.
  const std::vector<double>& column(std::string_view name) const;
};
// The series as CSV: one column per signal, one row per sample.
std::string time_series_csv(const TimeSeries& series);

namespace detail {
template <typename T>
concept HasTimeSeries = requires(const T& t, std::span<const double> x) { { t.time_series(x) } -> std::convertible_to<TimeSeries>; };
template <typename T>
concept HasThreadSafety = requires(const T& t) { { t.thread_safety() } -> std::convertible_to<ThreadSafety>; };
template <typename T>
concept HasName = requires(const T& t) { { t.name() } -> std::convertible_to<std::string>; };
template <typename T>
concept HasBatchSize = requires(const T& t) { { t.preferred_batch_size() } -> std::convertible_to<std::size_t>; };
template <typename T>
concept HasCost = requires(const T& t) { { t.expensive() } -> std::convertible_to<bool>; };
}  // namespace detail

template <typename T>
concept ModelImplementation = std::copy_constructible<T> && requires(const T& t, const Matrix& x, EvaluationBatch& out) {
  { t.input_names() } -> std::convertible_to<std::vector<std::string>>;
  { t.output_names() } -> std::convertible_to<std::vector<std::string>>;
  t.evaluate(x, out);
};

// A Model is a handle to one shared implementation, as std::shared_ptr is:
// copies are cheap and share that implementation (shares_state_with() tells),
// and clone() makes an independent one. The interface is const, so sharing
// is safe except for concurrent evaluate() calls on a ThreadSafety::basic
// model: give each thread a clone() (the Evaluator does).
class Model {
 public:
  Model() = default;
  template <ModelImplementation T>
    requires(!std::is_same_v<std::remove_cvref_t<T>, Model>)
  explicit Model(T impl) : impl_(std::make_shared<Holder<T>>(std::move(impl))) {}

  bool empty() const { return !impl_; }
  std::vector<std::string> input_names() const { return impl_->input_names(); }
  std::size_t inputs() const { return impl_->input_names().size(); }
  std::vector<std::string> output_names() const { return impl_->output_names(); }
  std::size_t outputs() const { return impl_->output_names().size(); }
  ThreadSafety thread_safety() const { return impl_->thread_safety(); }
  std::string name() const { return impl_->name(); }
  std::size_t preferred_batch_size() const { return impl_->preferred_batch_size(); }
  bool expensive() const { return impl_->expensive(); }
  bool has_time_series() const { return impl_->has_time_series(); }
  // Throws std::logic_error when the model does not simulate over time.
  TimeSeries time_series(std::span<const double> design) const { return impl_->time_series(design); }

  // Throws InputError, naming the model and both counts, unless `designs`
  // has one column per input (or no rows).
  void check_inputs(const Matrix& designs) const;
  // Evaluates a batch on the calling thread (check_inputs() first). Use
  // Evaluator for parallel work.
  EvaluationBatch evaluate(const Matrix& designs) const;
  void evaluate(const Matrix& designs, EvaluationBatch& out) const { impl_->evaluate(designs, out); }

  // A deep copy (a new instance of the implementation), for per-thread use.
  Model clone() const { Model m; m.impl_ = impl_->clone(); return m; }
  // True when both handles use one implementation (copies of each other).
  bool shares_state_with(const Model& other) const { return impl_ == other.impl_; }

  // Access to the wrapped implementation; nullptr when T is not the type held.
  template <typename T>
  const T* extract() const {
    auto* h = dynamic_cast<const Holder<T>*>(impl_.get());
    return h ? &h->value : nullptr;
  }

 private:
  struct Concept {
    virtual ~Concept() = default;
    virtual std::vector<std::string> input_names() const = 0;
    virtual std::vector<std::string> output_names() const = 0;
    virtual void evaluate(const Matrix& designs, EvaluationBatch& out) const = 0;
    virtual ThreadSafety thread_safety() const = 0;
    virtual std::string name() const = 0;
    virtual std::size_t preferred_batch_size() const = 0;
    virtual bool expensive() const = 0;
    virtual bool has_time_series() const = 0;
    virtual TimeSeries time_series(std::span<const double> design) const = 0;
    virtual std::shared_ptr<Concept> clone() const = 0;
  };
  template <typename T>
  struct Holder final : Concept {
    explicit Holder(T v) : value(std::move(v)) {}
    std::vector<std::string> input_names() const override { return value.input_names(); }
    std::vector<std::string> output_names() const override { return value.output_names(); }
    void evaluate(const Matrix& designs, EvaluationBatch& out) const override { value.evaluate(designs, out); }
    ThreadSafety thread_safety() const override {
      if constexpr (detail::HasThreadSafety<T>) return value.thread_safety();
      else return ThreadSafety::basic;
    }
    std::string name() const override {
      if constexpr (detail::HasName<T>) return value.name();
      else return "model";
    }
    std::size_t preferred_batch_size() const override {
      if constexpr (detail::HasBatchSize<T>) return value.preferred_batch_size();
      else return 1024;
    }
    bool expensive() const override {
      if constexpr (detail::HasCost<T>) return value.expensive();
      else return false;
    }
    bool has_time_series() const override { return detail::HasTimeSeries<T>; }
    TimeSeries time_series(std::span<const double> design) const override {
      if constexpr (detail::HasTimeSeries<T>) return value.time_series(design);
      else throw std::logic_error(name() + " model has no time series");
    }
    std::shared_ptr<Concept> clone() const override { return std::make_shared<Holder<T>>(value); }
    T value;
  };
  // Shared by copies (see the class comment); clone() makes a new one.
  std::shared_ptr<Concept> impl_;
};

}  // namespace solspace
