#include "solspace/frugal/margin_gp.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "solspace/core/parallel.hpp"
#include "solspace/sampling/sampling.hpp"

namespace solspace {

namespace {

// How far x lies outside `focus`, in units of its widths (0 inside).
double distance_outside(std::span<const double> x, const Box& focus, const Box& space) {
  double s = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = focus.width(i) > 0.0 ? focus.width(i) : space.width(i);
    if (!(w > 0.0)) continue;
    const double out = std::max({0.0, focus.lower(i) - x[i], x[i] - focus.upper(i)}) / w;
    s += out * out;
  }
  return s;
}

struct PessimisticMargins {
  std::shared_ptr<const MarginGps> gps;
  double kappa = 2.0;
  std::vector<std::string> inputs, outputs;

  std::vector<std::string> input_names() const { return inputs; }
  std::vector<std::string> output_names() const { return outputs; }
  std::string name() const { return "GP margins"; }
  ThreadSafety thread_safety() const { return ThreadSafety::constant; }
  std::size_t preferred_batch_size() const { return 256; }
  void evaluate(const Matrix& designs, EvaluationBatch& out) const {
    Matrix mean, sd;
    gps->predict(designs, mean, sd);
    out.values = mean - kappa * sd;
  }
};

}  // namespace

Eigen::MatrixXd MarginGps::unit(const Matrix& designs) const {
  Eigen::MatrixXd u(designs.rows(), static_cast<Eigen::Index>(free_.size()));
  for (Eigen::Index k = 0; k < designs.rows(); ++k)
    for (std::size_t j = 0; j < free_.size(); ++j) {
      const std::size_t i = free_[j];
      u(k, static_cast<Eigen::Index>(j)) = (designs(k, static_cast<Eigen::Index>(i)) - space_.lower(i)) / space_.width(i);
    }
  return u;
}

MarginGps MarginGps::fit(const Problem& problem, const Box& space, const DesignArchive& archive,
                         const std::optional<Box>& focus, const MarginGpFit& options) {
  MarginGps m;
  m.space_ = space;
  for (std::size_t i = 0; i < space.dims(); ++i)
    if (space.width(i) > 0.0) m.free_.push_back(i);
  for (const auto& v : problem.variables) m.inputs_.push_back(v.name);
  for (const auto& r : problem.requirements) m.outputs_.push_back(r.id);
  const std::size_t q = problem.requirements.size();
  if (!options.reuse.empty() && options.reuse.size() != q)
    throw std::invalid_argument("MarginGps::fit: one set of hyperparameters per requirement");

  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < archive.size(); ++i)
    if (archive.design_class(i) != DesignClass::failed) rows.push_back(i);
  if (rows.size() < 2) throw std::invalid_argument("MarginGps::fit: fewer than 2 evaluated designs");
  if (focus && rows.size() > options.points) {
    // Nearest first; at equal distance (inside the box: 0) the designs that
    // are not good, then the newest, so that a violation just found always trains.
    std::vector<double> dist(archive.size(), 0.0);
    for (auto i : rows) dist[i] = distance_outside(archive.design(i), *focus, space);
    std::sort(rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) {
      if (dist[a] != dist[b]) return dist[a] < dist[b];
      if (archive.good(a) != archive.good(b)) return !archive.good(a);
      return a > b;
    });
    rows.resize(options.points);
    std::sort(rows.begin(), rows.end());
  }
  m.points_ = rows.size();
  const Eigen::MatrixXd X = m.unit(archive.designs(rows));

  m.gps_.resize(q);
  m.shift_.assign(q, 0.0);
  m.scale_.assign(q, 1.0);
  parallel_for(q, options.threads, [&](std::size_t r) {
    Eigen::VectorXd y(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t k = 0; k < rows.size(); ++k) y[static_cast<Eigen::Index>(k)] = archive.margins(rows[k])[r];
    // z-scores: the GP's hyperparameter bounds are for outputs of unit spread.
    const double mean = y.mean();
    const double sd = std::sqrt((y.array() - mean).square().mean());
    m.shift_[r] = mean;
    m.scale_[r] = sd > 0.0 ? sd : 1.0;
    y = (y.array() - mean) / m.scale_[r];
    if (!options.reuse.empty()) {
      m.gps_[r] = GaussianProcess::condition(options.gp.kernel, options.gp.mean, X, y, options.reuse[r]);
    } else {
      GpOptions o = options.gp;
      o.seed = derive_seed(options.gp.seed, r);
      m.gps_[r] = fit_gp(X, y, o).gp;
    }
  });
  return m;
}

std::vector<GpHyperparameters> MarginGps::hyperparameters() const {
  std::vector<GpHyperparameters> h;
  for (const auto& gp : gps_) h.push_back(gp.hyperparameters());
  return h;
}

void MarginGps::predict(const Matrix& designs, Matrix& mean, Matrix& sd) const {
  const Eigen::MatrixXd u = unit(designs);
  const auto n = designs.rows();
  mean.resize(n, static_cast<Eigen::Index>(gps_.size()));
  sd.resize(n, static_cast<Eigen::Index>(gps_.size()));
  Eigen::VectorXd mu, s;
  for (std::size_t r = 0; r < gps_.size(); ++r) {
    gps_[r].predict(u, mu, &s);
    mean.col(static_cast<Eigen::Index>(r)) = (shift_[r] + scale_[r] * mu.array()).matrix();
    sd.col(static_cast<Eigen::Index>(r)) = (scale_[r] * s.array()).matrix();
  }
}

Model MarginGps::pessimistic_model(std::shared_ptr<const MarginGps> gps, double kappa) {
  PessimisticMargins m;
  m.inputs = gps->inputs_;
  m.outputs = gps->outputs_;
  m.gps = std::move(gps);
  m.kappa = kappa;
  return Model(std::move(m));
}

Problem MarginGps::pessimistic_problem(const Problem& problem) const {
  Problem p;
  p.name = problem.name + " (GP margins)";
  p.variables = problem.variables;
  p.designs = problem.designs;
  p.constants = problem.constants;
  for (std::size_t r = 0; r < problem.requirements.size(); ++r) {
    const Requirement& original = problem.requirements[r];
    p.qois.push_back({original.id, "", "pessimistic GP margin of " + original.describe()});
    Requirement req;
    req.id = original.id;
    req.qoi = original.id;
    req.qoi_index = r;
    req.min = 0.0;
    req.scale = 1.0;
    req.group = original.group;
    p.requirements.push_back(req);
  }
  return p;
}

}  // namespace solspace
