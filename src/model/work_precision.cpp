#include "model/work_precision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "model/exact_mixer.hpp"
#include "model/units.hpp"

namespace pmbc::model {

namespace {

std::array<double, 4> Invariants(const MixerState& m) {
  return {
      m.composition.weak_acid, m.composition.strong_acid, m.composition.salt, m.composition.base};
}

}  // namespace

ReplayErrors CompareReplays(std::span<const ReplayPass> run,
                            std::span<const ReplayPass> reference,
                            double dt_s,
                            double atol_mol_per_l) {
  if (run.empty() || reference.empty()) {
    throw std::invalid_argument("CompareReplays: both replays need at least one sample (got " +
                                std::to_string(run.size()) + " and " +
                                std::to_string(reference.size()) + ")");
  }
  if (!(dt_s > 0.0)) {
    throw std::invalid_argument("CompareReplays: sample period " + std::to_string(dt_s) +
                                " s must be > 0");
  }
  if (!(atol_mol_per_l >= 0.0)) {
    throw std::invalid_argument("CompareReplays: absolute tolerance " +
                                std::to_string(atol_mol_per_l) + " mol/L must be >= 0");
  }
  const std::size_t n = std::min(run.size(), reference.size());
  // Each component's scale: its largest |value| in the reference over the span [mol/L];
  // compared only where that is above atol.
  std::array<std::array<double, 4>, 2> scale{};
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t m = 0; m < 2; ++m) {
      const auto v = Invariants(reference[i].state.mixers[m]);
      for (std::size_t q = 0; q < 4; ++q) scale[m][q] = std::max(scale[m][q], std::abs(v[q]));
    }
  }

  ReplayErrors e;
  e.passes = n;
  for (const auto& mixer : scale) {
    for (double s : mixer) e.invariants_compared += s > atol_mol_per_l ? 1 : 0;
  }
  std::array<double, 3> sum_sq{};
  std::array<int, 3> counted{};
  for (std::size_t i = 0; i < n; ++i) {
    const PointValues& a = run[i].values;
    const PointValues& b = reference[i].values;
    bool nonfinite = false;
    for (std::size_t k = 0; k < 3; ++k) {
      const double d = std::abs(a.ph[k] - b.ph[k]);
      if (!std::isfinite(d)) {
        nonfinite = true;
        continue;
      }
      sum_sq[k] += d * d;
      ++counted[k];
      if (d > e.max_abs_ph[k]) {
        e.max_abs_ph[k] = d;
        if (k == 2) e.max_abs_ph_out_time_s = static_cast<double>(i + 1) * dt_s;
      }
    }
    if (nonfinite) ++e.nonfinite_ph;
    double inv = 0.0;
    for (std::size_t m = 0; m < 2; ++m) {
      const auto x = Invariants(run[i].state.mixers[m]);
      const auto y = Invariants(reference[i].state.mixers[m]);
      for (std::size_t q = 0; q < 4; ++q) {
        if (scale[m][q] > atol_mol_per_l) {
          inv = std::max(inv, std::abs(x[q] - y[q]) / scale[m][q]);
        }
      }
      e.max_temperature_k = std::max(e.max_temperature_k,
                                     std::abs(run[i].state.mixers[m].temperature_k -
                                              reference[i].state.mixers[m].temperature_k));
    }
    e.max_invariant_rel = std::max(e.max_invariant_rel, inv);
    if (i + 1 == n) e.final_invariant_rel = inv;
  }
  for (std::size_t k = 0; k < 3; ++k) {
    e.rms_ph[k] = counted[k] > 0 ? std::sqrt(sum_sq[k] / counted[k])
                                 : std::numeric_limits<double>::quiet_NaN();
    e.final_abs_ph[k] = std::abs(run[n - 1].values.ph[k] - reference[n - 1].values.ph[k]);
  }
  // scd = -log10 max_q |y_q - y_ref,q| / |y_ref,q| at the end point over the components with
  // |y_ref,q| > atol (Mazzia and Magherini, Test Set for IVP Solvers, Bari).
  double worst = 0.0;
  for (std::size_t m = 0; m < 2; ++m) {
    const auto x = Invariants(run[n - 1].state.mixers[m]);
    const auto y = Invariants(reference[n - 1].state.mixers[m]);
    for (std::size_t q = 0; q < 4; ++q) {
      if (!(std::abs(y[q]) > atol_mol_per_l)) continue;
      ++e.final_invariants_compared;
      worst = std::max(worst, std::abs(x[q] - y[q]) / std::abs(y[q]));
    }
  }
  e.final_invariant_digits = e.final_invariants_compared == 0
                                 ? std::numeric_limits<double>::quiet_NaN()
                             : worst > 0.0 ? -std::log10(worst)
                                           : std::numeric_limits<double>::infinity();
  return e;
}

