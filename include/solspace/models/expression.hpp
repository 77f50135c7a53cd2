#pragma once
// The `expression` model: one muparser formula per QoI over the variables,
// the constants and the QoIs defined before it.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "solspace/core/evaluation.hpp"
#include "solspace/core/matrix.hpp"
#include "solspace/models/model.hpp"
#include "solspace/models/registry.hpp"

namespace solspace {

struct ExpressionSpec {
  std::vector<std::string> variables;                       // in design column order
  std::vector<std::pair<std::string, double>> constants;
  std::vector<std::pair<std::string, std::string>> qois;    // name, formula
};

// Thrown when a formula does not parse. `position` is 0-based within the formula.
struct ExpressionError {
  std::string qoi;
  std::string expression;
  int position = -1;
  std::string token;
  std::string message;
  std::string describe() const;  // "at position 12 ('+'): unexpected operator"
};

class ExpressionModel {
 public:
  // Parses every formula; throws InputError (with ExpressionError::describe()) on a syntax error.
  explicit ExpressionModel(ExpressionSpec spec);
  ExpressionModel(const ExpressionModel& other);
  ExpressionModel& operator=(const ExpressionModel&) = delete;
  ExpressionModel(ExpressionModel&&) noexcept;
  ~ExpressionModel();

  std::vector<std::string> input_names() const { return spec_->variables; }
  std::vector<std::string> output_names() const;
  void evaluate(const Matrix& designs, EvaluationBatch& out) const;
  // muparser parsers hold pointers to their variables: each thread needs its own copy.
  ThreadSafety thread_safety() const { return ThreadSafety::basic; }
  std::string name() const { return "expression"; }
  std::size_t preferred_batch_size() const { return 4096; }

  // Validates formulas without building a model: nullopt when all parse.
  static std::vector<ExpressionError> check(const ExpressionSpec& spec);

 private:
  struct State;
  std::shared_ptr<const ExpressionSpec> spec_;
  std::unique_ptr<State> state_;
};

// Evaluates an expression over named constants (e.g. a requirement limit "32*g").
// Throws ExpressionError on a syntax error or an unknown name.
double evaluate_constant_expression(const std::string& expression,
                                    const std::vector<std::pair<std::string, double>>& constants);

// The registry factory for `[model] type = "expression"`.
Model make_expression_model(const ModelContext& context);

}  // namespace solspace
