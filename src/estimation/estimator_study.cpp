// Studies of the estimators: the true readings of a multicomponent wastewater at a steady
// operating point, the estimator forms and weight sets under study, one fit of a study with
// its set point and delta-method covariance, and the pH-meter noise of the readings.
// [W89 5.1, 5.3, 6.8; SPEC 2.1-2.3; docs/estimation.md section 10]
#include "estimation/estimator_study.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "model/equilibrium.hpp"
#include "model/units.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::estimation {
namespace {

bool Finite(double x) { return std::isfinite(x); }

//! The filter of the readings, y = a u + (1 - a) y. [PMBC.BAS main program; SPEC 1.7]
constexpr double kFilterGain = 0.6;
//! Raw draws per filtered reading: 0.4^40 = 1.2e-16 of the first one is left.
constexpr int kFilterDraws = 40;
//! Most base flow BaseFlowForPh tries [L/min].
constexpr double kMaxBaseFlowLpm = 1e6;

std::string Num(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

// One fit without the delta method.
StudyFit FitOnce(const EstimationData& data,
                 const StudyConfig& config,
                 const StudyFitOptions& options,
                 const FictitiousAcid& start) {
  StudyFit f;
  if (config.form == StudyForm::kThesis) {
    ThesisEstimatorOptions to;
    to.weights = config.weights;
    const ThesisEstimatorResult r = AdaptPar(start, data, to);
    f.acid = r.acid;
    f.status = !r.converged      ? EstimationStatus::kFailed
               : r.exgrt_clamped ? EstimationStatus::kOnBound
                                 : EstimationStatus::kConverged;
    // The listing uses AdaptPar's result whatever happened; so does the study. With unequal
    // weights its iteration (the printed sign: not Newton's) converges linearly and can need
    // more than its 75 iterations (about 120-280 at the 1200 s upset readings).
    f.usable = Finite(r.acid.af) && Finite(r.acid.dgf) && r.acid.af > 0.0;
  } else {
    EstimatorOptions eo;
    eo.residual =
        config.form == StudyForm::kPh ? ResidualKind::kPh : ResidualKind::kInvertedEquilibrium;
    eo.covariance_scaling = options.covariance;
    eo.weights = config.weights;
    eo.ph_sd = options.ph_sd;
    const EstimationResult r = Estimate(data, eo, start);
    f.acid = r.acid;
    f.status = r.status;
    f.usable = r.usable();
    f.singular_value_ratio = r.covariance.singular_value_ratio;
    // s^2 from three points has one degree of freedom: t(1); the others are z intervals.
    f.reported_quantile =
        options.covariance == CovarianceScaling::kResidualVariance && r.points == 3 ? kT95OneDof
                                                                                    : kZ95;
    if (f.usable && r.covariance.computed) {
      const SetPoint sp = SetPointAt(f.acid, data, options);
      Eigen::Matrix<double, 3, 2> t;
      t << 1.0, 0.0, 0.0, 1.0, sp.gradient.transpose();
      f.reported = t * r.covariance.covariance * t.transpose();
      f.has_reported = f.reported.allFinite();
    }
  }
  f.bf_sp_lpm = SetPointAt(f.acid, data, options).bf_lpm;
  return f;
}

}  // namespace

std::optional<std::string> Validate(const TrueWastewater& w) {
  const model::Composition& c = w.composition;
  for (double x : {c.weak_acid, c.strong_acid, c.salt}) {
    if (!(x >= 0.0) || !Finite(x)) {
      return "wastewater concentration " + Num(x) + " mol/L must be finite and >= 0";
    }
  }
  if (!Finite(w.dg_cal_per_mol)) return "wastewater dG must be finite (cal/mol)";
  if (!(w.temperature_k > 0.0) || !Finite(w.temperature_k)) {
    return "wastewater temperature " + Num(w.temperature_k) + " K must be > 0";
  }
  return std::nullopt;
}

std::optional<std::string> Validate(const OperatingPoint& op) {
  if (!(op.wastewater_flow_lpm > 0.0) || !Finite(op.wastewater_flow_lpm)) {
    return "wastewater flow " + Num(op.wastewater_flow_lpm) + " L/min must be > 0";
  }
  if (!(op.base_flow_lpm >= 0.0) || !Finite(op.base_flow_lpm)) {
    return "base flow " + Num(op.base_flow_lpm) + " L/min must be >= 0";
  }
  if (!(op.split >= 0.0 && op.split <= 1.0)) {
    return "split " + Num(op.split) + " must lie in [0, 1]";
  }
  if (!(op.base_concentration > 0.0) || !Finite(op.base_concentration)) {
    return "base concentration " + Num(op.base_concentration) + " mol/L must be > 0";
  }
  if (!(op.base_temperature_k > 0.0) || !Finite(op.base_temperature_k)) {
    return "base temperature " + Num(op.base_temperature_k) + " K must be > 0";
  }
  return std::nullopt;
}

double MixedPh(const TrueWastewater& w, const OperatingPoint& op, double base_flow_lpm) {
  const double af = op.wastewater_flow_lpm;
  const double f = base_flow_lpm;
  // V dc/dt = 0: c = AF c_in / (AF + F) for the wastewater's invariants, bc F / (AF + F)
  // for the base, (AF T + F Tb) / (AF + F) for temperature.  [W89 Eq. 4.3.4; SPEC 1.2]
  const double dil = af / (af + f);
  const model::Composition c{.weak_acid = w.composition.weak_acid * dil,
                             .strong_acid = w.composition.strong_acid * dil,
                             .salt = w.composition.salt * dil,
                             .base = op.base_concentration * f / (af + f)};
  const double t = (af * w.temperature_k + f * op.base_temperature_k) / (af + f);
  return model::SolveSpeciation(c, w.dg_cal_per_mol, t).ph;
}

std::optional<double> BaseFlowForPh(const TrueWastewater& w, const OperatingPoint& op, double ph) {
  if (!Finite(ph)) return std::nullopt;
  const double ph0 = MixedPh(w, op, 0.0);
  if (ph < ph0) return std::nullopt;
  if (ph == ph0) return 0.0;
  double lo = 0.0;
  double hi = 1.0;
  while (MixedPh(w, op, hi) < ph) {
    lo = hi;
    hi *= 2.0;
    if (hi > kMaxBaseFlowLpm) return std::nullopt;
  }
  // MixedPh rises with F: bisection until the bracket is one ulp wide.
  for (int i = 0; i < 200 && hi - lo > 4.0 * std::numeric_limits<double>::epsilon() * hi; ++i) {
    const double mid = lo + 0.5 * (hi - lo);
    (MixedPh(w, op, mid) < ph ? lo : hi) = mid;
  }
  return lo + 0.5 * (hi - lo);
}

EstimationData TrueReadings(const TrueWastewater& w, const OperatingPoint& op) {
  const double af = op.wastewater_flow_lpm;
  const double bf = op.base_flow_lpm;
  const double bf1 = op.split * bf;
  EstimationData d;
  d.ph = {MixedPh(w, op, 0.0), MixedPh(w, op, bf1), MixedPh(w, op, bf)};
  d.base = {0.0, op.base_concentration * bf1 / (af + bf1), op.base_concentration * bf / (af + bf)};
  d.influent_temperature_k = w.temperature_k;
  d.effluent_temperature_k = (af * w.temperature_k + bf * op.base_temperature_k) / (af + bf);
  d.wastewater_flow_lpm = af;
  d.base_flow_lpm = bf;
  d.split = op.split;
  return d;
}

std::string WeightsLabel(const std::array<double, kNumPoints>& weights) {
  std::ostringstream os;
  os << weights[0] << '/' << weights[1] << '/' << weights[2];
  return os.str();
}

std::vector<StudyConfig> ThesisStudyConfigs() {
  std::vector<StudyConfig> c;
  for (StudyForm form : {StudyForm::kThesis, StudyForm::kInverted, StudyForm::kPh}) {
    for (const std::array<double, kNumPoints>& w :
         {std::array<double, kNumPoints>{0.333333, 0.333333, 0.333333},
          std::array<double, kNumPoints>{0.25, 0.25, 0.5},
          std::array<double, kNumPoints>{0.1, 0.4, 0.5}}) {
      c.push_back({.form = form, .weights = w});
    }
  }
  return c;
}

SetPoint SetPointAt(const FictitiousAcid& acid,
                    const EstimationData& data,
                    const StudyFitOptions& options) {
  SetPoint s;
  const SsinvInputs in{.wastewater_flow_lpm = data.wastewater_flow_lpm,
                       .temperature_k = data.effluent_temperature_k,
                       .base_concentration = options.base_concentration,
                       .denominator = SsinvDenominator::kListing};
  s.bf_lpm = SteadyStateBaseFlow(options.setpoint_ph, acid, in);
  // BF = AF [Af Ka u / (Ka u + 1) + Kw u - 1/u] / (1/u + bc), u = 10^p  [PMBC.BAS SSINV]
  //   dBF/dAf  = AF Ka u / (Ka u + 1) / den
  //   dBF/ddGf = AF Af u / (Ka u + 1)^2 dKa/ddGf / den,  dKa/ddGf = -Ka / (R T)
  const double t = in.temperature_k;
  const double ka = model::DissociationConstant(acid.dgf, t);
  const double u = std::pow(10.0, options.setpoint_ph);
  const double den = 1.0 / u + options.base_concentration;
  const double af = in.wastewater_flow_lpm;
  s.gradient(0) = af * ka * u / (ka * u + 1.0) / den;
  s.gradient(1) = af * acid.af * u / ((ka * u + 1.0) * (ka * u + 1.0)) *
                  (-ka / (model::kGasConstant * t)) / den;
  return s;
}

StudyFit FitForStudy(const EstimationData& data,
                     const StudyConfig& config,
                     const StudyFitOptions& options,
                     const FictitiousAcid& start) {
  StudyFit f = FitOnce(data, config, options, start);
  if (!options.delta_method || !f.usable) return f;
  // G = d(Af, dGf, BF_sp) / d(pH_1, pH_2, pH_3) by central differences of the whole fit;
  // Cov = sd^2 G G' (the readings' errors independent, of variance sd^2).
  const double h = options.delta_step_ph;
  Eigen::Matrix3d g;
  for (std::size_t j = 0; j < kNumPoints; ++j) {
    EstimationData up = data;
    EstimationData dn = data;
    up.ph[j] += h;
    dn.ph[j] -= h;
    const StudyFit fu = FitOnce(up, config, options, f.acid);
    const StudyFit fd = FitOnce(dn, config, options, f.acid);
    if (!fu.usable || !fd.usable) return f;
    g.col(static_cast<Eigen::Index>(j)) = (FitValues(fu) - FitValues(fd)) / (2.0 * h);
  }
  f.delta = options.ph_sd * options.ph_sd * g * g.transpose();
  f.has_delta = f.delta.allFinite();
  return f;
}

std::optional<std::string> Validate(const NoiseOptions& o) {
  if (!(o.meter_sd >= 0.0) || !Finite(o.meter_sd)) {
    return "meter noise sd " + Num(o.meter_sd) + " pH must be finite and >= 0";
  }
  return std::nullopt;
}

double ReadingSd(const NoiseOptions& o) {
  if (o.readings == ReadingKind::kRaw) return o.meter_sd;
  // Var y = a^2 Var u / (1 - (1 - a)^2) for y = a u + (1 - a) y and white u.
  return o.meter_sd * kFilterGain / std::sqrt(1.0 - (1.0 - kFilterGain) * (1.0 - kFilterGain));
}

ReadingNoise::ReadingNoise(const NoiseOptions& options, model::RandomStream& rng)
    : o_(options), rng_(rng) {}

double ReadingNoise::Raw() {
  if (o_.kind == NoiseKind::kRhinehart)
    return model::RhinehartGaussian(rng_.Uniform(), o_.meter_sd);
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Box-Muller: u1 on (0, 1] (Uniform is on [0, 1)), u2 on [0, 1).
  const double u1 = 1.0 - rng_.Uniform();
  const double u2 = rng_.Uniform();
  const double r = o_.meter_sd * std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
  has_spare_ = true;
  return r * std::cos(2.0 * std::numbers::pi * u2);
}

double ReadingNoise::Next() {
  if (o_.readings == ReadingKind::kRaw) return Raw();
  double y = 0.0;
  for (int k = 0; k < kFilterDraws; ++k) y = kFilterGain * Raw() + (1.0 - kFilterGain) * y;
  return y;
}

}  // namespace pmbc::estimation
