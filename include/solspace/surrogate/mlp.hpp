#pragma once
// A multilayer perceptron for one QoI: normalised inputs -> hidden layers with
// one activation -> one linear output (a z-scored QoI). Trained full-batch with
// L-BFGS (LBFGS++) or with mini-batch Adam, with weight decay and early
// stopping on a validation split. Training is seeded and deterministic; so is
// prediction, one design at a time, so that a design's value never depends on
// the batch it arrives in (and hence not on the thread count).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace solspace {

enum class Activation { tanh, relu, sigmoid };
std::string_view to_string(Activation a);
std::optional<Activation> parse_activation(std::string_view name);
std::string activation_choices();  // for messages: "tanh, relu or sigmoid"

enum class MlpSolver { lbfgs, adam };
std::string_view to_string(MlpSolver s);
std::optional<MlpSolver> parse_mlp_solver(std::string_view name);
std::string mlp_solver_choices();

struct MlpOptions {
  std::vector<int> hidden_layers{32, 32};
  Activation activation = Activation::tanh;
  MlpSolver solver = MlpSolver::lbfgs;
  // Loss = mean squared error / 2 + weight_decay / 2 * sum of squared weights
  // (biases are not penalised), on z-scored outputs.
  double weight_decay = 1e-5;
  // Share of the rows held out for early stopping; 0 trains on all rows and
  // stops on max_iterations only.
  double validation_fraction = 0.15;
  int max_iterations = 4000;    // L-BFGS iterations, or Adam epochs
  // Stop after this many loss evaluations (L-BFGS) or epochs (Adam) without a
  // better validation error; the best weights seen are kept.
  int patience = 300;
  int restarts = 2;             // independent initialisations; the best on validation wins
  double learning_rate = 1e-3;  // Adam
  int batch_size = 32;          // Adam
  std::uint64_t seed = 1;

  bool IsValid(std::string* why = nullptr) const;
  std::string describe() const;  // "tanh 32-32, lbfgs, weight decay 1e-05, ..."
};

class MlpNetwork {
 public:
  MlpNetwork() = default;
  // weights[l] is sizes[l+1] x sizes[l]; the last layer has one output.
  // Throws std::invalid_argument when the shapes do not fit.
  MlpNetwork(Activation activation, std::vector<Eigen::MatrixXd> weights, std::vector<Eigen::VectorXd> biases);

  Eigen::Index inputs() const { return weights_.empty() ? 0 : weights_.front().cols(); }
  Activation activation() const { return activation_; }
  const std::vector<Eigen::MatrixXd>& weights() const { return weights_; }
  const std::vector<Eigen::VectorXd>& biases() const { return biases_; }
  std::vector<int> layer_sizes() const;  // inputs, hidden..., 1
  std::size_t parameters() const;

  // One design in normalised inputs -> the normalised output.
  double predict(std::span<const double> x) const;

 private:
  Activation activation_ = Activation::tanh;
  std::vector<Eigen::MatrixXd> weights_;
  std::vector<Eigen::VectorXd> biases_;
};

struct MlpSummary {
  int restart = 0;             // the winning initialisation
  int iterations = 0;          // of the winner: Adam epochs, or L-BFGS iterations of the runs that ended normally
  int evaluations = 0;         // loss evaluations, all restarts
  double train_rmse = 0.0;     // on the normalised output
  double validation_rmse = 0.0;  // NaN when there is no validation split
  bool stopped_early = false;
};

struct MlpFit {
  MlpNetwork network;
  MlpSummary summary;
};

// X: rows are points in normalised inputs; y: the normalised output.
// Throws std::invalid_argument for invalid options or shapes.
MlpFit train_mlp(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const MlpOptions& options);

}  // namespace solspace
