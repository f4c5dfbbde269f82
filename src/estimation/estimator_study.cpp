#include "estimation/estimator_study.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>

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
    eo.covariance_scaling = config.form == StudyForm::kPh ? CovarianceScaling::kRaw
                                                          : CovarianceScaling::kResidualVariance;
    eo.weights = config.weights;
    eo.ph_sd = options.ph_sd;
    const EstimationResult r = Estimate(data, eo, start);
    f.acid = r.acid;
    f.status = r.status;
    f.usable = r.usable();
    f.singular_value_ratio = r.covariance.singular_value_ratio;
    f.reported_quantile = config.form == StudyForm::kPh ? kZ95 : kT95OneDof;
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

Eigen::Vector3d Values(const StudyFit& f) { return {f.acid.af, f.acid.dgf, f.bf_sp_lpm}; }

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

StudyForm ParseStudyForm(const std::string& name) {
  if (name == "thesis") return StudyForm::kThesis;
  if (name == "inverted") return StudyForm::kInverted;
  if (name == "ph") return StudyForm::kPh;
  throw std::invalid_argument("unknown estimator form '" + name +
                              "'; choose thesis, inverted or ph");
}

std::string ToString(StudyForm form) {
  switch (form) {
    case StudyForm::kThesis:
      return "thesis";
    case StudyForm::kInverted:
      return "inverted";
    case StudyForm::kPh:
      return "ph";
  }
  return "?";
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
    g.col(static_cast<Eigen::Index>(j)) = (Values(fu) - Values(fd)) / (2.0 * h);
  }
  f.delta = options.ph_sd * options.ph_sd * g * g.transpose();
  f.has_delta = f.delta.allFinite();
  return f;
}

NoiseKind ParseNoiseKind(const std::string& name) {
  if (name == "rhinehart") return NoiseKind::kRhinehart;
  if (name == "box-muller") return NoiseKind::kBoxMuller;
  throw std::invalid_argument("unknown noise '" + name + "'; choose rhinehart or box-muller");
}

std::string ToString(NoiseKind kind) {
  return kind == NoiseKind::kRhinehart ? "rhinehart" : "box-muller";
}

ReadingKind ParseReadingKind(const std::string& name) {
  if (name == "filtered") return ReadingKind::kFiltered;
  if (name == "raw") return ReadingKind::kRaw;
  throw std::invalid_argument("unknown readings '" + name + "'; choose filtered or raw");
}

