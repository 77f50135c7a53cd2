#include "solspace/surrogate/mlp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include <LBFGS.h>
#include <fmt/format.h>

#include "random.hpp"
#include "solspace/core/enum_names.hpp"

namespace solspace {

using surrogate_detail::derive_seed;
using surrogate_detail::Rng;

namespace {
constexpr EnumName<Activation> kActivations[] = {
    {Activation::tanh, "tanh"}, {Activation::relu, "relu"}, {Activation::sigmoid, "sigmoid"}};
constexpr EnumName<MlpSolver> kSolvers[] = {{MlpSolver::lbfgs, "lbfgs"}, {MlpSolver::adam, "adam"}};
}  // namespace

std::string_view to_string(Activation a) { return name_of(kActivations, a); }
std::optional<Activation> parse_activation(std::string_view name) { return value_of(kActivations, name); }
std::string activation_choices() { return enum_choices(kActivations); }
std::string_view to_string(MlpSolver s) { return name_of(kSolvers, s); }
std::optional<MlpSolver> parse_mlp_solver(std::string_view name) { return value_of(kSolvers, name); }
std::string mlp_solver_choices() { return enum_choices(kSolvers); }

bool MlpOptions::IsValid(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (hidden_layers.empty()) return fail("hidden_layers: at least one hidden layer is needed");
  for (int w : hidden_layers)
    if (w < 1 || w > 4096) return fail(fmt::format("hidden_layers: a width of {} is outside 1..4096", w));
  if (!(weight_decay >= 0.0) || !std::isfinite(weight_decay)) return fail("weight_decay must be >= 0");
  if (!(validation_fraction >= 0.0 && validation_fraction < 0.9)) return fail("validation_fraction must be in [0, 0.9)");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (patience < 1) return fail("patience must be >= 1");
  if (restarts < 1) return fail("restarts must be >= 1");
  if (!(learning_rate > 0.0)) return fail("learning_rate must be > 0");
  if (batch_size < 1) return fail("batch_size must be >= 1");
  return true;
}

std::string MlpOptions::describe() const {
  std::string layers;
  for (int w : hidden_layers) {
    if (!layers.empty()) layers += '-';
    layers += std::to_string(w);
  }
  std::string s = fmt::format("mlp {} {}, {}, weight decay {}, validation {}, max {} {}, patience {}, restarts {}",
                              to_string(activation), layers, to_string(solver), weight_decay, validation_fraction,
                              max_iterations, solver == MlpSolver::lbfgs ? "iterations" : "epochs", patience, restarts);
  if (solver == MlpSolver::adam) s += fmt::format(", learning rate {}, batch {}", learning_rate, batch_size);
  return s;
}

MlpNetwork::MlpNetwork(Activation activation, std::vector<Eigen::MatrixXd> weights, std::vector<Eigen::VectorXd> biases)
    : activation_(activation), weights_(std::move(weights)), biases_(std::move(biases)) {
  if (weights_.empty() || weights_.size() != biases_.size()) throw std::invalid_argument("MlpNetwork: one bias per layer");
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    if (weights_[l].rows() != biases_[l].size() || weights_[l].rows() < 1 || weights_[l].cols() < 1)
      throw std::invalid_argument(fmt::format("MlpNetwork: layer {} has {} weight rows but {} biases", l + 1,
                                              weights_[l].rows(), biases_[l].size()));
    if (l > 0 && weights_[l].cols() != weights_[l - 1].rows())
      throw std::invalid_argument(fmt::format("MlpNetwork: layer {} takes {} inputs but layer {} gives {}", l + 1,
                                              weights_[l].cols(), l, weights_[l - 1].rows()));
  }
  if (weights_.back().rows() != 1) throw std::invalid_argument("MlpNetwork: the last layer must have one output");
}

