#include "solspace/surrogate/accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace solspace {

QoiAccuracy qoi_accuracy(std::string name, const Eigen::Ref<const Eigen::VectorXd>& truth,
                         const Eigen::Ref<const Eigen::VectorXd>& predicted) {
  if (truth.size() != predicted.size()) throw std::invalid_argument("qoi_accuracy: sizes differ");
  QoiAccuracy a;
  a.name = std::move(name);
  a.rows = static_cast<std::size_t>(truth.size());
  if (truth.size() == 0) {
    a.rmse = a.r2 = a.max_error = std::numeric_limits<double>::quiet_NaN();
    return a;
  }
  const double n = static_cast<double>(truth.size());
  const double mean = truth.mean();
  double ss_res = 0.0, ss_tot = 0.0, worst = 0.0;
  for (Eigen::Index i = 0; i < truth.size(); ++i) {
    const double e = predicted[i] - truth[i];
    ss_res += e * e;
    ss_tot += (truth[i] - mean) * (truth[i] - mean);
    worst = std::max(worst, std::abs(e));
  }
  a.rmse = std::sqrt(ss_res / n);
  a.r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : std::numeric_limits<double>::quiet_NaN();
  a.max_error = worst;
  return a;
}

std::optional<Misclassification> misclassification(const std::vector<Requirement>& requirements, const Matrix& truth,
                                                   const Matrix& predicted) {
  if (requirements.empty()) return std::nullopt;
  if (truth.rows() != predicted.rows() || truth.cols() != predicted.cols())
    throw std::invalid_argument("misclassification: truth and predictions differ in shape");
  for (const auto& r : requirements)
    if (static_cast<Eigen::Index>(r.qoi_index) >= truth.cols())
      throw std::invalid_argument("misclassification: a requirement's QoI index is out of range");
  Misclassification m;
  m.rows = static_cast<std::size_t>(truth.rows());
  std::vector<std::size_t> wrong_per_requirement(requirements.size(), 0);
  for (Eigen::Index i = 0; i < truth.rows(); ++i) {
    bool good_true = true, good_pred = true;
    for (std::size_t r = 0; r < requirements.size(); ++r) {
      const auto col = static_cast<Eigen::Index>(requirements[r].qoi_index);
      const bool holds_true = requirements[r].holds(truth(i, col));
      const bool holds_pred = requirements[r].holds(predicted(i, col));
      good_true = good_true && holds_true;
      good_pred = good_pred && holds_pred;
      wrong_per_requirement[r] += holds_true != holds_pred;
    }
    if (good_true != good_pred) {
      ++m.wrong;
      if (good_pred) ++m.false_good;
      else ++m.false_bad;
    }
  }
  const double n = static_cast<double>(m.rows);
  m.rate = m.rows ? static_cast<double>(m.wrong) / n : std::numeric_limits<double>::quiet_NaN();
  for (std::size_t r = 0; r < requirements.size(); ++r) {
    m.requirement_ids.push_back(requirements[r].id.empty() ? requirements[r].qoi : requirements[r].id);
    m.requirement_rates.push_back(m.rows ? static_cast<double>(wrong_per_requirement[r]) / n
                                         : std::numeric_limits<double>::quiet_NaN());
  }
  return m;
}

AccuracyReport accuracy_report(const std::vector<std::string>& output_names, const std::vector<Requirement>& requirements,
                               const Matrix& truth, const Matrix& predicted) {
  if (truth.cols() != static_cast<Eigen::Index>(output_names.size()))
    throw std::invalid_argument("accuracy_report: one name per output column is needed");
  AccuracyReport report;
  report.rows = static_cast<std::size_t>(truth.rows());
  for (std::size_t j = 0; j < output_names.size(); ++j) {
    const auto c = static_cast<Eigen::Index>(j);
    report.qois.push_back(qoi_accuracy(output_names[j], truth.col(c), predicted.col(c)));
  }
  report.misclassification = misclassification(requirements, truth, predicted);
  return report;
}

}  // namespace solspace
