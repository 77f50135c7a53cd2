#pragma once
// Sampling of the design space or any sub-box of it. Methods are an enum with
// string names (as in NLopt); every method takes a seed and is reproducible.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solspace/core/box.hpp"
#include "solspace/core/matrix.hpp"

namespace solspace {

enum class SamplingMethod {
  monte_carlo,      // "mc": independent uniform points
  latin_hypercube,  // "lhs": exactly one point in each of the n strata of every variable
  sobol,            // "sobol": Sobol' sequence with Owen (nested uniform) scrambling
  sobol_shift,      // "sobol-shift": Sobol' sequence with a random digital shift
  sobol_plain,      // "sobol-plain": the unrandomised sequence (seed unused), first point 0 skipped
};

std::string_view to_string(SamplingMethod m);
std::optional<SamplingMethod> sampling_method_from_string(std::string_view name);
std::vector<std::string> sampling_method_names();

// n points in the unit cube [0,1)^d, one per row.
Matrix sample_unit(SamplingMethod method, std::size_t dims, std::size_t n, std::uint64_t seed);
// n points in `box`, one per row.
Matrix sample_box(SamplingMethod method, const Box& box, std::size_t n, std::uint64_t seed);

// The L2-star discrepancy of points in the unit cube (Warnock's formula, O(n^2 d)).
double l2_star_discrepancy(const Matrix& unit_points);

// Derives independent seeds for sub-tasks from one user seed (splitmix64).
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

}  // namespace solspace