std::vector<int> MlpNetwork::layer_sizes() const {
  std::vector<int> s;
  if (weights_.empty()) return s;
  s.push_back(static_cast<int>(weights_.front().cols()));
  for (const auto& w : weights_) s.push_back(static_cast<int>(w.rows()));
  return s;
}

std::size_t MlpNetwork::parameters() const {
  std::size_t p = 0;
  for (std::size_t l = 0; l < weights_.size(); ++l) p += static_cast<std::size_t>(weights_[l].size() + biases_[l].size());
  return p;
}

namespace {

double activate(Activation a, double z) {
  switch (a) {
    case Activation::tanh: return std::tanh(z);
    case Activation::relu: return z > 0.0 ? z : 0.0;
    case Activation::sigmoid: return 1.0 / (1.0 + std::exp(-z));
  }
  return z;
}

}  // namespace

double MlpNetwork::predict(std::span<const double> x) const {
  if (static_cast<Eigen::Index>(x.size()) != inputs()) throw std::invalid_argument("MlpNetwork::predict: wrong input size");
  // Plain loops in a fixed order: the result for a design never depends on
  // vectorisation, alignment or the batch it belongs to.
  std::vector<double> a(x.begin(), x.end()), z;
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    const auto& W = weights_[l];
    const auto& b = biases_[l];
    const bool hidden = l + 1 < weights_.size();
    z.assign(static_cast<std::size_t>(W.rows()), 0.0);
    for (Eigen::Index i = 0; i < W.rows(); ++i) {
      double s = b[i];
      for (Eigen::Index j = 0; j < W.cols(); ++j) s += W(i, j) * a[static_cast<std::size_t>(j)];
      z[static_cast<std::size_t>(i)] = hidden ? activate(activation_, s) : s;
    }
    a.swap(z);
  }
  return a[0];
}

namespace {

// The network's parameters packed in one vector: per layer W (column-major), then b.
struct Layout {
  std::vector<int> sizes;
  std::vector<Eigen::Index> w_offset, b_offset;
  Eigen::Index total = 0;

  explicit Layout(std::vector<int> s) : sizes(std::move(s)) {
    for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
      w_offset.push_back(total);
      total += static_cast<Eigen::Index>(sizes[l + 1]) * sizes[l];
      b_offset.push_back(total);
      total += sizes[l + 1];
    }
  }
  std::size_t layers() const { return sizes.size() - 1; }
  Eigen::Map<const Eigen::MatrixXd> W(const Eigen::VectorXd& p, std::size_t l) const {
    return {p.data() + w_offset[l], sizes[l + 1], sizes[l]};
  }
  Eigen::Map<const Eigen::VectorXd> b(const Eigen::VectorXd& p, std::size_t l) const {
    return {p.data() + b_offset[l], sizes[l + 1]};
  }
  Eigen::Map<Eigen::MatrixXd> W(Eigen::VectorXd& p, std::size_t l) const { return {p.data() + w_offset[l], sizes[l + 1], sizes[l]}; }
  Eigen::Map<Eigen::VectorXd> b(Eigen::VectorXd& p, std::size_t l) const { return {p.data() + b_offset[l], sizes[l + 1]}; }
};

// Loss and gradient of the network on a batch (columns are points).
class Network {
 public:
  Network(const Layout& layout, Activation act, double decay) : layout_(layout), act_(act), decay_(decay) {}

