#include "solspace/box/archive.hpp"

namespace solspace {

std::size_t DesignArchive::add(const Matrix& designs, const EvaluationBatch& results, const ClassifiedBatch& classes) {
  const std::size_t first = size();
  for (Eigen::Index r = 0; r < designs.rows(); ++r) {
    const auto x = row_span(designs, r);
    designs_.insert(designs_.end(), x.begin(), x.end());
    for (std::size_t k = 0; k < requirements_; ++k) margins_.push_back(classes.margins(r, static_cast<Eigen::Index>(k)));
    worst_.push_back(classes.worst_margin[static_cast<std::size_t>(r)]);
    classes_.push_back(classes.classes[static_cast<std::size_t>(r)]);
    errors_.push_back(results.errors[static_cast<std::size_t>(r)]);
  }
  return first;
}

std::vector<std::size_t> DesignArchive::inside(const Box& box, std::size_t first) const {
  std::vector<std::size_t> idx;
  for (std::size_t i = first; i < size(); ++i)
    if (box.contains(design(i))) idx.push_back(i);
  return idx;
}

Matrix DesignArchive::designs(const std::vector<std::size_t>& indices) const {
  Matrix m(static_cast<Eigen::Index>(indices.size()), static_cast<Eigen::Index>(dims_));
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const auto x = design(indices[k]);
    std::copy(x.begin(), x.end(), m.data() + static_cast<std::ptrdiff_t>(k * dims_));
  }
  return m;
}

std::size_t evaluate_into(const Problem& problem, Evaluator& evaluator, const Matrix& designs, DesignArchive& archive) {
  const EvaluationBatch r = evaluator.evaluate(designs);
  return archive.add(designs, r, classify(problem, r));
}

}  // namespace solspace
