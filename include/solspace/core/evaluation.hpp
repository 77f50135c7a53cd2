#pragma once
// The result of evaluating a batch of designs: one row of QoI values per
// design, or a failure with its reason. A failed design has NaN values and is
// never counted as good.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "solspace/core/matrix.hpp"

namespace solspace {

enum class EvalStatus : std::uint8_t { ok = 0, failed = 1 };

struct EvaluationBatch {
  Matrix values;                   // designs x QoIs
  std::vector<EvalStatus> status;  // one per design
  std::vector<std::string> errors; // the reason, empty when ok

  // n designs, q QoIs; every design ok with NaN values until the model writes them.
  void resize(std::size_t n, std::size_t q);
  std::size_t size() const { return status.size(); }
  bool ok(std::size_t i) const { return status[i] == EvalStatus::ok; }
  void fail(std::size_t i, std::string reason);
  std::size_t failures() const;
  // Copies rows [0, part.size()) of `part` into rows [first, first + part.size()).
  void assign_rows(std::size_t first, const EvaluationBatch& part);
  // Marks every ok design whose values are not all finite as failed.
  void fail_non_finite(const std::vector<std::string>& qoi_names);
};

}  // namespace solspace
