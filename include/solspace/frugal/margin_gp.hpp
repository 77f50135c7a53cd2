#pragma once
// Gaussian processes of the requirement margins, fitted to true evaluations:
// the stand-in on which the frugal box mode grows and trims its box. One GP
// per requirement models the normalised margin (positive when the
// requirement holds) over the design space's unit cube; a failed evaluation
// has no margin and trains nothing.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "solspace/box/archive.hpp"
#include "solspace/core/box.hpp"
#include "solspace/core/matrix.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/models/model.hpp"
#include "solspace/surrogate/gp.hpp"

namespace solspace {

struct MarginGpFit {
  GpOptions gp;              // kernel, mean, hyperparameter search (the seed is derived per requirement)
  std::size_t points = 400;  // training points: the designs nearest the focus box
  unsigned threads = 1;      // requirements fit in parallel
  // Reuse these hyperparameters (one set per requirement) instead of
  // searching: one factorisation per requirement.
  std::vector<GpHyperparameters> reuse;
};

class MarginGps {
 public:
  // Fits one GP per requirement of `problem` on the archive's designs that
  // did not fail: all of them, or the `points` nearest `focus` when given
  // (distance outside the focus box in units of its widths; ties by row).
  // `space` is the design space (fixed variables collapsed: they are not inputs).
  static MarginGps fit(const Problem& problem, const Box& space, const DesignArchive& archive,
                       const std::optional<Box>& focus, const MarginGpFit& options);

  // The margins' GP means and standard deviations, designs x requirements.
  void predict(const Matrix& designs, Matrix& mean, Matrix& sd) const;
  std::size_t points() const { return points_; }
  std::vector<GpHyperparameters> hyperparameters() const;

  // The pessimistic margins mean - kappa x sd as a model (outputs named after
  // the requirements), and a problem that requires each of them to be >= 0:
  // a box certified on it is one the GPs are confident is good.
  static Model pessimistic_model(std::shared_ptr<const MarginGps> gps, double kappa);
  Problem pessimistic_problem(const Problem& problem) const;

 private:
  Box space_;
  std::vector<std::size_t> free_;  // the variables that are GP inputs (non-zero width in space_)
  std::vector<std::string> inputs_, outputs_;
  std::vector<GaussianProcess> gps_;
  std::vector<double> shift_, scale_;  // per requirement: margin = shift + scale x GP output
  std::size_t points_ = 0;

  Eigen::MatrixXd unit(const Matrix& designs) const;
};

}  // namespace solspace
