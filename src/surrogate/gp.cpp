#include "solspace/surrogate/gp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <fmt/format.h>
#include <nlopt.hpp>

#include "random.hpp"
#include "solspace/core/enum_names.hpp"

namespace solspace {

using surrogate_detail::derive_seed;
using surrogate_detail::Rng;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

namespace {
constexpr EnumName<GpKernel> kKernels[] = {{GpKernel::squared_exponential, "squared_exponential"},
                                           {GpKernel::matern52, "matern52"},
                                           {GpKernel::squared_exponential, "se"}};
constexpr EnumName<GpMean> kMeans[] = {{GpMean::constant, "constant"}, {GpMean::linear, "linear"}};
}  // namespace

std::string_view to_string(GpKernel k) { return name_of(kKernels, k); }
std::optional<GpKernel> parse_gp_kernel(std::string_view name) { return value_of(kKernels, name); }
std::string gp_kernel_choices() { return enum_choices(kKernels) + " (or se)"; }
std::string_view to_string(GpMean m) { return name_of(kMeans, m); }
std::optional<GpMean> parse_gp_mean(std::string_view name) { return value_of(kMeans, name); }
std::string gp_mean_choices() { return enum_choices(kMeans); }

bool GpOptions::IsValid(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (!(nugget > 0.0 && nugget < 1.0)) return fail("nugget must be in (0, 1)");
  if (fit_nugget && !(max_nugget > nugget && max_nugget <= 1.0)) return fail("max_nugget must be in (nugget, 1]");
  if (!(min_length_scale > 0.0 && max_length_scale > min_length_scale && std::isfinite(max_length_scale)))
    return fail("length-scale bounds must satisfy 0 < min_length_scale < max_length_scale");
  if (starts < 1) return fail("starts must be >= 1");
  if (max_evaluations < 1) return fail("max_evaluations must be >= 1");
  if (fit_points != 0 && fit_points < 10) return fail("fit_points must be 0 (all) or >= 10");
  return true;
}

std::string GpOptions::describe() const {
  return fmt::format("gp {} kernel, {} mean, nugget {}{}, length scales [{}, {}], {} starts x {} evaluations, fit on {} points",
                     to_string(kernel), to_string(mean), fit_nugget ? "fitted from " : "", nugget, min_length_scale,
                     max_length_scale, starts, max_evaluations, fit_points ? std::to_string(fit_points) : "all");
}

namespace {

// Kernel of two points already divided by the length scales. The loop order
// is fixed so that the value never depends on vectorisation.
inline double kernel_at(GpKernel kernel, const double* a, const double* b, Eigen::Index d) {
  double s = 0.0;
  for (Eigen::Index k = 0; k < d; ++k) {
    const double t = a[k] - b[k];
    s += t * t;
  }
  if (kernel == GpKernel::squared_exponential) return std::exp(-0.5 * s);
  const double r = std::sqrt(5.0 * s);
  return (1.0 + r + r * r / 3.0) * std::exp(-r);
}

// d k / d log(length scale k) = factor * (scaled difference k)^2.
inline double gradient_factor(GpKernel kernel, double s_value, double kernel_value) {
  if (kernel == GpKernel::squared_exponential) return kernel_value;
  const double r = std::sqrt(5.0 * s_value);
  return 5.0 / 3.0 * (1.0 + r) * std::exp(-r);
}

RowMatrix scaled_inputs(const Eigen::MatrixXd& X, const std::vector<double>& length_scales) {
  RowMatrix Xs(X.rows(), X.cols());
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (Eigen::Index k = 0; k < X.cols(); ++k) Xs(i, k) = X(i, k) / length_scales[static_cast<std::size_t>(k)];
  return Xs;
}

Eigen::MatrixXd correlation(GpKernel kernel, const RowMatrix& Xs, double nugget) {
  const Eigen::Index n = Xs.rows(), d = Xs.cols();
  Eigen::MatrixXd R(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    R(j, j) = 1.0 + nugget;
    for (Eigen::Index i = j + 1; i < n; ++i) R(i, j) = R(j, i) = kernel_at(kernel, Xs.row(i).data(), Xs.row(j).data(), d);
  }
  return R;
}

Eigen::Index mean_terms(GpMean mean, Eigen::Index d) { return mean == GpMean::constant ? 1 : d + 1; }

Eigen::MatrixXd design_matrix(GpMean mean, const Eigen::MatrixXd& X) {
  Eigen::MatrixXd H(X.rows(), mean_terms(mean, X.cols()));
  H.col(0).setOnes();
  if (mean == GpMean::linear) H.rightCols(X.cols()) = X;
  return H;
}

double variance_floor(const Eigen::VectorXd& y) { return 1e-12 * std::max(1e-300, y.squaredNorm() / static_cast<double>(y.size())); }

}  // namespace

// The Cholesky factor L of R + nugget I (column-major: forward substitution
// runs down its columns), F = L^-1 H and the factorised F^T F.
struct GpFactorCache {
  std::once_flag once;
  Eigen::MatrixXd L;
  Eigen::MatrixXd F;
  Eigen::LLT<Eigen::MatrixXd> FtF;
};

namespace {

// Factorises R + nugget I; false when it is not numerically positive definite.
bool factorise(GpKernel kernel, GpMean mean, const Eigen::MatrixXd& X, const RowMatrix& Xs, double nugget,
               GpFactorCache& cache) {
  Eigen::LLT<Eigen::MatrixXd> llt(correlation(kernel, Xs, nugget));
  if (llt.info() != Eigen::Success) return false;
  cache.L = llt.matrixL();
  cache.F = llt.matrixL().solve(design_matrix(mean, X));
  cache.FtF.compute(cache.F.transpose() * cache.F);
  return cache.FtF.info() == Eigen::Success;
}

}  // namespace

double GaussianProcess::kernel_value(const double* a, const double* b) const { return kernel_at(kernel_, a, b, Xs_.cols()); }

GaussianProcess GaussianProcess::condition(GpKernel kernel, GpMean mean, Eigen::MatrixXd X, const Eigen::VectorXd& y,
                                           GpHyperparameters hyper) {
  if (X.rows() != y.size()) throw std::invalid_argument("GaussianProcess::condition: X and y have different numbers of rows");
  if (static_cast<Eigen::Index>(hyper.length_scales.size()) != X.cols())
    throw std::invalid_argument("GaussianProcess::condition: one length scale per input is needed");
  if (X.rows() < mean_terms(mean, X.cols()) + 1)
    throw std::invalid_argument("GaussianProcess::condition: too few points for the mean function");
  GaussianProcess gp;
  gp.kernel_ = kernel;
  gp.mean_ = mean;
  gp.X_ = std::move(X);
  gp.Xs_ = scaled_inputs(gp.X_, hyper.length_scales);
  gp.cache_ = std::make_shared<GpFactorCache>();
  // Raise the nugget until the factorisation succeeds (near-duplicate points).
  int raised = 0;
  while (!factorise(kernel, mean, gp.X_, gp.Xs_, hyper.nugget, *gp.cache_)) {
    if (++raised > 12) throw std::runtime_error("GaussianProcess: the correlation matrix is not positive definite even with a nugget of " + std::to_string(hyper.nugget));
    hyper.nugget = std::min(1.0, std::max(1e-12, hyper.nugget * 10.0));
  }
  gp.nugget_raised_ = raised > 0;
  gp.hyper_ = std::move(hyper);
  const auto& c = *gp.cache_;
  std::call_once(gp.cache_->once, [] {});  // the factor is already there
  const Eigen::VectorXd z = c.L.triangularView<Eigen::Lower>().solve(y);
  gp.beta_ = c.FtF.solve(c.F.transpose() * z);
  const Eigen::VectorXd e = z - c.F * gp.beta_;
  gp.variance_ = std::max(e.squaredNorm() / static_cast<double>(y.size()), variance_floor(y));
  gp.alpha_ = c.L.transpose().triangularView<Eigen::Upper>().solve(e);
  return gp;
}

GaussianProcess GaussianProcess::restore(GpKernel kernel, GpMean mean, Eigen::MatrixXd X, GpHyperparameters hyper,
                                         Eigen::VectorXd beta, double variance, Eigen::VectorXd alpha) {
  if (static_cast<Eigen::Index>(hyper.length_scales.size()) != X.cols())
    throw std::invalid_argument(fmt::format("{} length scales for {} inputs", hyper.length_scales.size(), X.cols()));
  if (alpha.size() != X.rows())
    throw std::invalid_argument(fmt::format("{} weights (alpha) for {} training points", alpha.size(), X.rows()));
  if (beta.size() != mean_terms(mean, X.cols()))
    throw std::invalid_argument(fmt::format("{} mean coefficients (beta) where the {} mean needs {}", beta.size(),
                                            to_string(mean), mean_terms(mean, X.cols())));
  for (double l : hyper.length_scales)
    if (!(l > 0.0) || !std::isfinite(l)) throw std::invalid_argument("length scales must be positive");
  if (!(hyper.nugget > 0.0 && hyper.nugget <= 1.0)) throw std::invalid_argument("the nugget must be in (0, 1]");
  if (!(variance > 0.0) || !std::isfinite(variance)) throw std::invalid_argument("the variance must be positive");
  GaussianProcess gp;
  gp.kernel_ = kernel;
  gp.mean_ = mean;
  gp.X_ = std::move(X);
  gp.Xs_ = scaled_inputs(gp.X_, hyper.length_scales);
  gp.hyper_ = std::move(hyper);
  gp.beta_ = std::move(beta);
  gp.variance_ = variance;
  gp.alpha_ = std::move(alpha);
  gp.cache_ = std::make_shared<GpFactorCache>();
  return gp;
}

const GpFactorCache& GaussianProcess::factor() const {
  std::call_once(cache_->once, [this] {
    if (!factorise(kernel_, mean_, X_, Xs_, hyper_.nugget, *cache_))
      throw std::runtime_error("GaussianProcess: the stored correlation matrix is not positive definite");
  });
  return *cache_;
}

void GaussianProcess::predict(const Eigen::MatrixXd& X, Eigen::VectorXd& mean, Eigen::VectorXd* sd) const {
  if (!cache_) throw std::logic_error("GaussianProcess::predict: not conditioned");
  if (X.cols() != inputs()) throw std::invalid_argument("GaussianProcess::predict: wrong number of inputs");
  const Eigen::Index m = X.rows(), n = points(), d = inputs(), p = beta_.size();
  mean.resize(m);
  if (sd) sd->resize(m);
  const GpFactorCache* c = sd ? &factor() : nullptr;

  // Designs go in blocks; every loop below runs over the training points in a
  // fixed order for each design, so a design's result does not depend on the
  // block it is in (the inner loops over designs only vectorise).
  // The block size changes the speed only (each block streams the factor
  // once), never a design's arithmetic.
  constexpr Eigen::Index block = 32;
  RowMatrix r, V;  // row i: training point i; column k: design k
  std::vector<double> xs(static_cast<std::size_t>(block * d)), acc(block);
  for (Eigen::Index first = 0; first < m; first += block) {
    // Rows of r and V hold exactly b designs, so that a single design reads
    // contiguous memory; the arithmetic per design is the same for any b.
    const Eigen::Index b = std::min(block, m - first);
    r.resize(n, b);
    for (Eigen::Index k = 0; k < b; ++k)
      for (Eigen::Index j = 0; j < d; ++j)
        xs[static_cast<std::size_t>(k * d + j)] = X(first + k, j) / hyper_.length_scales[static_cast<std::size_t>(j)];
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index k = 0; k < b; ++k) r(i, k) = kernel_value(Xs_.row(i).data(), &xs[static_cast<std::size_t>(k * d)]);

    for (Eigen::Index k = 0; k < b; ++k) {
      double trend = beta_[0];
      if (mean_ == GpMean::linear)
        for (Eigen::Index j = 0; j < d; ++j) trend += X(first + k, j) * beta_[j + 1];
      acc[static_cast<std::size_t>(k)] = trend;
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      const double a = alpha_[i];
      for (Eigen::Index k = 0; k < b; ++k) acc[static_cast<std::size_t>(k)] += r(i, k) * a;
    }
    for (Eigen::Index k = 0; k < b; ++k) mean[first + k] = acc[static_cast<std::size_t>(k)];
    if (!sd) continue;

    // Forward substitution L V = r down the columns of L: V(i, k) starts at
    // r(i, k) and has L(i, j) V(j, k) subtracted for j = 0, 1, ... in turn,
    // then is divided by L(i, i), the same operations in the same order as a
    // row-by-row solve, but the inner loop runs over independent rows and
    // vectorises even for a single design.
    V = r;
    if (b == 1) {  // one design: the loop over rows vectorises
      double* v = V.data();
      for (Eigen::Index j = 0; j < n; ++j) {
        const double* Lj = c->L.col(j).data();
        const double vj = v[j] / Lj[j];
        v[j] = vj;
        for (Eigen::Index i = j + 1; i < n; ++i) v[i] -= Lj[i] * vj;
      }
    } else {  // a block: the loop over designs vectorises
      for (Eigen::Index j = 0; j < n; ++j) {
        const double* Lj = c->L.col(j).data();
        double* Vj = V.row(j).data();
        for (Eigen::Index k = 0; k < b; ++k) Vj[k] /= Lj[j];
        for (Eigen::Index i = j + 1; i < n; ++i) {
          const double l = Lj[i];
          double* Vi = V.row(i).data();
          for (Eigen::Index k = 0; k < b; ++k) Vi[k] -= l * Vj[k];
        }
      }
    }
    for (Eigen::Index k = 0; k < b; ++k) {
      double vv = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) vv += V(i, k) * V(i, k);
      Eigen::VectorXd u(p);
      for (Eigen::Index t = 0; t < p; ++t) {
        double s = t == 0 ? 1.0 : X(first + k, t - 1);
        for (Eigen::Index i = 0; i < n; ++i) s -= c->F(i, t) * V(i, k);
        u[t] = s;
      }
      const double trend_term = u.dot(c->FtF.solve(u));
      const double var = variance_ * (1.0 + hyper_.nugget - vv + trend_term);
      (*sd)[first + k] = std::sqrt(std::max(0.0, var));
    }
  }
}