std::vector<MixerInputs> StaircaseInputs(const BaseFlowStaircase& s) {
  if (s.levels_lpm.empty()) {
    throw std::invalid_argument(
        "BaseFlowStaircase: no base-flow levels; give at least one [L/min]");
  }
  for (double bf : s.levels_lpm) {
    if (!(bf >= 0.0) || !std::isfinite(bf)) {
      throw std::invalid_argument("BaseFlowStaircase: base-flow level " + std::to_string(bf) +
                                  " L/min must be finite and >= 0");
    }
  }
  if (!(s.dt_s > 0.0) || !std::isfinite(s.dt_s)) {
    throw std::invalid_argument("BaseFlowStaircase: sample period " + std::to_string(s.dt_s) +
                                " s must be finite and > 0");
  }
  if (!(s.hold_s >= s.dt_s) || !std::isfinite(s.hold_s)) {
    throw std::invalid_argument("BaseFlowStaircase: hold time " + std::to_string(s.hold_s) +
                                " s must be finite and at least one sample (" +
                                std::to_string(s.dt_s) + " s)");
  }
  if (!(s.split >= 0.0 && s.split <= 1.0)) {
    throw std::invalid_argument("BaseFlowStaircase: split " + std::to_string(s.split) +
                                " must be in [0, 1]");
  }
  const InfluentSchedule reg = RegulatorySchedule();
  const InfluentLevel& level = reg.levels[0];
  Influent influent;
  influent.composition = {.weak_acid = level.weak_acid,
                          .strong_acid = level.strong_acid,
                          .salt = level.salt,
                          .base = 0.0};
  influent.dg_cal_per_mol = level.dg_cal_per_mol;
  influent.temperature_k = reg.temperature_k;
  influent.flow_lpm = reg.flow_lpm;
  const auto per_level = static_cast<std::size_t>(std::llround(s.hold_s / s.dt_s));
  std::vector<MixerInputs> v;
  v.reserve(per_level * s.levels_lpm.size());
  for (double bf : s.levels_lpm) {
    MixerInputs in;
    in.influent = influent;
    in.base_flow_1_lpm = s.split * bf;
    in.base_flow_2_lpm = (1.0 - s.split) * bf;
    v.insert(v.end(), per_level, in);
  }
  return v;
}

PlantState StaircaseInitialState(const BaseFlowStaircase& s, const PlantParams& p) {
  BaseFlowStaircase first = s;
  first.levels_lpm.resize(std::min<std::size_t>(1, s.levels_lpm.size()));
  first.hold_s = std::max(s.hold_s, s.dt_s);
  const std::vector<MixerInputs> in = StaircaseInputs(first);
  PlantParams q = p;
  q.dt_s = s.dt_s;
  return SteadyState(in.front(), q);
}

double LogLogSlope(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size() || x.size() < 2) {
    throw std::invalid_argument("LogLogSlope: needs two or more (x, y) pairs of equal count (got " +
                                std::to_string(x.size()) + " and " + std::to_string(y.size()) +
                                ")");
  }
  double mx = 0.0, my = 0.0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0.0) || !(y[i] > 0.0) || !std::isfinite(x[i]) || !std::isfinite(y[i])) {
      throw std::invalid_argument("LogLogSlope: point " + std::to_string(i) + " (" +
                                  std::to_string(x[i]) + ", " + std::to_string(y[i]) +
                                  ") is not positive and finite");
    }
    mx += std::log10(x[i]) / n;
    my += std::log10(y[i]) / n;
  }
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = std::log10(x[i]) - mx;
    sxy += dx * (std::log10(y[i]) - my);
    sxx += dx * dx;
  }
  if (!(sxx > 0.0)) throw std::invalid_argument("LogLogSlope: every x is the same");
  return sxy / sxx;
}

std::optional<MatchedWork> WorkAtError(std::span<const WorkPoint> curve, double target) {
  std::vector<WorkPoint> c;
  for (const WorkPoint& p : curve) {
    if (p.error > 0.0 && std::isfinite(p.error) && p.cpu_s > 0.0 && std::isfinite(p.cpu_s)) {
      c.push_back(p);
    }
  }
  std::sort(c.begin(), c.end(), [](const WorkPoint& a, const WorkPoint& b) {
    return a.cpu_s < b.cpu_s || (a.cpu_s == b.cpu_s && a.error < b.error);
  });
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c[i].error > target) continue;
    if (i == 0) return MatchedWork{.cpu_s = c[0].cpu_s, .bracketed = false};
    const WorkPoint& lo = c[i - 1];  // cheaper, error above target
    const WorkPoint& hi = c[i];
    const double u =
        (std::log10(target) - std::log10(lo.error)) / (std::log10(hi.error) - std::log10(lo.error));
    const double lw = std::log10(lo.cpu_s) + u * (std::log10(hi.cpu_s) - std::log10(lo.cpu_s));
    return MatchedWork{.cpu_s = std::pow(10.0, lw), .bracketed = true};
  }
  return std::nullopt;
}

double EulerStabilityLimit(const MixerInputs& in, const PlantParams& p) {
  const double f1 = in.influent.flow_lpm + in.base_flow_1_lpm;
  const double f2 = f1 + in.base_flow_2_lpm;
  if (!(f1 > 0.0) || !(f2 > 0.0)) {
    throw std::invalid_argument("EulerStabilityLimit: a mixer has no outflow (" +
                                std::to_string(f1) + ", " + std::to_string(f2) + " L/min)");
  }
  // tau = 60 V / F_out  [s]  [W89 Eq. 4.3.4]
  double tau = std::min(kSecondsPerMinute * p.mixer_volume_l / f1,
                        kSecondsPerMinute * p.mixer_volume_l / f2);
  if (p.blender) tau = std::min(tau, kSecondsPerMinute * p.blender_volume_l / f2);
  return 2.0 * tau;
}

}  // namespace pmbc::model
