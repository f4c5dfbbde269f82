#include "batch/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pmbc::batch {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Continued fraction of the incomplete beta function (modified Lentz), as in Numerical
// Recipes' betacf; converges fast for x < (a + 1) / (a + b + 2).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-16;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kEps) break;
  }
  return h;
}

// ln B(a, b). For b = 1/2 and a large (the t distribution with many degrees of freedom)
// lgamma's differences cancel, so the asymptotic series is used instead:
//   ln G(a + 1/2) - ln G(a) = ln(a)/2 - 1/(8 a) + 1/(192 a^3) + O(a^-5)
double LogBeta(double a, double b) {
  const double big = std::max(a, b), small = std::min(a, b);
  if (small == 0.5 && big > 1e5) {
    const double ratio = 0.5 * std::log(big) - 1.0 / (8.0 * big) + 1.0 / (192.0 * big * big * big);
    return std::lgamma(0.5) - ratio;
  }
  return std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b);
}

// Regularized incomplete beta I_x(a, b), with y = 1 - x given separately so that x near 1
// keeps its digits.
double IncompleteBeta(double a, double b, double x, double y) {
  if (x <= 0.0) return 0.0;
  if (y <= 0.0) return 1.0;
  const double ln_x = x > 0.5 ? std::log1p(-y) : std::log(x);
  const double ln_y = y > 0.5 ? std::log1p(-x) : std::log(y);
  const double front = std::exp(a * ln_x + b * ln_y - LogBeta(a, b));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, y) / b;
}

}  // namespace

double StudentTCdf(double t, double df) {
  if (!(df > 0.0)) throw std::invalid_argument("Student t: degrees of freedom must be > 0");
  if (std::isnan(t)) return kNaN;
  const double x = df / (df + t * t);
  const double y = t * t / (df + t * t);
  const double tail = 0.5 * IncompleteBeta(0.5 * df, 0.5, x, y);  // P(T > |t|)
  return t >= 0.0 ? 1.0 - tail : tail;
}

double StudentTQuantile(double p, double df) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("Student t quantile: p must be in (0, 1)");
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -StudentTQuantile(1.0 - p, df);
  double lo = 0.0, hi = 1.0;
  while (StudentTCdf(hi, df) < p) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e300) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (StudentTCdf(mid, df) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

SampleStats Describe(std::span<const double> x, double level) {
  SampleStats s;
  s.n = static_cast<int>(x.size());
  if (x.empty()) {
    s.mean = s.sd = s.half_width = kNaN;
    return s;
  }
  double sum = 0.0;
  for (double v : x) sum += v;
  s.mean = sum / static_cast<double>(x.size());
  if (x.size() < 2) {
    s.sd = s.half_width = kNaN;
    return s;
  }
  double ss = 0.0;  // two-pass: sum of squared deviations from the mean
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(x.size() - 1));
  const double t = StudentTQuantile(0.5 * (1.0 + level), static_cast<double>(x.size() - 1));
  s.half_width = t * s.sd / std::sqrt(static_cast<double>(x.size()));
  return s;
}

}  // namespace pmbc::batch