double gp_neg_log_likelihood(GpKernel kernel, GpMean mean, const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                             const Eigen::VectorXd& log_params, bool with_nugget, double fixed_nugget,
                             Eigen::VectorXd* gradient) {
  const Eigen::Index n = X.rows(), d = X.cols();
  constexpr double penalty = 1e10;
  std::vector<double> ls(static_cast<std::size_t>(d));
  for (Eigen::Index k = 0; k < d; ++k) ls[static_cast<std::size_t>(k)] = std::exp(log_params[k]);
  const double nugget = with_nugget ? std::exp(log_params[d]) : fixed_nugget;
  if (gradient) gradient->setZero(log_params.size());

  const RowMatrix Xs = scaled_inputs(X, ls);
  Eigen::LLT<Eigen::MatrixXd> llt(correlation(kernel, Xs, nugget));
  if (llt.info() != Eigen::Success) return penalty;
  const Eigen::MatrixXd F = llt.matrixL().solve(design_matrix(mean, X));
  const Eigen::VectorXd z = llt.matrixL().solve(y);
  Eigen::LLT<Eigen::MatrixXd> ftf(F.transpose() * F);
  if (ftf.info() != Eigen::Success) return penalty;
  const Eigen::VectorXd beta = ftf.solve(F.transpose() * z);
  const Eigen::VectorXd e = z - F * beta;
  const double s2 = std::max(e.squaredNorm() / static_cast<double>(n), variance_floor(y));
  double logdet = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) logdet += std::log(llt.matrixLLT()(i, i));
  logdet *= 2.0;
  const double nll = 0.5 * (std::log(s2) + logdet / static_cast<double>(n) + std::log(2.0 * std::numbers::pi) + 1.0);
  if (!gradient) return nll;

  // d nll / d theta = 1/(2n) sum_ij W_ij dR_ij/dtheta, W = R^-1 - alpha alpha^T / s2.
  const Eigen::VectorXd alpha = llt.matrixU().solve(e);
  Eigen::MatrixXd W = llt.solve(Eigen::MatrixXd::Identity(n, n));
  W.noalias() -= (alpha / s2) * alpha.transpose();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(d);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* xj = Xs.row(j).data();
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const double* xi = Xs.row(i).data();
      double s = 0.0;
      for (Eigen::Index k = 0; k < d; ++k) s += (xi[k] - xj[k]) * (xi[k] - xj[k]);
      const double kv = kernel == GpKernel::squared_exponential ? std::exp(-0.5 * s) : 0.0;
      const double w = 2.0 * W(i, j) * gradient_factor(kernel, s, kv);
      for (Eigen::Index k = 0; k < d; ++k) g[k] += w * (xi[k] - xj[k]) * (xi[k] - xj[k]);
    }
  }
  const double scale = 0.5 / static_cast<double>(n);
  gradient->head(d) = scale * g;
  if (with_nugget) (*gradient)[d] = scale * nugget * W.trace();
  return nll;
}