  // Returns the loss; `grad` (optional) gets its gradient.
  double loss(const Eigen::VectorXd& p, const Eigen::MatrixXd& XT, const Eigen::RowVectorXd& y, Eigen::VectorXd* grad) {
    const std::size_t L = layout_.layers();
    const double n = static_cast<double>(XT.cols());
    A_.resize(L + 1);
    A_[0] = XT;
    for (std::size_t l = 0; l < L; ++l) {
      Eigen::MatrixXd Z = layout_.W(p, l) * A_[l];
      Z.colwise() += layout_.b(p, l);
      if (l + 1 < L) apply(Z);
      A_[l + 1] = std::move(Z);
    }
    const Eigen::RowVectorXd err = A_[L].row(0) - y;
    double penalty = 0.0;
    for (std::size_t l = 0; l < L; ++l) penalty += layout_.W(p, l).squaredNorm();
    const double value = 0.5 * err.squaredNorm() / n + 0.5 * decay_ * penalty;
    if (!grad) return value;

    grad->resize(layout_.total);
    Eigen::MatrixXd delta = err / n;
    for (std::size_t l = L; l-- > 0;) {
      layout_.W(*grad, l).noalias() = delta * A_[l].transpose();
      layout_.W(*grad, l) += decay_ * layout_.W(p, l);
      layout_.b(*grad, l) = delta.rowwise().sum();
      if (l == 0) break;
      Eigen::MatrixXd back = layout_.W(p, l).transpose() * delta;
      back.array() *= derivative(A_[l]).array();
      delta = std::move(back);
    }
    return value;
  }

  // Root mean squared error of the predictions (no penalty).
  double rmse(const Eigen::VectorXd& p, const Eigen::MatrixXd& XT, const Eigen::RowVectorXd& y) {
    const std::size_t L = layout_.layers();
    Eigen::MatrixXd A = XT;
    for (std::size_t l = 0; l < L; ++l) {
      Eigen::MatrixXd Z = layout_.W(p, l) * A;
      Z.colwise() += layout_.b(p, l);
      if (l + 1 < L) apply(Z);
      A = std::move(Z);
    }
    return std::sqrt((A.row(0) - y).squaredNorm() / static_cast<double>(y.size()));
  }

 private:
  void apply(Eigen::MatrixXd& Z) const {
    switch (act_) {
      case Activation::tanh: Z = Z.array().tanh().matrix(); break;
      case Activation::relu: Z = Z.cwiseMax(0.0); break;
      case Activation::sigmoid: Z = (1.0 / (1.0 + (-Z.array()).exp())).matrix(); break;
    }
  }
  // The activation's derivative, from its output.
  Eigen::MatrixXd derivative(const Eigen::MatrixXd& A) const {
    switch (act_) {
      case Activation::tanh: return (1.0 - A.array().square()).matrix();
      case Activation::relu: return (A.array() > 0.0).cast<double>().matrix();
      case Activation::sigmoid: return (A.array() * (1.0 - A.array())).matrix();
    }
    return A;
  }

  const Layout& layout_;
  Activation act_;
  double decay_;
  std::vector<Eigen::MatrixXd> A_;
};

Eigen::VectorXd initial_parameters(const Layout& layout, Activation act, Rng& rng) {
  Eigen::VectorXd p = Eigen::VectorXd::Zero(layout.total);
  for (std::size_t l = 0; l < layout.layers(); ++l) {
    const double fan_in = layout.sizes[l], fan_out = layout.sizes[l + 1];
    // Glorot for tanh and sigmoid, He for relu (both uniform).
    const double limit = act == Activation::relu ? std::sqrt(6.0 / fan_in) : std::sqrt(6.0 / (fan_in + fan_out));
    auto W = layout.W(p, l);
    for (Eigen::Index j = 0; j < W.cols(); ++j)
      for (Eigen::Index i = 0; i < W.rows(); ++i) W(i, j) = rng.uniform(-limit, limit);
  }
  // Inputs live in the unit cube: centre the first layer on its middle.
  layout.b(p, 0) = -0.5 * layout.W(p, 0).rowwise().sum();
  return p;
}

struct StopEarly {};

struct Run {
  Eigen::VectorXd best;
  double best_score = std::numeric_limits<double>::infinity();  // validation RMSE, or training loss without validation
  int iterations = 0;
  int evaluations = 0;
  bool stopped_early = false;
};

