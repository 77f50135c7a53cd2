#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "solspace/models/evaluator.hpp"
#include "solspace/sampling/sampling.hpp"

using namespace solspace;

namespace {
// A model whose result depends only on the design, and which throws for
// designs with x0 < 0 and returns NaN for x0 > 0.9.
struct Picky {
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
  const auto r = Evaluator(Model(Picky{}), o).evaluate(x);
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
  Evaluator ev(Model(Picky{}), o);
  ev.evaluate(Matrix::Constant(500, 2, 0.5));
  EXPECT_EQ(last, 500U);
  EXPECT_EQ(total, 500U);
}
