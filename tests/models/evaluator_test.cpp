#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <stdexcept>
#include <thread>
#include <type_traits>

#include <fmt/format.h>

#include "solspace/core/error.hpp"
#include "solspace/core/interrupt.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/sampling/sampling.hpp"

using namespace solspace;

namespace {
// A model whose result depends only on the design, and which throws for
// designs with x0 < 0 and returns NaN for x0 > 0.9.
struct Picky {
  std::size_t dims = 3;
  std::vector<std::string> input_names() const {
    std::vector<std::string> v;
    for (std::size_t i = 0; i < dims; ++i) v.push_back(fmt::format("x{}", i));
    return v;
  }
  std::vector<std::string> output_names() const { return {"sum", "prod"}; }
  void evaluate(const Matrix& x, EvaluationBatch& out) const {
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      if (x(i, 0) < 0.0) throw std::runtime_error("negative input");
      out.values(i, 0) = x.row(i).sum();
      out.values(i, 1) = x(i, 0) > 0.9 ? std::nan("") : x.row(i).prod();
    }
  }
  ThreadSafety thread_safety() const { return ThreadSafety::constant; }
  std::size_t preferred_batch_size() const { return 7; }
};

// Detects concurrent use of one instance: ThreadSafety::basic promises the
// Evaluator never calls one instance from two threads at once.
struct SingleUser {
  std::shared_ptr<std::atomic<int>> overlaps = std::make_shared<std::atomic<int>>(0);
  std::shared_ptr<std::atomic<int>> calls = std::make_shared<std::atomic<int>>(0);
  std::unique_ptr<std::atomic<bool>> busy = std::make_unique<std::atomic<bool>>(false);
  SingleUser() = default;
  SingleUser(const SingleUser& o) : overlaps(o.overlaps), calls(o.calls), busy(std::make_unique<std::atomic<bool>>(false)) {}
  std::vector<std::string> input_names() const { return {"x"}; }
  std::vector<std::string> output_names() const { return {"y"}; }
  void evaluate(const Matrix& x, EvaluationBatch& out) const {
    if (busy->exchange(true)) ++*overlaps;
    ++*calls;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
    for (Eigen::Index i = 0; i < x.rows(); ++i) out.values(i, 0) = 2 * x(i, 0);
    busy->store(false);
  }
  std::size_t preferred_batch_size() const { return 1; }
};
}  // namespace

TEST(Evaluator, ResultsAreIdenticalForAnyThreadCount) {
  const Matrix x = sample_unit(SamplingMethod::sobol, 3, 1000, 4);
  EvaluatorOptions one;
  one.threads = 1;
  EvaluatorOptions two;
  two.threads = 2;
  EvaluatorOptions eight;
  eight.threads = 8;
  const auto r1 = Evaluator(Model(Picky{}), one).evaluate(x);
  const auto r2 = Evaluator(Model(Picky{}), two).evaluate(x);
  const auto r8 = Evaluator(Model(Picky{}), eight).evaluate(x);
  EXPECT_EQ(r1.values.cwiseEqual(r2.values).count() + r1.values.array().isNaN().count(), r1.values.size());
  for (std::size_t i = 0; i < r1.size(); ++i) {
    EXPECT_EQ(r1.status[i], r2.status[i]);
    EXPECT_EQ(r1.status[i], r8.status[i]);
    EXPECT_EQ(r1.errors[i], r8.errors[i]);
  }
}

TEST(Evaluator, AThrowingDesignFailsAloneAndNaNIsAFailure) {
  Matrix x(10, 2);
  for (int i = 0; i < 10; ++i) x.row(i) << 0.05 * i, 1.0;
  x(3, 0) = -1.0;  // throws
  x(8, 0) = 0.95;  // NaN
  EvaluatorOptions o;
  o.threads = 2;
  const auto r = Evaluator(Model(Picky{2}), o).evaluate(x);
  for (int i = 0; i < 10; ++i) {
    if (i == 3) {
      EXPECT_FALSE(r.ok(3));
      EXPECT_NE(r.errors[3].find("negative input"), std::string::npos);
    } else if (i == 8) {
      EXPECT_FALSE(r.ok(8));
      EXPECT_NE(r.errors[8].find("prod"), std::string::npos) << r.errors[8];
    } else {
      EXPECT_TRUE(r.ok(static_cast<std::size_t>(i))) << i;
      EXPECT_DOUBLE_EQ(r.values(i, 0), x(i, 0) + 1.0);
    }
  }
}

