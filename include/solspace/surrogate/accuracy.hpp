#pragma once
// How good a surrogate is: per QoI the RMSE, R^2 and maximum absolute error
// (in the QoI's unit), and the misclassification rate against the
// requirements: the share of designs whose good/bad class (every requirement
// holds / at least one is violated) the prediction gets wrong, overall and
// per requirement.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "solspace/core/matrix.hpp"
#include "solspace/core/problem.hpp"

namespace solspace {

struct QoiAccuracy {
  std::string name;
  double rmse = 0.0;
  double r2 = 0.0;         // 1 - SS_res / SS_tot; NaN when the true values are constant
  double max_error = 0.0;  // max |predicted - true|
  std::size_t rows = 0;
};

// One column of truth against one column of predictions.
QoiAccuracy qoi_accuracy(std::string name, const Eigen::Ref<const Eigen::VectorXd>& truth,
                         const Eigen::Ref<const Eigen::VectorXd>& predicted);

struct Misclassification {
  double rate = 0.0;                        // overall good/bad class
  std::size_t wrong = 0;                    // designs with the wrong class
  std::size_t false_good = 0;               // predicted good, truly bad (the dangerous kind)
  std::size_t false_bad = 0;                // predicted bad, truly good
  std::size_t rows = 0;
  std::vector<std::string> requirement_ids; // one entry per requirement, in order
  std::vector<double> requirement_rates;    // share of designs where that requirement's holds/violated is wrong
};

// `truth` and `predicted` are rows x outputs; each requirement's qoi_index
// refers to their columns. nullopt when there are no requirements.
std::optional<Misclassification> misclassification(const std::vector<Requirement>& requirements, const Matrix& truth,
                                                   const Matrix& predicted);

struct AccuracyReport {
  std::vector<QoiAccuracy> qois;
  std::optional<Misclassification> misclassification;
  std::size_t rows = 0;
};

AccuracyReport accuracy_report(const std::vector<std::string>& output_names, const std::vector<Requirement>& requirements,
                               const Matrix& truth, const Matrix& predicted);

}  // namespace solspace
