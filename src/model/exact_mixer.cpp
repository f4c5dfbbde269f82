#include "model/exact_mixer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "model/units.hpp"

namespace pmbc::model {
namespace {

// Below this scaled spread (max x - min x) the divided difference is summed as a Taylor
// series; at or above it the recursion is used. At the threshold the recursion cancels
// about a factor e (1.5 bits) and the series needs about 20 terms.
constexpr double kSeriesMaxSpread = 1.0;
// The series stops when a term falls below this fraction of the sum: the terms decrease
// and alternate, so the neglected tail is smaller still.
constexpr double kSeriesRelTol = 1e-17;
// At most this many terms: with spread < 1 and n <= 8 the 30th term is below 1e-25 of the
// sum, so the cap is never what stops the series.
constexpr int kSeriesMaxTerms = 30;

// 1/k! for k = 0 .. kSeriesMaxTerms + kMaxConvolutionRates.
constexpr std::array<double, kSeriesMaxTerms + kMaxConvolutionRates + 1> kInvFactorial = [] {
  std::array<double, kSeriesMaxTerms + kMaxConvolutionRates + 1> f{};
  f[0] = 1.0;
  for (std::size_t k = 1; k < f.size(); ++k) f[k] = f[k - 1] / static_cast<double>(k);
  return f;
}();

// G_n(x_0..x_{n-1}) = (-1)^(n-1) g[x_0..x_{n-1}] with g(x) = e^{-x}, for x sorted
// ascending. The scaled form of ExponentialConvolution: E(r; t) = t^(n-1) G_n(r t).
double ScaledConvolution(const double* x, std::size_t n) {
  const double x0 = x[0];
  // e^{-x0}; the rate 0 of the sources and integrals is common enough to skip the call.
  const double e0 = x0 == 0.0 ? 1.0 : std::exp(-x0);
  if (n == 1) return e0;
  const double spread = x[n - 1] - x0;
  if (n == 2) {
    // G_2 = (e^{-x0} - e^{-x1}) / (x1 - x0) = e^{-x0} (-expm1(-H)) / H,  -> e^{-x0} at H = 0
    return spread == 0.0 ? e0 : e0 * (-std::expm1(-spread) / spread);
  }
  if (spread < kSeriesMaxSpread) {
    // With y_j = x_j - x0 in [0, H), the divided difference of y^k over n nodes is the
    // complete homogeneous symmetric polynomial h_(k-n+1)(y), so
    //   G_n = e^{-x0} sum_{m >= 0} (-1)^m h_m(y_1..y_{n-1}) / (m + n - 1)!
    // h_m of the first j variables: h_m^(j) = h_m^(j-1) + y_j h_(m-1)^(j), h_m^(0) = 0
    // for m > 0, h_0 = 1. `h[j]` holds h_m^(j) of the current m.
    std::array<double, kMaxConvolutionRates> h{};
    std::array<double, kMaxConvolutionRates> y{};
    for (std::size_t j = 1; j < n; ++j) {
      h[j] = 1.0;
      y[j] = x[j] - x0;
    }
    double sum = kInvFactorial[n - 1];
    for (int m = 1; m <= kSeriesMaxTerms; ++m) {
      double hm = 0.0;  // h_m^(0)
      for (std::size_t j = 1; j < n; ++j) {
        hm += y[j] * h[j];
        h[j] = hm;
      }
      const double term = hm * kInvFactorial[static_cast<std::size_t>(m) + n - 1];
      sum += (m % 2 == 0) ? term : -term;
      if (term <= kSeriesRelTol * sum) break;
    }
    return e0 * sum;
  }
  // Divided-difference recursion, both parts positive and the first the larger:
  //   G_n(x_0..x_{n-1}) = (G_(n-1)(x_0..x_{n-2}) - G_(n-1)(x_1..x_{n-1})) / (x_{n-1} - x_0)
  return (ScaledConvolution(x, n - 1) - ScaledConvolution(x + 1, n - 1)) / spread;
}

// Convolution of the rates given, with `zeros` extra rates 0 (one per time integration).
double Conv(std::initializer_list<double> rates, int zeros, double t) {
  std::array<double, kMaxConvolutionRates> r{};
  std::size_t n = 0;
  for (int i = 0; i < zeros; ++i) r[n++] = 0.0;
  for (double k : rates) r[n++] = k;
  return ExponentialConvolution(std::span<const double>(r.data(), n), t);
}

// One quantity (an invariant or the temperature) through [EX Eq. 2] or [EX Eq. 3].
struct Quantity {
  double c1, c2, c3;  // initial states
  double a1, a2;      // sources [unit/s]
};

std::array<double, 3> Apply(const ExactCoefficients& k, const Quantity& q) {
  return {k.m11 * q.c1 + k.s11 * q.a1,
          k.m22 * q.c2 + k.m21 * q.c1 + k.s22 * q.a2 + k.s21 * q.a1,
          k.m33 * q.c3 + k.m32 * q.c2 + k.m31 * q.c1 + k.s32 * q.a2 + k.s31 * q.a1};
}

// The five quantities of the plant at `s` with the sources of `in`: weak acid, strong
// acid, salt, base, temperature.
std::array<Quantity, 5> Quantities(const PlantState& s,
                                   const MixerInputs& in,
                                   const PlantParams& p) {
  const double af = in.influent.flow_lpm;
  const double bf1 = in.base_flow_1_lpm;
  const double bf2 = in.base_flow_2_lpm;
  const double per_volume = 1.0 / (kSecondsPerMinute * p.mixer_volume_l);  // [1/(L s/min)]
  const Composition& cin = in.influent.composition;
  const Composition& m1 = s.mixers[0].composition;
  const Composition& m2 = s.mixers[1].composition;
  const Composition& b = s.blender.composition;
  const double bc = p.base_concentration;
  const double tb = p.base_temperature_k;
  // a1 = (AF c_in + BF1 c_b) / (60 V),  a2 = BF2 c_b / (60 V)  [EX Eq. 1]
  return {{{m1.weak_acid, m2.weak_acid, b.weak_acid, af * cin.weak_acid * per_volume, 0.0},
           {m1.strong_acid, m2.strong_acid, b.strong_acid, af * cin.strong_acid * per_volume, 0.0},
           {m1.salt, m2.salt, b.salt, af * cin.salt * per_volume, 0.0},
           {m1.base, m2.base, b.base, bf1 * bc * per_volume, bf2 * bc * per_volume},
           {s.mixers[0].temperature_k,
            s.mixers[1].temperature_k,
            s.blender.temperature_k,
            (af * in.influent.temperature_k + bf1 * tb) * per_volume,
            bf2 * tb * per_volume}}};
}

void Store(PlantState& s, const std::array<std::array<double, 3>, 5>& v, bool blender) {
  std::array<MixerState*, 3> vessel = {&s.mixers[0], &s.mixers[1], &s.blender};
  const std::size_t n = blender ? 3 : 2;
  for (std::size_t i = 0; i < n; ++i) {
    vessel[i]->composition = {
        .weak_acid = v[0][i], .strong_acid = v[1][i], .salt = v[2][i], .base = v[3][i]};
    vessel[i]->temperature_k = v[4][i];
  }
}

}  // namespace

double ExponentialConvolution(std::span<const double> rates_per_s, double t_s) {
  const std::size_t n = rates_per_s.size();
  if (n == 0 || n > kMaxConvolutionRates) {
    throw std::invalid_argument("ExponentialConvolution: takes 1 to 8 rates, got " +
                                std::to_string(n));
  }
  if (!(t_s >= 0.0) || !std::isfinite(t_s)) {
    throw std::invalid_argument("ExponentialConvolution: time must be finite and >= 0 s");
  }
  std::array<double, kMaxConvolutionRates> x{};
  for (std::size_t i = 0; i < n; ++i) {
    const double r = rates_per_s[i];
    if (!(r >= 0.0) || !std::isfinite(r)) {
      throw std::invalid_argument("ExponentialConvolution: rates must be finite and >= 0 1/s");
    }
    x[i] = r * t_s;
  }
  // Insertion sort: n is at most 8.
  for (std::size_t i = 1; i < n; ++i) {
    for (std::size_t j = i; j > 0 && x[j - 1] > x[j]; --j) std::swap(x[j - 1], x[j]);
  }
  double t_power = 1.0;  // t^(n-1)
  for (std::size_t i = 1; i < n; ++i) t_power *= t_s;
  return t_power * ScaledConvolution(x.data(), n);
}

ExactCoefficients MakeExactCoefficients(const MixerInputs& in,
                                        const PlantParams& p,
                                        double t,
                                        ExactQuantity quantity) {
  const double af = in.influent.flow_lpm;
  const double bf1 = in.base_flow_1_lpm;
  const double bf2 = in.base_flow_2_lpm;
  RequireFlows(in, "exact mixer");
  if (!(p.mixer_volume_l > 0.0) || !std::isfinite(p.mixer_volume_l)) {
    throw std::invalid_argument("exact mixer: the mixer volume must be > 0 L");
  }
  if (p.blender && (!(p.blender_volume_l > 0.0) || !std::isfinite(p.blender_volume_l))) {
    throw std::invalid_argument("exact mixer: the blender volume must be > 0 L");
  }
  const int z = quantity == ExactQuantity::kIntegral ? 1 : 0;
  // k1 = (AF + BF1) / (60 V),  k2 = (AF + BF) / (60 V),  q12 = k1  [EX Eq. 1]
  const double k1 = (af + bf1) / (kSecondsPerMinute * p.mixer_volume_l);
  const double k2 = (af + bf1 + bf2) / (kSecondsPerMinute * p.mixer_volume_l);
  const double q12 = k1;
  ExactCoefficients c;
  // [EX Eq. 2], [EX Eq. 3]
  c.m11 = Conv({k1}, z, t);
  c.s11 = Conv({0.0, k1}, z, t);
  c.m22 = Conv({k2}, z, t);
  c.m21 = q12 * Conv({k1, k2}, z, t);
  c.s22 = Conv({0.0, k2}, z, t);
  c.s21 = q12 * Conv({0.0, k1, k2}, z, t);
  if (p.blender) {
    // k3 = q23 = (AF + BF) / (60 Vb)
    const double k3 = (af + bf1 + bf2) / (kSecondsPerMinute * p.blender_volume_l);
    const double q23 = k3;
    c.m33 = Conv({k3}, z, t);
    c.m32 = q23 * Conv({k2, k3}, z, t);
    c.m31 = q12 * q23 * Conv({k1, k2, k3}, z, t);
    c.s32 = q23 * Conv({0.0, k2, k3}, z, t);
    c.s31 = q12 * q23 * Conv({0.0, k1, k2, k3}, z, t);
  }
  return c;
}

void ExactMixerStep(PlantState& state, const MixerInputs& in, const PlantParams& p) {
  const ExactCoefficients k = MakeExactCoefficients(in, p, p.dt_s, ExactQuantity::kState);
  const std::array<Quantity, 5> q = Quantities(state, in, p);
  std::array<std::array<double, 3>, 5> v{};
  for (std::size_t i = 0; i < q.size(); ++i) v[i] = Apply(k, q[i]);
  Store(state, v, p.blender);
}

PlantState ExactIntervalIntegral(const PlantState& start,
                                 const MixerInputs& in,
                                 const PlantParams& p) {
  const ExactCoefficients k = MakeExactCoefficients(in, p, p.dt_s, ExactQuantity::kIntegral);
  const std::array<Quantity, 5> q = Quantities(start, in, p);
  std::array<std::array<double, 3>, 5> v{};
  for (std::size_t i = 0; i < q.size(); ++i) v[i] = Apply(k, q[i]);
  PlantState out;
  out.blender = MixerState{.composition = {}, .temperature_k = 0.0};
  Store(out, v, p.blender);
  return out;
}

PlantState SteadyState(const MixerInputs& in, const PlantParams& p) {
  const double af = in.influent.flow_lpm;
  const double bf1 = in.base_flow_1_lpm;
  const double bf = in.base_flow_1_lpm + in.base_flow_2_lpm;
  if (!(af + bf1 > 0.0)) {
    throw std::invalid_argument("SteadyState: AF + BF1 must be > 0 L/min");
  }
  const Composition& cin = in.influent.composition;
  const double bc = p.base_concentration;
  const double tb = p.base_temperature_k;
  PlantState s;
  // c1 = (AF c_in + BF1 c_b) / (AF + BF1)  [EX Eq. 4]
  s.mixers[0].composition = {.weak_acid = af * cin.weak_acid / (af + bf1),
                             .strong_acid = af * cin.strong_acid / (af + bf1),
                             .salt = af * cin.salt / (af + bf1),
                             .base = bf1 * bc / (af + bf1)};
  s.mixers[0].temperature_k = (af * in.influent.temperature_k + bf1 * tb) / (af + bf1);
  // c2 = c3 = (AF c_in + BF c_b) / (AF + BF)
  s.mixers[1].composition = {.weak_acid = af * cin.weak_acid / (af + bf),
                             .strong_acid = af * cin.strong_acid / (af + bf),
                             .salt = af * cin.salt / (af + bf),
                             .base = bf * bc / (af + bf)};
  s.mixers[1].temperature_k = (af * in.influent.temperature_k + bf * tb) / (af + bf);
  s.blender = s.mixers[1];
  return s;
}

}  // namespace pmbc::model