std::string ToString(ReadingKind kind) {
  return kind == ReadingKind::kFiltered ? "filtered" : "raw";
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

SampleStats Summarize(std::span<const double> x, double reference) {
  SampleStats s;
  s.n = static_cast<int>(x.size());
  s.reference = reference;
  if (x.empty()) return s;
  const double n = static_cast<double>(x.size());
  double sum = 0.0;
  for (double v : x) sum += v;
  s.mean = sum / n;
  s.bias = s.mean - reference;
  double m2 = 0.0, m4 = 0.0, mse = 0.0;
  for (double v : x) {
    const double d = v - s.mean;
    m2 += d * d;
    m4 += d * d * d * d;
    mse += (v - reference) * (v - reference);
  }
  mse /= n;
  s.rmse = std::sqrt(mse);
  if (x.size() < 2) return s;
  const double var = m2 / (n - 1.0);
  s.sd = std::sqrt(var);
  s.bias_mcse = s.sd / std::sqrt(n);
  m4 /= n;
  if (s.sd > 0.0) {
    const double var_s2 = std::max(0.0, (m4 - var * var * (n - 3.0) / (n - 1.0)) / n);
    s.sd_mcse = std::sqrt(var_s2) / (2.0 * s.sd);
  } else {
    s.sd_mcse = 0.0;
  }
  double ss = 0.0;
  for (double v : x) {
    const double e = (v - reference) * (v - reference) - mse;
    ss += e * e;
  }
  const double mse_mcse = std::sqrt(ss / (n * (n - 1.0)));
  s.rmse_mcse = s.rmse > 0.0 ? mse_mcse / (2.0 * s.rmse) : 0.0;
  return s;
}

Proportion MakeProportion(int hits, int n) {
  Proportion p;
  p.n = n;
  p.hits = hits;
  if (n > 0) {
    p.p = static_cast<double>(hits) / n;
    p.mcse = std::sqrt(p.p * (1.0 - p.p) / n);
  }
  return p;
}

std::optional<std::string> Validate(const MonteCarloOptions& o) {
  if (auto e = Validate(o.wastewater)) return e;
  if (auto e = Validate(o.operating_point)) return e;
  if (auto e = Validate(o.noise)) return e;
  if (o.configs.empty()) return std::string("no estimator configurations to study");
  for (const StudyConfig& c : o.configs) {
    double sum = 0.0;
    for (double w : c.weights) {
      if (!(w >= 0.0) || !Finite(w)) return "weight " + Num(w) + " must be finite and >= 0";
      sum += w;
    }
    if (!(sum > 0.0)) return std::string("at least one weight of a set must be > 0");
  }
  if (o.replicates < 2) return "replicates " + std::to_string(o.replicates) + " must be >= 2";
  if (o.fit_sd_override && (!(*o.fit_sd_override > 0.0) || !Finite(*o.fit_sd_override))) {
    return "fit sd " + Num(*o.fit_sd_override) + " pH must be > 0";
  }
  if (!o.fit_sd_override && !(ReadingSd(o.noise) > 0.0)) {
    return std::string("with no noise (meter sd 0) give the fit's sd explicitly");
  }
  return std::nullopt;
}

MonteCarloResult RunMonteCarlo(const MonteCarloOptions& o,
                               const std::function<void(const ReplicateFit&)>& observer) {
  if (auto e = Validate(o)) throw std::invalid_argument(*e);
  MonteCarloResult res;
  res.truth = TrueReadings(o.wastewater, o.operating_point);
  res.reading_sd = ReadingSd(o.noise);
  res.fit_sd = o.fit_sd_override.value_or(res.reading_sd);
  StudyFitOptions fo = o.fit;
  fo.ph_sd = res.fit_sd;
  res.true_bf_for_setpoint =
      BaseFlowForPh(o.wastewater, o.operating_point, fo.setpoint_ph).value_or(kStudyNaN);

  const std::size_t nc = o.configs.size();
  struct Acc {
    std::array<std::vector<double>, 3> values;
    std::array<int, 3> hits_rep{}, n_rep{}, hits_delta{}, n_delta{};
    std::array<double, 3> var_rep{}, var_delta{};
    int joint_rep_hits = 0, joint_rep_n = 0, joint_delta_hits = 0, joint_delta_n = 0;
  };
  std::vector<Acc> acc(nc);
  res.configs.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    res.configs[c].config = o.configs[c];
    res.configs[c].reference = FitForStudy(res.truth, o.configs[c], fo, o.initial_acid);
    for (auto& v : acc[c].values) v.reserve(static_cast<std::size_t>(o.replicates));
  }

  // Is `f`'s interval for quantity q hit, and the joint ellipse in (Af, dGf)?
  const auto covered = [](const Eigen::Vector3d& est,
                          const Eigen::Vector3d& ref,
                          const Eigen::Matrix3d& cov,
                          double q,
                          int i) { return std::abs(est(i) - ref(i)) <= q * std::sqrt(cov(i, i)); };
  const auto in_ellipse = [](const Eigen::Vector3d& est,
                             const Eigen::Vector3d& ref,
                             const Eigen::Matrix3d& cov,
                             double threshold) {
    const Eigen::Vector2d d = (est - ref).head<2>();
    const Eigen::Matrix2d c = cov.topLeftCorner<2, 2>();
    const double det = c.determinant();
    if (!(det > 0.0)) return false;
    return d.dot(c.inverse() * d) <= threshold;
  };

  for (int k = 0; k < o.replicates; ++k) {
    model::Pcg64Random rng(o.seed, static_cast<std::uint64_t>(k));
    ReadingNoise noise(o.noise, rng);
    EstimationData d = res.truth;
    for (double& ph : d.ph) ph += noise.Next();
    for (std::size_t c = 0; c < nc; ++c) {
      ConfigStudy& cs = res.configs[c];
      Acc& a = acc[c];
      const FictitiousAcid start = cs.reference.usable ? cs.reference.acid : o.initial_acid;
      const StudyFit f = FitForStudy(d, o.configs[c], fo, start);
      ++cs.fits;
      switch (f.status) {
        case EstimationStatus::kConverged:
          ++cs.converged;
          break;
        case EstimationStatus::kOnBound:
          ++cs.on_bound;
          break;
        case EstimationStatus::kRankDeficient:
          ++cs.rank_deficient;
          break;
        case EstimationStatus::kFailed:
          ++cs.failed;
          break;
      }
      if (observer) observer(ReplicateFit{.replicate = k, .config = c, .ph = d.ph, .fit = f});
      if (!f.usable) continue;
      ++cs.used;
      const Eigen::Vector3d est = Values(f);
      const Eigen::Vector3d ref = Values(cs.reference);
      for (int i = 0; i < 3; ++i) {
        const auto q = static_cast<std::size_t>(i);
        a.values[q].push_back(est(i));
        if (f.has_reported) {
          ++a.n_rep[q];
          a.var_rep[q] += f.reported(i, i);
          if (covered(est, ref, f.reported, f.reported_quantile, i)) ++a.hits_rep[q];
        }
        if (f.has_delta) {
          ++a.n_delta[q];
          a.var_delta[q] += f.delta(i, i);
          if (covered(est, ref, f.delta, kZ95, i)) ++a.hits_delta[q];
        }
      }
      if (f.has_reported) {
        ++a.joint_rep_n;
        const double thr = f.reported_quantile == kZ95 ? kChiSquare95TwoDof : kJoint95OneDof;
        if (in_ellipse(est, ref, f.reported, thr)) ++a.joint_rep_hits;
      }
      if (f.has_delta) {
        ++a.joint_delta_n;
        if (in_ellipse(est, ref, f.delta, kChiSquare95TwoDof)) ++a.joint_delta_hits;
      }
    }
  }

  for (std::size_t c = 0; c < nc; ++c) {
    ConfigStudy& cs = res.configs[c];
    const Acc& a = acc[c];
    const Eigen::Vector3d ref = Values(cs.reference);
    QuantityStudy* q[3] = {&cs.af, &cs.dgf, &cs.bf_sp};
    for (std::size_t i = 0; i < 3; ++i) {
      q[i]->stats = Summarize(a.values[i], ref(static_cast<Eigen::Index>(i)));
      q[i]->coverage_reported = MakeProportion(a.hits_rep[i], a.n_rep[i]);
      q[i]->coverage_delta = MakeProportion(a.hits_delta[i], a.n_delta[i]);
      if (a.n_rep[i] > 0) q[i]->rms_se_reported = std::sqrt(a.var_rep[i] / a.n_rep[i]);
      if (a.n_delta[i] > 0) q[i]->rms_se_delta = std::sqrt(a.var_delta[i] / a.n_delta[i]);
    }
    cs.joint_reported = MakeProportion(a.joint_rep_hits, a.joint_rep_n);
    cs.joint_delta = MakeProportion(a.joint_delta_hits, a.joint_delta_n);
  }
  return res;
}

