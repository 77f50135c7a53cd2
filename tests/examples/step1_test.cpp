// examples/cpp/step-1 against the closed form it models: the box it prints
// must be admissible at its worst corners, and close to the largest box,
// which for this problem follows from the monotonicity of the two QoIs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

#include "cli.hpp"

namespace {

constexpr double kMass = 120.0, kFrequency = 30.0, kGravity = 9.81;
constexpr double kZetaLower = 0.01, kZetaUpper = 0.5, kStiffnessUpper = 1.0e6;

double transmissibility(double k, double zeta) {
  const double r = kFrequency / (std::sqrt(k / kMass) / (2.0 * std::numbers::pi));
  const double c = 2.0 * zeta * r;
  return std::sqrt((1.0 + c * c) / ((1.0 - r * r) * (1.0 - r * r) + c * c));
}

// The largest box: sag <= 4 mm fixes k >= m g / 4 mm; above resonance T grows
// with k and with zeta, so the box's upper corner lies on T = 0.3. Searched
// over the corner's zeta, with k on the curve (bisection: T rises with k).
double largest_box_area() {
  const double k_low = kMass * kGravity / 4e-3;
  double best = 0.0;
  for (int i = 1; i <= 2000; ++i) {
    const double zeta = kZetaLower + (kZetaUpper - kZetaLower) * i / 2000.0;
    double lo = k_low, hi = kStiffnessUpper;
    if (transmissibility(lo, zeta) > 0.3) continue;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (transmissibility(mid, zeta) <= 0.3 ? lo : hi) = mid;
    }
    best = std::max(best, (lo - k_low) * (zeta - kZetaLower));
  }
  return best;
}

// The interval printed on the line "NAME   in [LO, HI]" (NaN, NaN when there is none).
// Parsed by hand: GCC 12 warns inside std::regex at the sanitizer build's -O1.
std::pair<double, double> printed_interval(const std::string& out, const std::string& name) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    const auto start = line.find_first_not_of(' ');
    if (start == std::string::npos || line.compare(start, name.size(), name) != 0) continue;
    const auto open = line.find("in [", start + name.size());
    if (open == std::string::npos || line.find_first_not_of(' ', start + name.size()) != open) continue;
    const char* p = line.c_str() + open + 4;
    char* end = nullptr;
    const double lo = std::strtod(p, &end);
    if (end == p || *end != ',') continue;
    const double hi = std::strtod(end + 1, &end);
    if (*end != ']') continue;
    return {lo, hi};
  }
  return {nan, nan};
}

TEST(ExampleStep1, PrintsAnAdmissibleBoxNearTheLargestOne) {
  const auto r = solspace::test::run_program(std::string(SOLSPACE_BINARY_DIR) + "/bin/examples/step-1", {});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("no violation found"), std::string::npos) << r.out;

  const auto [k_lo, k_hi] = printed_interval(r.out, "k");
  const auto [z_lo, z_hi] = printed_interval(r.out, "zeta");
  ASSERT_TRUE(k_lo < k_hi && z_lo < z_hi) << r.out;

  // Admissible: the worst corners meet the requirements (print precision: 6 digits).
  EXPECT_LE(transmissibility(k_hi, z_hi), 0.3 * (1 + 1e-5));
  EXPECT_LE(kMass * kGravity / k_lo, 4e-3 * (1 + 1e-5));
  // Near the largest box: at least 85 % of its area.
  EXPECT_GE((k_hi - k_lo) * (z_hi - z_lo), 0.85 * largest_box_area());
}

}  // namespace
