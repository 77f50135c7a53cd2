#include "solspace/core/evaluation.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace solspace {

void EvaluationBatch::resize(std::size_t n, std::size_t q) {
  values.setConstant(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(q),
                     std::numeric_limits<double>::quiet_NaN());
  status.assign(n, EvalStatus::ok);
  errors.assign(n, std::string());
}

void EvaluationBatch::fail(std::size_t i, std::string reason) {
  status[i] = EvalStatus::failed;
  errors[i] = reason.empty() ? std::string("evaluation failed") : std::move(reason);
  values.row(static_cast<Eigen::Index>(i)).setConstant(std::numeric_limits<double>::quiet_NaN());
}

std::size_t EvaluationBatch::failures() const {
  std::size_t n = 0;
  for (auto s : status) n += s == EvalStatus::failed;
  return n;
}

void EvaluationBatch::assign_rows(std::size_t first, const EvaluationBatch& part) {
  const auto rows = static_cast<Eigen::Index>(part.size());
  values.middleRows(static_cast<Eigen::Index>(first), rows) = part.values;
  for (std::size_t i = 0; i < part.size(); ++i) {
    status[first + i] = part.status[i];
    errors[first + i] = part.errors[i];
  }
}

void EvaluationBatch::fail_non_finite(const std::vector<std::string>& qoi_names) {
  for (std::size_t i = 0; i < size(); ++i) {
    if (!ok(i)) continue;
    for (Eigen::Index j = 0; j < values.cols(); ++j) {
      const double v = values(static_cast<Eigen::Index>(i), j);
      if (!std::isfinite(v)) {
        const std::string name = static_cast<std::size_t>(j) < qoi_names.size() ? qoi_names[j] : fmt::format("#{}", j);
        fail(i, fmt::format("QoI '{}' is {}", name, std::isnan(v) ? "NaN" : "infinite"));
        break;
      }
    }
  }
}

}  // namespace solspace