namespace {

struct Objective {
  GpKernel kernel;
  GpMean mean;
  const Eigen::MatrixXd* X;
  const Eigen::VectorXd* y;
  bool with_nugget;
  double fixed_nugget;
  int evaluations = 0;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
};

double objective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto& o = *static_cast<Objective*>(data);
  ++o.evaluations;
  const Eigen::Map<const Eigen::VectorXd> p(x.data(), static_cast<Eigen::Index>(x.size()));
  Eigen::VectorXd g;
  const double v = gp_neg_log_likelihood(o.kernel, o.mean, *o.X, *o.y, p, o.with_nugget, o.fixed_nugget,
                                         grad.empty() ? nullptr : &g);
  if (!grad.empty()) std::copy(g.data(), g.data() + g.size(), grad.begin());
  if (v < o.best) {
    o.best = v;
    o.best_x = x;
  }
  return v;
}

}  // namespace

GpFit fit_gp(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const GpOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("GpOptions: " + why);
  if (X.rows() != y.size()) throw std::invalid_argument("fit_gp: X and y have different numbers of rows");
  const Eigen::Index n = X.rows(), d = X.cols();
  if (d < 1 || n < mean_terms(options.mean, d) + 2) throw std::invalid_argument("fit_gp: too few points for the mean function");

  // The hyperparameters come from a random subset when there are many points:
  // the likelihood and its gradient cost O(n^3) per evaluation.
  Eigen::MatrixXd Xf = X;
  Eigen::VectorXd yf = y;
  if (options.fit_points && static_cast<std::size_t>(n) > options.fit_points) {
    Rng rng(derive_seed(options.seed, 0xf17));
    auto order = rng.permutation(static_cast<std::size_t>(n));
    order.resize(options.fit_points);
    std::sort(order.begin(), order.end());
    Xf.resize(static_cast<Eigen::Index>(order.size()), d);
    yf.resize(static_cast<Eigen::Index>(order.size()));
    for (std::size_t k = 0; k < order.size(); ++k) {
      Xf.row(static_cast<Eigen::Index>(k)) = X.row(static_cast<Eigen::Index>(order[k]));
      yf[static_cast<Eigen::Index>(k)] = y[static_cast<Eigen::Index>(order[k])];
    }
  }

  const bool with_nugget = options.fit_nugget;
  const auto dim = static_cast<unsigned>(d + (with_nugget ? 1 : 0));
  std::vector<double> lo(dim, std::log(options.min_length_scale)), hi(dim, std::log(options.max_length_scale));
  if (with_nugget) {
    lo[dim - 1] = std::log(options.nugget);
    hi[dim - 1] = std::log(options.max_nugget);
  }
  Objective obj{options.kernel, options.mean, &Xf, &yf, with_nugget, options.nugget, 0, std::numeric_limits<double>::infinity(), {}};
  Rng rng(derive_seed(options.seed, 0x57a7));
  GpSummary summary;
  summary.fit_points = static_cast<std::size_t>(Xf.rows());
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
  for (int s = 0; s < options.starts; ++s) {
    std::vector<double> x0(dim);
    for (unsigned k = 0; k < static_cast<unsigned>(d); ++k)
      x0[k] = s == 0 ? std::log(0.5) : rng.uniform(std::log(0.1), std::log(3.0));
    if (with_nugget) x0[dim - 1] = s == 0 ? std::log(1e-4) : rng.uniform(std::log(options.nugget), std::log(1e-2));
    for (unsigned k = 0; k < dim; ++k) x0[k] = std::clamp(x0[k], lo[k], hi[k]);

    nlopt::opt opt(nlopt::LD_LBFGS, dim);
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(objective, &obj);
    opt.set_maxeval(options.max_evaluations);
    opt.set_ftol_rel(1e-9);
    opt.set_xtol_rel(1e-6);
    obj.best = std::numeric_limits<double>::infinity();
    obj.best_x.clear();
    double f = 0.0;
    try {
      opt.optimize(x0, f);
    } catch (const std::exception&) {
      // Round-off or a failed line search: the best point seen is kept below.
    }
    if (!obj.best_x.empty() && obj.best < best) {
      best = obj.best;
      best_x = obj.best_x;
      summary.best_start = s;
    }
  }
  summary.evaluations = obj.evaluations;
  if (best_x.empty() || !(best < 1e9)) throw std::runtime_error("fit_gp: the likelihood could not be evaluated at any start");
  summary.neg_log_likelihood = best;

  GpHyperparameters hyper;
  for (Eigen::Index k = 0; k < d; ++k) hyper.length_scales.push_back(std::exp(best_x[static_cast<std::size_t>(k)]));
  hyper.nugget = with_nugget ? std::exp(best_x[dim - 1]) : options.nugget;
  GpFit fit{GaussianProcess::condition(options.kernel, options.mean, X, y, std::move(hyper)), summary};
  fit.summary.nugget_raised = fit.gp.nugget_raised();
  return fit;
}

}  // namespace solspace
