#include "solspace/sampling/sampling.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include <boost/random/sobol.hpp>
#include <fmt/format.h>

#include "solspace/core/enum_names.hpp"
#include "solspace/core/toml_reader.hpp"

namespace solspace {
namespace {

constexpr double kTwoPow53Inv = 1.0 / 9007199254740992.0;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double to_unit(std::uint64_t bits) { return static_cast<double>(bits >> 11) * kTwoPow53Inv; }

constexpr EnumName<SamplingMethod> kMethods[] = {
    {SamplingMethod::monte_carlo, "mc"},
    {SamplingMethod::latin_hypercube, "lhs"},
    {SamplingMethod::sobol, "sobol"},
    {SamplingMethod::sobol_shift, "sobol-shift"},
    {SamplingMethod::sobol_plain, "sobol-plain"},
};

Matrix monte_carlo(std::size_t d, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Matrix x(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(d));
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = to_unit(rng());
  return x;
}

Matrix latin_hypercube(std::size_t d, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Matrix x(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(d));
  std::vector<std::size_t> perm(n);
  // Keep points strictly inside their stratum, so that mapping into a box and
  // back never moves a point across a stratum boundary through rounding.
  constexpr double margin = 1e-6;
  for (std::size_t j = 0; j < d; ++j) {
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    std::shuffle(perm.begin(), perm.end(), rng);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = margin + (1.0 - 2.0 * margin) * to_unit(rng());
      x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          (static_cast<double>(perm[i]) + u) / static_cast<double>(n);
    }
  }
  return x;
}

// Owen's nested uniform scrambling of the top 64 bits: bit b is flipped by a
// random bit that depends on the seed, the dimension and all higher bits.
std::uint64_t owen_scramble(std::uint64_t v, std::uint64_t dim_seed) {
  std::uint64_t out = 0;
  std::uint64_t prefix = 1;  // leading 1 marks the prefix length
  for (int b = 63; b >= 11; --b) {  // 53 bits reach the double's mantissa
    const std::uint64_t bit = (v >> b) & 1U;
    const std::uint64_t flip = splitmix64(dim_seed ^ splitmix64(prefix)) & 1U;
    out |= (bit ^ flip) << b;
    prefix = (prefix << 1) | bit;
  }
  return out;
}

Matrix sobol(std::size_t d, std::size_t n, std::uint64_t seed, SamplingMethod method) {
  // A copy: boost declares the limit without a definition, so it must not be bound to a reference.
  constexpr std::size_t max_dims = boost::random::detail::qrng_tables::sobol::max_dimension;
  if (d > max_dims) throw std::invalid_argument(fmt::format("Sobol: at most {} dimensions", max_dims));
  boost::random::sobol eng(d);
  // boost's first vector is the second Sobol' point; the point 0 is the first.
  // The scrambled variants keep point 0 (scrambled) so that n = 2^m points form a (t,m,d)-net.
  std::vector<std::uint64_t> dim_seed(d), shift(d);
  for (std::size_t j = 0; j < d; ++j) {
    dim_seed[j] = splitmix64(seed ^ splitmix64(0x51ab5eedULL + j));
    shift[j] = splitmix64(dim_seed[j] + 0x5f0d);
  }
  Matrix x(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(d));
  const bool include_zero = method != SamplingMethod::sobol_plain;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < d; ++j) {
      std::uint64_t v = (include_zero && i == 0) ? 0 : eng();
      if (method == SamplingMethod::sobol) v = owen_scramble(v, dim_seed[j]);
      else if (method == SamplingMethod::sobol_shift) v ^= shift[j];
      x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = to_unit(v);
    }
  }
  return x;
}

}  // namespace

std::string_view to_string(SamplingMethod m) { return name_of(kMethods, m); }
std::optional<SamplingMethod> sampling_method_from_string(std::string_view name) { return value_of(kMethods, name); }
std::vector<std::string> sampling_method_names() { return enum_names(kMethods); }

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) { return splitmix64(seed ^ splitmix64(stream)); }

Matrix sample_unit(SamplingMethod method, std::size_t dims, std::size_t n, std::uint64_t seed) {
  // Callers check counts against kMaxDesignCount with the option's name; this guards the library itself.
  if (n > kMaxDesignCount || dims > 100000 || (dims > 0 && n > (std::size_t{1} << 34) / dims))
    throw std::invalid_argument(fmt::format("sampling: {} designs of {} variables is too many", n, dims));
  switch (method) {
    case SamplingMethod::monte_carlo: return monte_carlo(dims, n, seed);
    case SamplingMethod::latin_hypercube: return latin_hypercube(dims, n, seed);
    case SamplingMethod::sobol:
    case SamplingMethod::sobol_shift:
    case SamplingMethod::sobol_plain: return sobol(dims, n, seed, method);
  }
  throw std::invalid_argument("unknown sampling method");
}

Matrix sample_box(SamplingMethod method, const Box& box, std::size_t n, std::uint64_t seed) {
  Matrix x = sample_unit(method, box.dims(), n, seed);
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    for (std::size_t j = 0; j < box.dims(); ++j) {
      double& v = x(i, static_cast<Eigen::Index>(j));
      v = box.lower(j) + v * box.width(j);
      v = std::min(v, box.upper(j));  // rounding must not leave the box
    }
  return x;
}

double l2_star_discrepancy(const Matrix& u) {
  const auto n = u.rows();
  const auto d = u.cols();
  if (n == 0) return 0.0;
  double term1 = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    double p = 1.0;
    for (Eigen::Index k = 0; k < d; ++k) p *= 1.0 - u(i, k) * u(i, k);
    term1 += p;
  }
  double term2 = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      double p = 1.0;
      for (Eigen::Index k = 0; k < d; ++k) p *= 1.0 - std::max(u(i, k), u(j, k));
      term2 += p;
    }
  const double nn = static_cast<double>(n);
  const double d2 = std::pow(1.0 / 3.0, static_cast<double>(d)) - std::pow(0.5, static_cast<double>(d) - 1.0) / nn * term1 +
                    term2 / (nn * nn);
  return std::sqrt(std::max(0.0, d2));
}

}  // namespace solspace