// Tracks the best parameters seen; signals when the validation error has not
// improved for `patience` checks.
class Monitor {
 public:
  Monitor(Network& net, const Eigen::MatrixXd* XvT, const Eigen::RowVectorXd* yv, int patience, Run& run)
      : net_(net), XvT_(XvT), yv_(yv), patience_(patience), run_(run) {}
  // Returns false when training should stop.
  bool check(const Eigen::VectorXd& p, double train_loss) {
    ++run_.evaluations;
    const double score = XvT_ ? net_.rmse(p, *XvT_, *yv_) : train_loss;
    if (std::isfinite(score) && score < run_.best_score) {
      run_.best_score = score;
      run_.best = p;
      since_best_ = 0;
      return true;
    }
    return !(XvT_ && ++since_best_ >= patience_);
  }

 private:
  Network& net_;
  const Eigen::MatrixXd* XvT_;
  const Eigen::RowVectorXd* yv_;
  int patience_;
  int since_best_ = 0;
  Run& run_;
};

void run_lbfgs(Network& net, const Eigen::MatrixXd& XT, const Eigen::RowVectorXd& y, Monitor& monitor,
               const MlpOptions& opt, Eigen::VectorXd p, Run& run) {
  LBFGSpp::LBFGSParam<double> param;
  param.epsilon = 1e-8;
  param.epsilon_rel = 0.0;
  param.max_linesearch = 40;
  param.linesearch = LBFGSpp::LBFGS_LINESEARCH_BACKTRACKING_STRONG_WOLFE;
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    const double v = net.loss(x, XT, y, &g);
    if (!monitor.check(x, v)) throw StopEarly{};
    return v;
  };
  // When the line search gives up (a flat or badly scaled stretch), start
  // again from the best point with a fresh curvature memory, within the
  // iteration budget (each iteration costs at least one evaluation).
  for (int attempt = 0; attempt < 8; ++attempt) {
    const int used = run.evaluations;
    param.max_iterations = opt.max_iterations - used;
    if (param.max_iterations < 1) return;
    LBFGSpp::LBFGSSolver<double, LBFGSpp::LineSearchNocedalWright> solver(param);
    const double before = run.best_score;
    double fx = 0.0;
    try {
      run.iterations += solver.minimize(f, p, fx);
      return;  // converged or out of iterations
    } catch (const StopEarly&) {
      run.stopped_early = true;
      return;
    } catch (const std::exception&) {
      if (!(run.best_score < before) && attempt > 0) return;  // no progress since the last restart
      p = run.best;
    }
  }
}

void run_adam(Network& net, const Eigen::MatrixXd& XT, const Eigen::RowVectorXd& y, Monitor& monitor,
              const MlpOptions& opt, Eigen::VectorXd p, Rng& rng, Run& run) {
  const double b1 = 0.9, b2 = 0.999, eps = 1e-8;
  const Eigen::Index n = XT.cols();
  const Eigen::Index batch = std::min<Eigen::Index>(opt.batch_size, n);
  Eigen::VectorXd m = Eigen::VectorXd::Zero(p.size()), v = Eigen::VectorXd::Zero(p.size()), g;
  double b1t = 1.0, b2t = 1.0;
  Eigen::MatrixXd Xb;
  Eigen::RowVectorXd yb;
  for (int epoch = 1; epoch <= opt.max_iterations; ++epoch) {
    const auto order = rng.permutation(static_cast<std::size_t>(n));
    for (Eigen::Index start = 0; start < n; start += batch) {
      const Eigen::Index size = std::min(batch, n - start);
      Xb.resize(XT.rows(), size);
      yb.resize(size);
      for (Eigen::Index k = 0; k < size; ++k) {
        const auto i = static_cast<Eigen::Index>(order[static_cast<std::size_t>(start + k)]);
        Xb.col(k) = XT.col(i);
        yb[k] = y[i];
      }
      net.loss(p, Xb, yb, &g);
      b1t *= b1;
      b2t *= b2;
      m = b1 * m + (1.0 - b1) * g;
      v = b2 * v + (1.0 - b2) * g.cwiseProduct(g);
      p.array() -= opt.learning_rate * (m.array() / (1.0 - b1t)) / ((v.array() / (1.0 - b2t)).sqrt() + eps);
    }
    run.iterations = epoch;
    if (!monitor.check(p, net.loss(p, XT, y, nullptr))) {
      run.stopped_early = true;
      return;
    }
  }
}

}  // namespace

