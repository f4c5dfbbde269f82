#include "estimation/estimator_thesis.hpp"

#include <cmath>

#include "model/units.hpp"
#include "model/water.hpp"

namespace pmbc::estimation {

ThesisEstimatorResult AdaptPar(const FictitiousAcid& start,
                               const ThesisEstimatorData& data,
                               const ThesisEstimatorOptions& options) {
  const double t = (data.influent_temperature_k + data.effluent_temperature_k) / 2.0;
  const std::array<double, kNumPoints>& e = data.base;
  const std::array<double, kNumPoints>& ph = data.ph;
  const std::array<double, kNumPoints>& wf = options.weights;
  double afic = start.af;
  double exgrt = 0.0;

  // The listing recomputes kw, 10^-pH_j and C_j inside the loop; they do not change
  // with Af, so they are computed once here (the same operations, the same values).
  const double kw = model::WaterIonProduct(t);
  std::array<double, kNumPoints> h{};
  std::array<double, kNumPoints> c{};
  std::array<double, kNumPoints> d_j{};
  double d = 0.0;
  for (int j = 0; j < kNumPoints; ++j) {
    h[j] = std::pow(10.0, -ph[j]);
    c[j] = h[j] - kw * std::pow(10.0, ph[j]);
    d_j[j] = 1.0 / (h[j] * (c[j] + e[j]));
  }
  for (int j = 0; j < kNumPoints; ++j) d = d + d_j[j];

  ThesisEstimatorResult result;
  for (int i = 1; i <= options.max_iterations; ++i) {
    result.iterations = i;
    const std::array<double, kNumPoints> afict =
        DilutedAf(afic, data.wastewater_flow_lpm, data.base_flow_lpm, data.split);
    double n = 0.0;
    for (int j = 0; j < kNumPoints; ++j) {
      // N(j) = (AFICT(j)-C(j)-E(j)) / ((10^-PH(j))^2 (C(j)+E(j))^2)
      n = n + (afict[j] - c[j] - e[j]) / ((h[j] * h[j]) * ((c[j] + e[j]) * (c[j] + e[j])));
    }
    exgrt = n / d;
    double f = 0.0;
    double df = 0.0;
    for (int j = 0; j < kNumPoints; ++j) {
      const double a = afict[j] - c[j] - e[j];
      f = (exgrt * exgrt) * wf[j] - exgrt * a * d_j[j] * wf[j] + f;
      df = df - exgrt * d_j[j] * wf[j];
    }
    const double dafic = f / df;
    afic = afic + dafic;
    if (std::abs(dafic) < options.tolerance) {
      result.converged = true;
      break;
    }
  }
  // 2000 IF (exgrt < 1) THEN exgrt=1.0
  if (exgrt < 1.0) {
    exgrt = 1.0;
    result.exgrt_clamped = true;
  }
  result.acid.af = afic;
  result.acid.dgf = model::kGasConstant * t * std::log(exgrt);
  return result;
}

}  // namespace pmbc::estimation
