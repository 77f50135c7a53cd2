#pragma once
// A trained surrogate: design variables -> QoIs, one regressor (MLP or GP)
// per QoI on normalised inputs (the design space's unit cube) and z-scored
// outputs. It keeps the requirements it was trained for, so that a saved
// model can report its misclassification rate on held-out data.
//
// Why one regressor per QoI: the QoIs of a vibrating system differ in kind
// (a dynamic a_hv against near-linear static displacements), so each gets its
// own early stopping point or GP length scales; a QoI's model does not change
// when other QoIs are added, and the QoIs train in parallel deterministically.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "solspace/core/matrix.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/surrogate/accuracy.hpp"
#include "solspace/surrogate/gp.hpp"
#include "solspace/surrogate/mlp.hpp"
#include "solspace/surrogate/scaling.hpp"
#include "solspace/surrogate/training_data.hpp"

namespace solspace {

enum class SurrogateKind { mlp, gp };
std::string_view to_string(SurrogateKind k);
std::optional<SurrogateKind> parse_surrogate_kind(std::string_view name);
std::string surrogate_kind_choices();

struct SurrogateOptions {
  SurrogateKind kind = SurrogateKind::gp;
  MlpOptions mlp;
  GpOptions gp;
  // Every QoI's regressor is seeded from this seed and the QoI's name (the
  // seeds inside mlp and gp are ignored).
  std::uint64_t seed = 1;
  unsigned threads = 0;  // QoIs and folds train in parallel; 0: all hardware threads

  bool IsValid(std::string* why = nullptr) const;
  std::string describe() const;
};

struct SurrogateInput {
  std::string name;
  double lower = 0.0, upper = 1.0;        // normalisation: [lower, upper] -> [0, 1]
  double data_min = 0.0, data_max = 1.0;  // the range of the training data
};

using Regressor = std::variant<MlpNetwork, GaussianProcess>;

struct SurrogateOutput {
  std::string name;
  double mean = 0.0, sd = 1.0;  // z-score of this QoI
  Regressor regressor;
};

// Where a surrogate came from; saved with it and shown by `surrogate check`.
struct SurrogateProvenance {
  std::string source;              // the training CSV
  std::size_t rows = 0;            // rows used
  std::size_t skipped = 0;         // rows skipped
  std::uint64_t seed = 0;
  std::string options;             // SurrogateOptions::describe()
  double training_seconds = 0.0;
  std::size_t folds = 0;           // 0 when no cross-validation was run
  std::optional<AccuracyReport> cross_validation;
};

class Surrogate {
 public:
  Surrogate() = default;
  // Throws std::invalid_argument when the parts do not fit together.
  Surrogate(SurrogateKind kind, std::vector<SurrogateInput> inputs, std::vector<SurrogateOutput> outputs,
            std::vector<Requirement> requirements, SurrogateProvenance provenance = {});

  SurrogateKind kind() const { return kind_; }
  const std::vector<SurrogateInput>& inputs() const { return inputs_; }
  const std::vector<SurrogateOutput>& outputs() const { return outputs_; }
  std::vector<std::string> input_names() const;
  std::vector<std::string> output_names() const;
  // Requirements on the outputs (qoi_index refers to outputs()).
  const std::vector<Requirement>& requirements() const { return requirements_; }
  const SurrogateProvenance& provenance() const { return provenance_; }
  SurrogateProvenance& provenance() { return provenance_; }
  bool predicts_sd() const { return kind_ == SurrogateKind::gp; }

  // Rows of `designs` are in input order, in physical units. `sd` (GP only,
  // else std::logic_error) gets the predictive standard deviations.
  void predict(const Matrix& designs, Matrix& mean, Matrix* sd = nullptr) const;
  Matrix predict(const Matrix& designs) const;

 private:
  SurrogateKind kind_ = SurrogateKind::gp;
  std::vector<SurrogateInput> inputs_;
  std::vector<SurrogateOutput> outputs_;
  std::vector<Requirement> requirements_;
  SurrogateProvenance provenance_;
  AffineScaling input_scaling_;
};

// Trains one regressor per output on all rows of `data` (after
// data.check_trainable()). Throws InputError for unusable data and
// std::invalid_argument for invalid options.
Surrogate train_surrogate(const TrainingData& data, const SurrogateOptions& options);

struct CrossValidationOptions {
  std::size_t folds = 5;
  std::uint64_t seed = 1;  // the split into folds
  bool IsValid(std::string* why = nullptr) const;
};

struct CrossValidationReport {
  std::size_t folds = 0;
  AccuracyReport accuracy;          // on the out-of-fold predictions, pooled
  Matrix predicted;                 // out-of-fold prediction of every row (rows x outputs)
  std::vector<std::size_t> fold;    // the fold each row was held out in
  double seconds = 0.0;
};

// k-fold cross-validation: each fold is predicted by a surrogate trained on
// the other folds, with the whole training procedure (normalisation,
// hyperparameters, early stopping) repeated inside the fold.
CrossValidationReport cross_validate(const TrainingData& data, const SurrogateOptions& options,
                                     const CrossValidationOptions& cv);

// The out-of-fold predictions as CSV, for a parity plot (predicted against
// true): per row its line in the samples file and its fold, then per QoI
// the true value and the prediction (`NAME`, `NAME_predicted`).
std::string cross_validation_csv(const TrainingData& data, const CrossValidationReport& cv);

}  // namespace solspace
