#pragma once
// DesignArchive: every design a box run has evaluated, with its margins and
// class, so that later steps (trimming, the worst-case search) reuse them
// instead of evaluating again.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "solspace/core/box.hpp"
#include "solspace/core/classification.hpp"
#include "solspace/core/evaluation.hpp"
#include "solspace/core/matrix.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/models/evaluator.hpp"

namespace solspace {

class DesignArchive {
 public:
  DesignArchive(std::size_t dims, std::size_t requirements) : dims_(dims), requirements_(requirements) {}

  // Appends evaluated designs; returns the index of the first one.
  std::size_t add(const Matrix& designs, const EvaluationBatch& results, const ClassifiedBatch& classes);

  std::size_t size() const { return classes_.size(); }
  std::size_t dims() const { return dims_; }
  std::span<const double> design(std::size_t i) const { return {designs_.data() + i * dims_, dims_}; }
  std::span<const double> margins(std::size_t i) const { return {margins_.data() + i * requirements_, requirements_}; }
  double worst_margin(std::size_t i) const { return worst_[i]; }
  DesignClass design_class(std::size_t i) const { return classes_[i]; }
  bool good(std::size_t i) const { return classes_[i] == DesignClass::good; }
  const std::string& error(std::size_t i) const { return errors_[i]; }

  // Indices (from `first` on) of the designs inside `box` (closed).
  std::vector<std::size_t> inside(const Box& box, std::size_t first = 0) const;
  // The rows `indices` of the archive as a matrix of designs.
  Matrix designs(const std::vector<std::size_t>& indices) const;

 private:
  std::size_t dims_;
  std::size_t requirements_;
  std::vector<double> designs_;
  std::vector<double> margins_;
  std::vector<double> worst_;
  std::vector<DesignClass> classes_;
  std::vector<std::string> errors_;
};

// Evaluates and classifies `designs` and appends them to `archive`; returns
// the index of the first new design.
std::size_t evaluate_into(const Problem& problem, Evaluator& evaluator, const Matrix& designs, DesignArchive& archive);

}  // namespace solspace