MlpFit train_mlp(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const MlpOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("MlpOptions: " + why);
  if (X.rows() != y.size()) throw std::invalid_argument("train_mlp: X and y have different numbers of rows");
  const Eigen::Index n = X.rows();
  if (n < 2 || X.cols() < 1) throw std::invalid_argument("train_mlp: needs at least two rows and one input");

  // The validation split, the same for every restart so that they compare fairly.
  Rng split_rng(derive_seed(options.seed, 0x5011d));
  const auto order = split_rng.permutation(static_cast<std::size_t>(n));
  Eigen::Index n_val = static_cast<Eigen::Index>(std::llround(options.validation_fraction * static_cast<double>(n)));
  if (options.validation_fraction > 0.0) n_val = std::clamp<Eigen::Index>(n_val, 1, n - 2);
  else n_val = 0;
  const Eigen::Index n_train = n - n_val;
  Eigen::MatrixXd XT(X.cols(), n_train), XvT(X.cols(), n_val);
  Eigen::RowVectorXd yt(n_train), yv(n_val);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto i = static_cast<Eigen::Index>(order[static_cast<std::size_t>(k)]);
    if (k < n_val) {
      XvT.col(k) = X.row(i).transpose();
      yv[k] = y[i];
    } else {
      XT.col(k - n_val) = X.row(i).transpose();
      yt[k - n_val] = y[i];
    }
  }

  std::vector<int> sizes{static_cast<int>(X.cols())};
  sizes.insert(sizes.end(), options.hidden_layers.begin(), options.hidden_layers.end());
  sizes.push_back(1);
  const Layout layout(sizes);
  Network net(layout, options.activation, options.weight_decay);

  Run best;
  int winner = 0, evaluations = 0;
  for (int r = 0; r < options.restarts; ++r) {
    Rng rng(derive_seed(options.seed, static_cast<std::uint64_t>(r)));
    Eigen::VectorXd p = initial_parameters(layout, options.activation, rng);
    Run run;
    Monitor monitor(net, n_val ? &XvT : nullptr, n_val ? &yv : nullptr, options.patience, run);
    if (options.solver == MlpSolver::lbfgs) run_lbfgs(net, XT, yt, monitor, options, p, run);
    else run_adam(net, XT, yt, monitor, options, p, rng, run);
    evaluations += run.evaluations;
    if (run.best.size() == 0) continue;  // nothing finite was seen
    if (run.best_score < best.best_score) {
      best = std::move(run);
      winner = r;
    }
  }
  if (best.best.size() == 0) throw std::runtime_error("train_mlp: the loss was never finite");

  std::vector<Eigen::MatrixXd> W;
  std::vector<Eigen::VectorXd> b;
  for (std::size_t l = 0; l < layout.layers(); ++l) {
    W.emplace_back(layout.W(best.best, l));
    b.emplace_back(layout.b(best.best, l));
  }
  MlpFit fit{MlpNetwork(options.activation, std::move(W), std::move(b)), {}};
  fit.summary.restart = winner;
  fit.summary.iterations = best.iterations;
  fit.summary.evaluations = evaluations;
  fit.summary.train_rmse = net.rmse(best.best, XT, yt);
  fit.summary.validation_rmse = n_val ? net.rmse(best.best, XvT, yv) : std::numeric_limits<double>::quiet_NaN();
  fit.summary.stopped_early = best.stopped_early;
  return fit;
}

}  // namespace solspace