TEST(Evaluator, BasicThreadSafetyNeverSharesAnInstanceBetweenThreads) {
  SingleUser u;
  auto overlaps = u.overlaps;
  auto calls = u.calls;
  EvaluatorOptions o;
  o.threads = 3;
  Evaluator ev(Model(std::move(u)), o);
  const Matrix x = Matrix::Ones(60, 1);
  EXPECT_DOUBLE_EQ(ev.evaluate(x).values.sum(), 120.0);
  EXPECT_EQ(overlaps->load(), 0);
  EXPECT_EQ(calls->load(), 60);
  EXPECT_EQ(ev.evaluations(), 60U);
}

TEST(Evaluator, ProgressReachesTheTotal) {
  EvaluatorOptions o;
  o.threads = 2;
  o.progress_interval = std::chrono::milliseconds(1);
  std::size_t last = 0, total = 0;
  o.progress = [&](const EvaluationProgress& p) {
    EXPECT_GE(p.done, last);
    last = p.done;
    total = p.total;
  };
  Evaluator ev(Model(Picky{2}), o);
  ev.evaluate(Matrix::Constant(500, 2, 0.5));
  EXPECT_EQ(last, 500U);
  EXPECT_EQ(total, 500U);
}

TEST(Evaluator, ABatchWithTheWrongColumnCountIsAnInputErrorNamingTheCounts) {
  Evaluator ev(Model(Picky{3}));
  try {
    ev.evaluate(Matrix::Zero(4, 2));
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("model"), std::string::npos) << m;
    EXPECT_NE(m.find("2 columns"), std::string::npos) << m;
    EXPECT_NE(m.find("3 inputs (x0, x1, x2)"), std::string::npos) << m;
  }
  EXPECT_THROW(Model(Picky{3}).evaluate(Matrix::Zero(1, 4)), InputError);
  EXPECT_EQ(ev.evaluate(Matrix::Zero(0, 2)).size(), 0U);  // no rows: nothing to check
  EXPECT_EQ(ev.evaluations(), 0U);
}

TEST(Evaluator, AnAbortStopsTheEvaluationAndIsRethrown) {
  struct Aborting {
    std::vector<std::string> input_names() const { return {"x"}; }
    std::vector<std::string> output_names() const { return {"y"}; }
    void evaluate(const Matrix& x, EvaluationBatch&) const {
      throw EvaluationAborted("simulator missing at row " + std::to_string(static_cast<int>(x(0, 0))));
    }
    ThreadSafety thread_safety() const { return ThreadSafety::constant; }
    std::size_t preferred_batch_size() const { return 1; }
  };
  Matrix x(40, 1);
  for (int i = 0; i < 40; ++i) x(i, 0) = i;
  for (unsigned threads : {1U, 4U}) {
    EvaluatorOptions o;
    o.threads = threads;
    Evaluator ev(Model(Aborting{}), o);
    try {
      ev.evaluate(x);
      FAIL() << "no EvaluationAborted";
    } catch (const EvaluationAborted& e) {
      EXPECT_EQ(std::string(e.what()), "simulator missing at row 0");  // the first design's, at any thread count
    }
    EXPECT_EQ(ev.evaluations(), 0U);
  }
}

TEST(Evaluator, AnInterruptStopsTheEvaluationWithInterrupted) {
  struct Slow {
    std::vector<std::string> input_names() const { return {"x"}; }
    std::vector<std::string> output_names() const { return {"y"}; }
    void evaluate(const Matrix& x, EvaluationBatch& out) const {
      if (x(0, 0) == 3.0) request_interrupt(SIGINT);
      for (Eigen::Index i = 0; i < x.rows(); ++i) out.values(i, 0) = x(i, 0);
    }
    std::size_t preferred_batch_size() const { return 1; }
  };
  Matrix x(200, 1);
  for (int i = 0; i < 200; ++i) x(i, 0) = i;
  EvaluatorOptions o;
  o.threads = 2;
  Evaluator ev(Model(Slow{}), o);
  EXPECT_THROW(ev.evaluate(x), Interrupted);
  EXPECT_EQ(ev.evaluations(), 0U);
  clear_interrupt();
  const Matrix later = x.array() + 10.0;  // no design requests an interrupt
  EXPECT_EQ(ev.evaluate(later).values(199, 0), 209.0);
}

TEST(Model, CopiesShareTheImplementationAndClonesDoNot) {
  const Model a(Picky{});
  const Model b = a;  // NOLINT(performance-unnecessary-copy-initialization): the copy is the point
  EXPECT_TRUE(a.shares_state_with(b));
  EXPECT_FALSE(a.clone().shares_state_with(a));
  EXPECT_EQ(a.clone().input_names(), a.input_names());
  EXPECT_FALSE((std::is_convertible_v<Picky, Model>));  // wrapping is explicit
}