EstimationData NoiseFreeReadings(const std::array<double, kNumPoints>& true_ph,
                                 double wastewater_flow_lpm,
                                 double base_flow_lpm,
                                 double split,
                                 double base_concentration,
                                 double influent_temperature_k,
                                 double effluent_temperature_k) {
  EstimationData d;
  const double af = wastewater_flow_lpm;
  const double bf1 = split * base_flow_lpm;
  d.ph = true_ph;
  d.base = {0.0,
            base_concentration * bf1 / (af + bf1),
            base_concentration * base_flow_lpm / (af + base_flow_lpm)};
  d.influent_temperature_k = influent_temperature_k;
  d.effluent_temperature_k = effluent_temperature_k;
  d.wastewater_flow_lpm = af;
  d.base_flow_lpm = base_flow_lpm;
  d.split = split;
  return d;
}

ReplayFit FitReplayInstant(const ReplayInstant& instant,
                           const StudyConfig& config,
                           const StudyFitOptions& options) {
  return ReplayFit{
      .controller = FitForStudy(instant.controller, config, options, instant.previous),
      .true_ph = FitForStudy(instant.true_ph, config, options, instant.previous),
      .true_flows = FitForStudy(instant.true_flows, config, options, instant.previous),
      .noise_free = FitForStudy(instant.noise_free, config, options, instant.previous)};
}

