#include "solspace/vibration/wh.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "solspace/core/enum_names.hpp"
#include "solspace/core/error.hpp"

namespace solspace::vibration {
namespace {

using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;

// H(s) = (n0 + n1 s + n2 s^2) / (d0 + d1 s + d2 s^2)
struct AnalogSection {
  double n0, n1, n2, d0, d1, d2;
  cd at(double frequency_hz) const {
    const cd s(0.0, 2.0 * kPi * frequency_hz);
    return (n0 + s * (n1 + s * n2)) / (d0 + s * (d1 + s * d2));
  }
  double magnitude_squared(double frequency_hz) const { return std::norm(at(frequency_hz)); }
};

constexpr double kW1 = 2.0 * kPi * kWhF1Hz;
constexpr double kW2 = 2.0 * kPi * kWhF2Hz;
constexpr double kW3 = 2.0 * kPi * kWhF3Hz;
constexpr double kW4 = 2.0 * kPi * kWhF4Hz;

constexpr AnalogSection kHighPass{0.0, 0.0, 1.0 / (kW1 * kW1), 1.0, 1.0 / (kWhQ1 * kW1), 1.0 / (kW1 * kW1)};
constexpr AnalogSection kLowPass{1.0, 0.0, 0.0, 1.0, 1.0 / (kWhQ2 * kW2), 1.0 / (kW2 * kW2)};
constexpr AnalogSection kTransition{kWhK, kWhK / kW3, 0.0, 1.0, 1.0 / (kWhQ4 * kW4), 1.0 / (kW4 * kW4)};

// Matched poles need the pole's angle well below pi; above this the low-pass
// (only at rates under about 3 kHz, where it is nearly flat in band) takes
// bilinear poles instead.
constexpr double kMaxMatchedPoleAngle = 0.6 * kPi;
// The numerators are fitted to the analog magnitude over (0, kFitFraction fs]:
// wide enough to reach the fs/4 the accuracy claim needs, short of the
// Nyquist region where no biquad can follow an analog response.
constexpr double kFitFraction = 0.3;
constexpr int kFitPoints = 96;

double u_of(double frequency_hz, double fs) {  // sin^2(omega/2)
  const double s = std::sin(kPi * frequency_hz / fs);
  return s * s;
}

double denominator_squared(double a1, double a2, double frequency_hz, double fs) {
  const cd z1 = std::polar(1.0, -2.0 * kPi * frequency_hz / fs);
  return std::norm(1.0 + z1 * (a1 + z1 * a2));
}

Biquad bilinear(const AnalogSection& a, double fs, double warp_hz) {
  // s = K (1 - z^-1)/(1 + z^-1), K chosen so that warp_hz maps exactly.
  const double k = warp_hz > 0.0 ? 2.0 * kPi * warp_hz / std::tan(kPi * warp_hz / fs) : 2.0 * fs;
  const double nb0 = a.n0 + a.n1 * k + a.n2 * k * k, nb1 = 2.0 * a.n0 - 2.0 * a.n2 * k * k,
               nb2 = a.n0 - a.n1 * k + a.n2 * k * k;
  const double da0 = a.d0 + a.d1 * k + a.d2 * k * k, da1 = 2.0 * a.d0 - 2.0 * a.d2 * k * k,
               da2 = a.d0 - a.d1 * k + a.d2 * k * k;
  return {nb0 / da0, nb1 / da0, nb2 / da0, da1 / da0, da2 / da0};
}

// Poles z = exp(p T) of the analog denominator; false when they would alias.
bool matched_poles(const AnalogSection& a, double fs, double& a1, double& a2) {
  const double t = 1.0 / fs;
  const double disc = a.d1 * a.d1 - 4.0 * a.d2 * a.d0;
  if (disc < 0.0) {
    const double sigma = -a.d1 / (2.0 * a.d2), wd = std::sqrt(-disc) / (2.0 * a.d2);
    if (wd * t >= kMaxMatchedPoleAngle) return false;
    a1 = -2.0 * std::exp(sigma * t) * std::cos(wd * t);
    a2 = std::exp(2.0 * sigma * t);
  } else {
    const double r = std::sqrt(disc);
    const double p1 = (-a.d1 + r) / (2.0 * a.d2), p2 = (-a.d1 - r) / (2.0 * a.d2);
    a1 = -(std::exp(p1 * t) + std::exp(p2 * t));
    a2 = std::exp((p1 + p2) * t);
  }
  return true;
}

// High-pass: matched poles, the analog double zero at s = 0 as a double zero
// at z = 1, and the gain that matches |H| at Nyquist.
Biquad design_high_pass(double fs) {
  Biquad q;
  if (!matched_poles(kHighPass, fs, q.a1, q.a2)) throw std::logic_error("Wh high-pass: pole aliases");
  const double target = kHighPass.magnitude_squared(0.5 * fs) * denominator_squared(q.a1, q.a2, 0.5 * fs, fs);
  const double g = std::sqrt(target) / 4.0;  // |1 - z^-1|^2 = 4 at z = -1
  q.b0 = g;
  q.b1 = -2.0 * g;
  q.b2 = g;
  return q;
}

// Low-pass: matched poles (bilinear when they would alias), numerator
// |N|^2 = p0 + p1 u + p2 u^2 (u = sin^2(omega/2)) with p0 fixing the DC gain at 1
// and p1, p2 least-squares fitted to the relative magnitude error, then
// factored into its minimum-phase biquad.
Biquad design_low_pass(double fs) {
  Biquad q;
  if (!matched_poles(kLowPass, fs, q.a1, q.a2)) {
    const Biquad b = bilinear(kLowPass, fs, std::min(kWhF2Hz, 0.25 * fs));
    q.a1 = b.a1;
    q.a2 = b.a2;
  }
  const double p0 = denominator_squared(q.a1, q.a2, 0.0, fs);
  double m11 = 0, m12 = 0, m22 = 0, r1 = 0, r2 = 0;
  for (int i = 1; i <= kFitPoints; ++i) {
    const double f = kFitFraction * fs * i / kFitPoints;
    const double u = u_of(f, fs);
    const double target = kLowPass.magnitude_squared(f) * denominator_squared(q.a1, q.a2, f, fs);
    const double x1 = u / target, x2 = u * u / target, y = 1.0 - p0 / target;
    m11 += x1 * x1;
    m12 += x1 * x2;
    m22 += x2 * x2;
    r1 += x1 * y;
    r2 += x2 * y;
  }
  const double det = m11 * m22 - m12 * m12;
  const double p1 = (r1 * m22 - r2 * m12) / det, p2 = (m11 * r2 - m12 * r1) / det;

  // |N|^2 = S^2 (1 - u) + D^2 u - 16 b0 b2 u (1 - u), S = N(1) = b0 + b1 + b2, D = N(-1).
  const double s = std::sqrt(p0);  // positive: the DC gain is +1
  const double d_squared = p0 + p1 + p2, product = p2 / 16.0;
  if (!(d_squared >= 0.0)) throw std::logic_error("Wh low-pass: fitted magnitude is negative at Nyquist");
  const double d_abs = std::sqrt(d_squared);
  double best = INFINITY;
  for (double d : {d_abs, -d_abs}) {
    const double sum = 0.5 * (s + d), b1 = 0.5 * (s - d);  // sum = b0 + b2
    const double disc = sum * sum - 4.0 * product;
    if (disc < 0.0) continue;
    for (double sign : {1.0, -1.0}) {
      const double b0 = 0.5 * (sum + sign * std::sqrt(disc)), b2 = sum - b0;
      if (b0 == 0.0) continue;
      // Zeros of b0 z^2 + b1 z + b2: keep the realisation with both inside the unit circle.
      const cd root = std::sqrt(cd(b1 * b1 - 4.0 * b0 * b2));
      const double radius = std::max(std::abs((-b1 + root) / (2.0 * b0)), std::abs((-b1 - root) / (2.0 * b0)));
      if (radius < best) {
        best = radius;
        q.b0 = b0;
        q.b1 = b1;
        q.b2 = b2;
      }
    }
  }
  if (!(best <= 1.0 + 1e-12)) throw std::logic_error("Wh low-pass: no minimum-phase numerator");
  return q;
}

// a-v transition: matched poles, the analog zero at s = -w3 as z = exp(-w3 T),
// and a second zero beta (standing in for the analog zero at infinity) and
// gain g with g^2 |1 - beta z^-1|^2 = g^2 ((1 - beta)^2 + 4 beta u) fitted as the
// low-pass numerator is.
Biquad design_transition(double fs) {
  Biquad q;
  if (!matched_poles(kTransition, fs, q.a1, q.a2)) throw std::logic_error("Wh transition: pole aliases");
  const double zero = std::exp(-kW3 / fs);
  auto target = [&](double f) {
    const cd z1 = std::polar(1.0, -2.0 * kPi * f / fs);
    return kTransition.magnitude_squared(f) * denominator_squared(q.a1, q.a2, f, fs) / std::norm(1.0 - zero * z1);
  };
  const double p0 = target(0.0);
  double num = 0.0, den = 0.0;
  for (int i = 1; i <= kFitPoints; ++i) {
    const double f = kFitFraction * fs * i / kFitPoints;
    const double t = target(f), x = u_of(f, fs) / t, y = 1.0 - p0 / t;
    num += x * y;
    den += x * x;
  }
  // k = p1 / p0 = 4 beta / (1 - beta)^2; the root with |beta| <= 1 (the other is 1/beta).
  const double k = num / den / p0;
  if (!(k >= -1.0)) throw std::logic_error("Wh transition: fitted magnitude is negative");
  const double beta = 2.0 * k / ((2.0 * k + 4.0) + std::sqrt(16.0 * k + 16.0));
  const double g = std::sqrt(p0) / (1.0 - beta);
  q.b0 = g;
  q.b1 = -g * (zero + beta);
  q.b2 = g * zero * beta;
  return q;
}

std::array<Biquad, 3> design_sections(double fs, WhDesign method) {
  if (method == WhDesign::bilinear) {
    const double lp_warp = kWhF2Hz < 0.45 * fs ? kWhF2Hz : 0.0;
    return {bilinear(kHighPass, fs, kWhF1Hz), bilinear(kLowPass, fs, lp_warp), bilinear(kTransition, fs, kWhF4Hz)};
  }
  return {design_high_pass(fs), design_low_pass(fs), design_transition(fs)};
}

std::string format_hz(double f) {
  if (f >= 1000.0) return fmt::format("{:.3g} kHz", f / 1000.0);
  return fmt::format("{:.3g} Hz", f);
}

// Runs the cascade over the signal, calling sink(i, y_i). The state starts at
// the steady state for a constant input equal to the first sample.
template <class Sink>
void run_cascade(const std::array<Biquad, 3>& sec, std::span<const double> x, std::size_t end, Sink&& sink) {
  if (x.empty() || end == 0) return;
  const Biquad h = sec[0], l = sec[1], t = sec[2];
  double hs1, hs2, ls1, ls2, ts1, ts2;
  {
    double v = x[0];
    auto init = [&v](const Biquad& b, double& s1, double& s2) {
      const double y = v * (b.b0 + b.b1 + b.b2) / (1.0 + b.a1 + b.a2);
      s1 = y - b.b0 * v;
      s2 = b.b2 * v - b.a2 * y;
      v = y;
    };
    init(h, hs1, hs2);
    init(l, ls1, ls2);
    init(t, ts1, ts2);
  }
  for (std::size_t i = 0; i < end; ++i) {
    // Transposed direct form II, one section after the other.
    const double v0 = x[i];
    const double v1 = h.b0 * v0 + hs1;
    hs1 = h.b1 * v0 - h.a1 * v1 + hs2;
    hs2 = h.b2 * v0 - h.a2 * v1;
    const double v2 = l.b0 * v1 + ls1;
    ls1 = l.b1 * v1 - l.a1 * v2 + ls2;
    ls2 = l.b2 * v1 - l.a2 * v2;
    const double v3 = t.b0 * v2 + ts1;
    ts1 = t.b1 * v2 - t.a1 * v3 + ts2;
    ts2 = t.b2 * v2 - t.a2 * v3;
    sink(i, v3);
  }
}

}  // namespace

std::complex<double> wh_high_pass_response(double f) { return kHighPass.at(f); }
std::complex<double> wh_low_pass_response(double f) { return kLowPass.at(f); }
std::complex<double> wh_transition_response(double f) { return kTransition.at(f); }
std::complex<double> wh_response(double f) { return kHighPass.at(f) * kLowPass.at(f) * kTransition.at(f); }
double wh_magnitude(double f) { return std::abs(wh_response(f)); }
double wh_magnitude_db(double f) { return 20.0 * std::log10(wh_magnitude(f)); }

std::complex<double> Biquad::response(double f, double fs) const {
  const cd z1 = std::polar(1.0, -2.0 * kPi * f / fs);
  return (b0 + z1 * (b1 + z1 * b2)) / (1.0 + z1 * (a1 + z1 * a2));
}

namespace {
constexpr EnumName<WhDesign> kDesigns[] = {{WhDesign::matched_magnitude, "matched_magnitude"}, {WhDesign::bilinear, "bilinear"}};
}  // namespace

// The names are literals, so 0-terminated.
const char* wh_design_name(WhDesign d) { return name_of(kDesigns, d).data(); }

WhFilter::WhFilter(double fs, WhDesign method) : sample_rate_hz_(fs), design_(method) {
  if (!std::isfinite(fs) || fs < kWhMinimumDesignRateHz)
    throw InputError(fmt::format("Wh weighting: sampling rate {} Hz is not usable; it must be at least {} Hz", fs,
                                 kWhMinimumDesignRateHz));
  sections_ = design_sections(fs, method);
}

std::complex<double> WhFilter::response(double f) const {
  return sections_[0].response(f, sample_rate_hz_) * sections_[1].response(f, sample_rate_hz_) *
         sections_[2].response(f, sample_rate_hz_);
}

void WhFilter::apply(std::span<const double> signal, std::span<double> out) const {
  if (out.size() != signal.size())
    throw std::invalid_argument(fmt::format("WhFilter::apply: output has {} samples, input {}", out.size(), signal.size()));
  double* o = out.data();
  run_cascade(sections_, signal, signal.size(), [o](std::size_t i, double y) { o[i] = y; });
}

std::vector<double> WhFilter::apply(std::span<const double> signal) const {
  std::vector<double> out(signal.size());
  apply(signal, out);
  return out;
}

double WhFilter::weighted_mean_square(std::span<const double> signal, std::size_t first, std::size_t count) const {
  if (count == 0 || first + count > signal.size())
    throw std::invalid_argument(fmt::format("WhFilter::weighted_mean_square: window [{}, {}) outside {} samples",
                                            first, first + count, signal.size()));
  double sum = 0.0;
  run_cascade(sections_, signal, first + count, [&sum, first](std::size_t i, double y) {
    if (i >= first) sum += y * y;
  });
  return sum / static_cast<double>(count);
}

std::vector<double> weight_wh(std::span<const double> signal, double fs) {
  std::vector<double> out(signal.size());
  weight_wh(signal, fs, out);
  return out;
}

void weight_wh(std::span<const double> signal, double fs, std::span<double> out) {
  // The design costs about as much as filtering a few thousand samples; callers
  // usually keep one rate, so each thread keeps its last design.
  thread_local double cached_rate = 0.0;
  thread_local std::array<Biquad, 3> cached_sections{};
  if (fs != cached_rate) {
    const WhFilter filter(fs);
    cached_sections = filter.sections();
    cached_rate = fs;
  }
  if (out.size() != signal.size())
    throw std::invalid_argument(fmt::format("weight_wh: output has {} samples, input {}", out.size(), signal.size()));
  double* o = out.data();
  run_cascade(cached_sections, signal, signal.size(), [o](std::size_t i, double y) { o[i] = y; });
}

double wh_relative_error(const WhFilter& filter, double f) {
  return std::abs(filter.response(f)) / wh_magnitude(f) - 1.0;
}

std::string WhBand::describe() const {
  if (high_hz <= low_hz) return fmt::format("nowhere within {:g} % at {}", tolerance * 100.0, format_hz(sample_rate_hz));
  return fmt::format("{} to {} within {:g} % at {}", format_hz(low_hz), format_hz(high_hz), tolerance * 100.0,
                     format_hz(sample_rate_hz));
}

WhBand wh_accurate_band(const WhFilter& filter, double tolerance) {
  const double fs = filter.sample_rate_hz();
  WhBand band;
  band.sample_rate_hz = fs;
  band.tolerance = tolerance;
  auto error = [&](double f) { return std::abs(wh_relative_error(filter, f)); };
  auto edge = [&](double good, double bad) {  // bisection in log frequency
    for (int i = 0; i < 40; ++i) {
      const double mid = std::sqrt(good * bad);
      (error(mid) <= tolerance ? good : bad) = mid;
    }
    return good;
  };
  const double top = 0.5 * fs * (1.0 - 1e-9);
  const double step = std::exp2(1.0 / 96.0);
  double f = kWhBandSearchLowHz;
  if (error(f) > tolerance) {
    double prev = f;
    while (f < top && error(f) > tolerance) {
      prev = f;
      f = std::min(f * step, top);
    }
    if (error(f) > tolerance) return band;  // empty
    f = edge(f, prev);
  }
  band.low_hz = f;
  band.max_error = error(f);
  while (true) {
    const double next = std::min(f * step, top);
    const double e = error(next);
    if (e > tolerance) {
      f = edge(f, next);
      break;
    }
    band.max_error = std::max(band.max_error, e);
    f = next;
    if (f >= top) break;
  }
  band.high_hz = f;
  return band;
}

WhBand wh_accurate_band(double fs, double tolerance) { return wh_accurate_band(WhFilter(fs), tolerance); }

namespace {
// The lowest rate in [kWhMinimumDesignRateHz, 1 MHz] for which `ok` holds,
// by bisection in log rate (the band grows with the rate).
template <class Ok>
double lowest_rate(Ok&& ok) {
  double bad = kWhMinimumDesignRateHz, good = 1e6;
  if (ok(bad)) return bad;
  if (!ok(good)) return INFINITY;
  for (int i = 0; i < 40; ++i) {
    const double mid = std::sqrt(bad * good);
    (ok(mid) ? good : bad) = mid;
  }
  return good;
}
}  // namespace

double wh_minimum_sample_rate_hz(double band_high_hz, double tolerance) {
  auto compute = [](double high, double tol) {
    return lowest_rate([&](double fs) { return wh_accurate_band(fs, tol).high_hz >= high; });
  };
  if (band_high_hz == kWhDefaultMinimumBandHighHz && tolerance == 0.01) {
    static const double cached = compute(kWhDefaultMinimumBandHighHz, 0.01);
    return cached;
  }
  return compute(band_high_hz, tolerance);
}

double wh_full_band_sample_rate_hz(double tolerance) {
  auto compute = [](double tol) {
    return lowest_rate([&](double fs) { return wh_accurate_band(fs, tol).covers_nominal(); });
  };
  if (tolerance == 0.01) {
    static const double cached = compute(0.01);
    return cached;
  }
  return compute(tolerance);
}

double wh_settling_time_s(double residual) {
  if (!(residual > 0.0 && residual < 1.0))
    throw std::invalid_argument(fmt::format("wh_settling_time_s: residual must lie in (0, 1), got {}", residual));
  // Decay rate of each section's poles, w0 / (2 Q); the slowest sets the time.
  const double slowest = std::min({kW1 / (2.0 * kWhQ1), kW2 / (2.0 * kWhQ2), kW4 / (2.0 * kWhQ4)});
  return std::log(1.0 / residual) / slowest;
}

}  // namespace solspace::vibration
