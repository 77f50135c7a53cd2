#pragma once
// Gaussian-process (kriging) regression for one QoI on normalised inputs.
//   y(x) = h(x)^T beta + Z(x),  Cov[Z(x), Z(x')] = s2 * (k(x, x') + nugget * [x == x'])
// with a constant (ordinary kriging) or linear (universal kriging) mean h,
// a squared-exponential or Matern 5/2 kernel k with one length scale per input
// (ARD), and a nugget relative to the process variance s2. beta and s2 are
// profiled out in closed form; the length scales and the nugget maximise the
// log-likelihood (NLopt L-BFGS with analytic gradients, multistart), on a
// random subset of at most `fit_points` rows. The final model is conditioned
// on every row with one Cholesky factorisation (Eigen).
//
// Prediction: the mean costs O(n d) per design. The standard deviation needs
// a triangular solve with the n x n Cholesky factor, O(n^2) per design; the
// factor is rebuilt lazily (once, thread-safe) after loading a model.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace solspace {

enum class GpKernel { squared_exponential, matern52 };
std::string_view to_string(GpKernel k);
std::optional<GpKernel> parse_gp_kernel(std::string_view name);  // "se"/"squared_exponential", "matern52"
std::string gp_kernel_choices();  // for messages: "squared_exponential or matern52 (or se)"

enum class GpMean { constant, linear };
std::string_view to_string(GpMean m);
std::optional<GpMean> parse_gp_mean(std::string_view name);
std::string gp_mean_choices();

struct GpOptions {
  GpKernel kernel = GpKernel::matern52;
  GpMean mean = GpMean::constant;
  double nugget = 1e-8;        // the fixed nugget, or the lower bound when fitted
  bool fit_nugget = true;
  double max_nugget = 0.1;
  double min_length_scale = 0.01;  // bounds on the unit cube
  double max_length_scale = 100.0;
  int starts = 3;              // multistart: the first from length 0.5, the others random
  int max_evaluations = 150;   // likelihood evaluations per start
  std::size_t fit_points = 500;  // hyperparameters from at most this many rows (0: all)
  std::uint64_t seed = 1;

  bool IsValid(std::string* why = nullptr) const;
  std::string describe() const;
};

struct GpHyperparameters {
  std::vector<double> length_scales;  // one per input, in normalised units
  double nugget = 1e-8;               // relative to the process variance
};

class GaussianProcess {
 public:
  GaussianProcess() = default;

  // Conditions on (X, y) with the given hyperparameters: estimates beta and s2
  // and factorises. When the factorisation fails the nugget is raised (x10)
  // until it succeeds; `nugget_raised()` then says so.
  static GaussianProcess condition(GpKernel kernel, GpMean mean, Eigen::MatrixXd X, const Eigen::VectorXd& y,
                                   GpHyperparameters hyper);
  // Rebuilds a conditioned GP from its stored state (a model file).
  // Throws std::invalid_argument when the shapes do not fit.
  static GaussianProcess restore(GpKernel kernel, GpMean mean, Eigen::MatrixXd X, GpHyperparameters hyper,
                                 Eigen::VectorXd beta, double variance, Eigen::VectorXd alpha);

  GpKernel kernel() const { return kernel_; }
  GpMean mean_function() const { return mean_; }
  Eigen::Index inputs() const { return X_.cols(); }
  Eigen::Index points() const { return X_.rows(); }
  const Eigen::MatrixXd& training_inputs() const { return X_; }
  const GpHyperparameters& hyperparameters() const { return hyper_; }
  const Eigen::VectorXd& beta() const { return beta_; }
  double variance() const { return variance_; }  // s2, the process variance
  const Eigen::VectorXd& alpha() const { return alpha_; }  // R^-1 (y - H beta)
  bool nugget_raised() const { return nugget_raised_; }

  // Rows of X are designs in normalised inputs. `sd` (optional) gets the
  // standard deviation of a new observation: s2 (1 + nugget - r^T R^-1 r)
  // plus the term for the estimated beta (universal kriging).
  void predict(const Eigen::MatrixXd& X, Eigen::VectorXd& mean, Eigen::VectorXd* sd = nullptr) const;

 private:
  const struct GpFactorCache& factor() const;
  double kernel_value(const double* a, const double* b) const;  // on inputs divided by the length scales

  GpKernel kernel_ = GpKernel::matern52;
  GpMean mean_ = GpMean::constant;
  Eigen::MatrixXd X_;        // normalised training inputs
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Xs_;  // divided by the length scales
  GpHyperparameters hyper_;
  Eigen::VectorXd beta_;
  double variance_ = 1.0;
  Eigen::VectorXd alpha_;
  bool nugget_raised_ = false;
  // The Cholesky factor and friends, built on first use of sd and shared by copies.
  std::shared_ptr<struct GpFactorCache> cache_;
};

struct GpSummary {
  double neg_log_likelihood = 0.0;  // per point, on the fitting subset, at the optimum
  int evaluations = 0;              // likelihood evaluations, all starts
  int best_start = 0;
  std::size_t fit_points = 0;
  bool nugget_raised = false;
};

struct GpFit {
  GaussianProcess gp;
  GpSummary summary;
};

// X: rows are points in normalised inputs; y: the (normalised) output.
// Throws std::invalid_argument for invalid options or shapes.
GpFit fit_gp(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const GpOptions& options);

// The concentrated negative log-likelihood per point and its gradient with
// respect to (log length scales..., log nugget) (the last entry only when
// `with_nugget`). Exposed for tests (gradient check against finite differences).
double gp_neg_log_likelihood(GpKernel kernel, GpMean mean, const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                             const Eigen::VectorXd& log_params, bool with_nugget, double fixed_nugget,
                             Eigen::VectorXd* gradient);

}  // namespace solspace