double OutOfStep(const ReplayInstant& instant) {
  double m = 0.0;
  for (std::size_t j = 0; j < kNumPoints; ++j) {
    m = std::max(m, std::abs(instant.controller.ph[j] - instant.true_ph.ph[j]));
  }
  return m;
}

std::vector<ReplaySummary> SummarizeReplay(const std::vector<StudyConfig>& configs,
                                           const std::vector<ReplayInstant>& instants,
                                           const std::vector<std::vector<ReplayFit>>& fits,
                                           double out_of_step_ph) {
  if (instants.size() != fits.size()) {
    throw std::invalid_argument("SummarizeReplay: one row of fits per instant");
  }
  std::vector<ReplaySummary> out;
  for (std::size_t c = 0; c < configs.size(); ++c) {
    ReplaySummary s;
    s.config = configs[c];
    double sa = 0.0, sd = 0.0, sb = 0.0, sbt = 0.0, sbi = 0.0, sbo = 0.0;
    double ma = 0.0, md = 0.0, mb = 0.0;
    int hits_af = 0, hits_dgf = 0, n_cov = 0, n_true = 0, n_flows = 0;
    double sbf = 0.0;
    for (std::size_t i = 0; i < fits.size(); ++i) {
      const ReplayFit& f = fits[i].at(c);
      ++s.instants;
      if (!f.noise_free.usable) {
        ++s.noise_free_unusable;
        continue;
      }
      if (!f.controller.usable) {
        ++s.controller_unusable;
        continue;
      }
      ++s.both_usable;
      const double da = std::log(f.controller.acid.af / f.noise_free.acid.af);
      const double dd = f.controller.acid.dgf - f.noise_free.acid.dgf;
      const double db = f.controller.bf_sp_lpm - f.noise_free.bf_sp_lpm;
      sa += da * da;
      sd += dd * dd;
      sb += db * db;
      ma = std::max(ma, std::abs(da));
      md = std::max(md, std::abs(dd));
      mb = std::max(mb, std::abs(db));
      if (f.true_ph.usable) {
        const double dt = f.true_ph.bf_sp_lpm - f.noise_free.bf_sp_lpm;
        sbt += dt * dt;
        ++n_true;
      }
      if (f.true_flows.usable) {
        const double df = f.true_flows.bf_sp_lpm - f.noise_free.bf_sp_lpm;
        sbf += df * df;
        ++n_flows;
      }
      if (OutOfStep(instants[i]) <= out_of_step_ph) {
        ++s.in_step;
        sbi += db * db;
      } else {
        ++s.out_of_step;
        sbo += db * db;
      }
      if (f.controller.has_reported) {
        ++n_cov;
        const double q = f.controller.reported_quantile;
        if (std::abs(f.controller.acid.af - f.noise_free.acid.af) <=
            q * std::sqrt(f.controller.reported(0, 0))) {
          ++hits_af;
        }
        if (std::abs(dd) <= q * std::sqrt(f.controller.reported(1, 1))) ++hits_dgf;
      }
    }
    if (s.both_usable > 0) {
      const double n = s.both_usable;
      s.rms_dlog_af = std::sqrt(sa / n);
      s.rms_ddgf = std::sqrt(sd / n);
      s.rms_dbf = std::sqrt(sb / n);
      s.max_dlog_af = ma;
      s.max_ddgf = md;
      s.max_dbf = mb;
    }
    if (n_true > 0) s.rms_dbf_true_ph = std::sqrt(sbt / n_true);
    if (n_flows > 0) s.rms_dbf_true_flows = std::sqrt(sbf / n_flows);
    if (s.in_step > 0) s.rms_dbf_in_step = std::sqrt(sbi / s.in_step);
    if (s.out_of_step > 0) s.rms_dbf_out_of_step = std::sqrt(sbo / s.out_of_step);
    s.covered_af = MakeProportion(hits_af, n_cov);
    s.covered_dgf = MakeProportion(hits_dgf, n_cov);
    out.push_back(s);
  }
  return out;
}

}  // namespace pmbc::estimation
