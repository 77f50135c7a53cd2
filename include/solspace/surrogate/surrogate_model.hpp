#pragma once
// Model type "surrogate": a saved surrogate evaluated like any model.
//
//   [model]
//   type = "surrogate"
//   file = "model.json"     # relative to the problem file
//   conservative = true     # GP only: good only if mean +- kappa * sd meets each requirement
//   kappa = 2.0
//   extrapolate = false     # allow a design space beyond the training data's range
//                           # (by more than 5 % of the training design space's width)
//
// Conservative mode reports, for each QoI, the value shifted by kappa * sd
// towards the violating side of that QoI's requirements (the upper end for a
// max requirement, the lower end for a min requirement, the worse of the two
// for a two-sided one), so that the ordinary classifier counts a design as
// good only when the whole interval mean +- kappa * sd meets every
// requirement. QoIs without requirements report the mean.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "solspace/core/evaluation.hpp"
#include "solspace/core/matrix.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/models/model.hpp"
#include "solspace/models/registry.hpp"
#include "solspace/surrogate/surrogate.hpp"

namespace solspace {

struct SurrogateModelOptions {
  bool conservative = false;
  double kappa = 2.0;
  bool IsValid(std::string* why = nullptr) const;
};

class SurrogateModel {
 public:
  // `variable_names` is the problem's variable order (the columns of the
  // designs passed to evaluate); every surrogate input must be among them.
  // `requirements` are the problem's (qoi by name); used in conservative mode.
  // Throws InputError when the surrogate does not fit the problem.
  SurrogateModel(std::shared_ptr<const Surrogate> surrogate, const std::vector<std::string>& variable_names,
                 const std::vector<Requirement>& requirements, SurrogateModelOptions options, std::string label = "");

  std::vector<std::string> input_names() const { return variable_names_; }
  std::vector<std::string> output_names() const { return surrogate_->output_names(); }
  void evaluate(const Matrix& designs, EvaluationBatch& out) const;
  ThreadSafety thread_safety() const { return ThreadSafety::constant; }
  std::string name() const;
  std::size_t preferred_batch_size() const { return 256; }

  // The same model with the problem's final requirements (conservative mode
  // shifts each QoI towards the side its requirements limit).
  SurrogateModel with_requirements(const std::vector<Requirement>& requirements) const;

  const Surrogate& surrogate() const { return *surrogate_; }
  const SurrogateModelOptions& options() const { return options_; }
  const std::string& label() const { return label_; }
  std::size_t bound_requirements() const;  // requirements on the outputs

  // The conservative value of one QoI: mean +- kappa * sd, whichever end has
  // the smaller worst margin over `requirements` (the mean when there are none).
  static double conservative_value(double mean, double sd, double kappa, const std::vector<const Requirement*>& requirements);

 private:
  void bind(const std::vector<Requirement>& requirements);

  std::shared_ptr<const Surrogate> surrogate_;
  std::vector<std::string> variable_names_;  // the design columns
  std::vector<Eigen::Index> columns_;  // surrogate input i is design column columns_[i]
  std::vector<std::vector<Requirement>> requirements_;  // per output
  SurrogateModelOptions options_;
  std::string label_;
};

// The factory for `[model] type = "surrogate"`. The problem loader builds
// the model before it reads the requirements, so the factory takes the
// requirements in `context.problem` (empty there) and bind_surrogate_model
// supplies the final ones.
Model make_surrogate_model(const ModelContext& context);
// A surrogate model for a complete `problem` from a saved file, without a
// problem file's [model] table (for workflow steps that compute a box on a
// surrogate and verify it on the true model). Unless `extrapolate`, refuses a
// design space that reaches beyond the training data. Throws InputError.
Model surrogate_model_for(const Problem& problem, const std::filesystem::path& file, SurrogateModelOptions options = {},
                          bool extrapolate = false);
// ModelType::bind_problem for surrogates: binds the problem's requirements.
// InputError when conservative mode finds no requirement on any output.
Model bind_surrogate_model(Model model, const Problem& problem);
// The registry entry (registered in src/problem/builtin_models.cpp).
ModelType surrogate_model_type();

}  // namespace solspace
