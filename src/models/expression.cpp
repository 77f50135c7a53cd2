#include "solspace/models/expression.hpp"

#include <cmath>

#include <fmt/format.h>
#include <muParser.h>

#include "solspace/core/error.hpp"
#include "solspace/core/toml_reader.hpp"

namespace solspace {

std::string ExpressionError::describe() const {
  std::string where = position >= 0 ? fmt::format("at position {}", position + 1) : std::string("in the expression");
  if (!token.empty()) where += fmt::format(" ('{}')", token);
  std::string caret;
  if (position >= 0 && !expression.empty())
    caret = fmt::format("\n    {}\n    {}^", expression, std::string(static_cast<std::size_t>(position), ' '));
  return fmt::format("{}: {}{}", where, message, caret);
}

namespace {

ExpressionError to_error(const mu::Parser::exception_type& e, const std::string& qoi, const std::string& expr) {
  ExpressionError err;
  err.qoi = qoi;
  err.expression = expr;
  err.position = e.GetPos();
  err.token = e.GetToken();
  err.message = e.GetMsg();
  // muparser's messages end with the position; ours already says it.
  if (auto p = err.message.find(" at position"); p != std::string::npos) err.message.erase(p);
  return err;
}

}  // namespace

// One parser per QoI; all bind to the same value array: variables, then QoIs.
struct ExpressionModel::State {
  std::vector<double> values;
  std::vector<mu::Parser> parsers;

  explicit State(const ExpressionSpec& spec) {
    values.assign(spec.variables.size() + spec.qois.size(), 0.0);
    parsers.resize(spec.qois.size());
    for (std::size_t q = 0; q < spec.qois.size(); ++q) {
      auto& p = parsers[q];
      for (const auto& [name, value] : spec.constants) p.DefineConst(name, value);
      for (std::size_t v = 0; v < spec.variables.size(); ++v) p.DefineVar(spec.variables[v], &values[v]);
      for (std::size_t e = 0; e < q; ++e) p.DefineVar(spec.qois[e].first, &values[spec.variables.size() + e]);
      p.SetExpr(spec.qois[q].second);
      p.Eval();  // parses now, so syntax errors surface at load time
    }
  }
};

std::vector<ExpressionError> ExpressionModel::check(const ExpressionSpec& spec) {
  std::vector<ExpressionError> errors;
  std::vector<double> values(spec.variables.size() + spec.qois.size(), 0.0);
  for (std::size_t q = 0; q < spec.qois.size(); ++q) {
    mu::Parser p;
    try {
      for (const auto& [name, value] : spec.constants) p.DefineConst(name, value);
      for (std::size_t v = 0; v < spec.variables.size(); ++v) p.DefineVar(spec.variables[v], &values[v]);
      for (std::size_t e = 0; e < q; ++e) p.DefineVar(spec.qois[e].first, &values[spec.variables.size() + e]);
      p.SetExpr(spec.qois[q].second);
      p.Eval();
    } catch (const mu::Parser::exception_type& e) {
      errors.push_back(to_error(e, spec.qois[q].first, spec.qois[q].second));
    }
  }
  return errors;
}

ExpressionModel::ExpressionModel(ExpressionSpec spec) : spec_(std::make_shared<const ExpressionSpec>(std::move(spec))) {
  auto errors = check(*spec_);
  if (!errors.empty())
    throw InputError(fmt::format("QoI '{}': expression syntax error {}", errors[0].qoi, errors[0].describe()));
  state_ = std::make_unique<State>(*spec_);
}

ExpressionModel::ExpressionModel(const ExpressionModel& other)
    : spec_(other.spec_), state_(std::make_unique<State>(*spec_)) {}
ExpressionModel::ExpressionModel(ExpressionModel&&) noexcept = default;
ExpressionModel::~ExpressionModel() = default;

std::vector<std::string> ExpressionModel::output_names() const {
  std::vector<std::string> names;
  for (const auto& q : spec_->qois) names.push_back(q.first);
  return names;
}

void ExpressionModel::evaluate(const Matrix& designs, EvaluationBatch& out) const {
  const auto nv = static_cast<Eigen::Index>(spec_->variables.size());
  const auto nq = spec_->qois.size();
  auto& values = state_->values;
  for (Eigen::Index i = 0; i < designs.rows(); ++i) {
    const double* row = designs.data() + i * designs.cols();
    for (Eigen::Index v = 0; v < nv; ++v) values[static_cast<std::size_t>(v)] = row[v];
    try {
      for (std::size_t q = 0; q < nq; ++q) {
        const double r = state_->parsers[q].Eval();
        values[static_cast<std::size_t>(nv) + q] = r;
        out.values(i, static_cast<Eigen::Index>(q)) = r;
      }
    } catch (const mu::Parser::exception_type& e) {
      out.fail(static_cast<std::size_t>(i), fmt::format("expression error: {}", e.GetMsg()));
    }
  }
}

double evaluate_constant_expression(const std::string& expression,
                                    const std::vector<std::pair<std::string, double>>& constants) {
  mu::Parser p;
  try {
    for (const auto& [name, value] : constants) p.DefineConst(name, value);
    p.SetExpr(expression);
    return p.Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw to_error(e, "", expression);
  }
}

Model make_expression_model(const ModelContext& ctx) {
  TomlReader model(ctx.model_table, ctx.file, "[model]");
  model.reject_unknown_keys({"type", "description"});
  ExpressionSpec spec;
  for (const auto& v : ctx.problem.variables) spec.variables.push_back(v.name);
  spec.constants = ctx.problem.constants;
  if (!ctx.qoi_tables || ctx.qoi_tables->empty())
    throw InputError(fmt::format("{}: the expression model needs at least one [[qoi]] with an `expression`", ctx.file));
  std::size_t index = 0;
  for (const auto& node : *ctx.qoi_tables) {
    ++index;
    const auto& t = *node.as_table();
    TomlReader q(t, ctx.file, fmt::format("[[qoi]] #{}", index));
    const std::string name = q.string("name");
    TomlReader named(t, ctx.file, fmt::format("[[qoi]] '{}'", name));
    const std::string expr = named.string("expression");
    ExpressionSpec one = spec;
    one.qois.emplace_back(name, expr);
    auto errors = ExpressionModel::check(one);
    if (!errors.empty()) named.fail("expression", fmt::format("syntax error {}", errors.back().describe()));
    spec.qois.emplace_back(name, expr);
  }
  return Model(ExpressionModel(std::move(spec)));
}

}  // namespace solspace
