#include "estimation/identifiability.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "model/units.hpp"

namespace pmbc::estimation {
namespace {

bool Finite(double x) { return std::isfinite(x); }

//! Iteration cap of the profile's held fits [-].
constexpr int kHeldFitIterations = 200;

// A parameter in the coordinate the profile steps in: pKa_f at T_ref for dGf, log10 Af.
struct Coordinate {
  FitParameter parameter;
  double pka_per_dgf;  // 1 / (R T ln 10)

  double ToInternal(const FictitiousAcid& a) const {
    return parameter == FitParameter::kAf ? std::log10(a.af) : a.dgf * pka_per_dgf;
  }
  void Set(FictitiousAcid& a, double u) const {
    if (parameter == FitParameter::kAf) {
      a.af = std::pow(10.0, u);
    } else {
      a.dgf = u / pka_per_dgf;
    }
  }
  double Natural(double u) const {
    return parameter == FitParameter::kAf ? std::pow(10.0, u) : u / pka_per_dgf;
  }
};

// One side of the interval: the crossing of the deviance level, or the bound.
struct Side {
  bool ok = false;
  double u = 0.0;
  bool at_bound = false;
};

Side SearchSide(std::span<const Observation> obs,
                const EstimatorOptions& o,
                const EstimationResult& mle,
                const Coordinate& c,
                double direction,
                double bound,
                const ProfileOptions& po,
                int& fits) {
  Side s;
  const double u_hat = c.ToInternal(mle.acid);
  double inside = u_hat;
  FictitiousAcid acid_inside = mle.acid;
  double outside = 0.0;
  bool crossed = false;
  double step = po.initial_step;
  // The deviance at u, the held fit starting from the nearest point inside.
  const auto deviance = [&](double u, FictitiousAcid* acid, bool* ok) {
    FictitiousAcid start = acid_inside;
    c.Set(start, u);
    const HeldFit h = FitWithHeldParameter(obs, o, c.parameter, start);
    ++fits;
    *ok = h.ok;
    *acid = h.acid;
    return 2.0 * (h.cost - mle.cost);
  };
  for (int i = 0; i < po.max_steps; ++i) {
    double u = inside + direction * step;
    const bool last = direction > 0 ? u >= bound : u <= bound;
    if (last) u = bound;
    bool ok = false;
    FictitiousAcid a;
    const double d = deviance(u, &a, &ok);
    if (!ok) return s;
    if (d > po.deviance_level) {
      outside = u;
      crossed = true;
      break;
    }
    inside = u;
    acid_inside = a;
    if (last) {
      s.ok = true;
      s.u = bound;
      s.at_bound = true;
      return s;
    }
    step *= 2.0;
  }
  if (!crossed) return s;
  while (std::abs(outside - inside) > po.relative_tolerance * std::abs(outside - u_hat)) {
    const double mid = 0.5 * (inside + outside);
    bool ok = false;
    FictitiousAcid a;
    const double d = deviance(mid, &a, &ok);
    if (!ok) return s;
    if (d > po.deviance_level) {
      outside = mid;
    } else {
      inside = mid;
      acid_inside = a;
    }
  }
  s.ok = true;
  s.u = 0.5 * (inside + outside);
  return s;
}

}  // namespace

ProfileInterval ProfileLikelihoodInterval(std::span<const Observation> obs,
                                          const EstimatorOptions& o,
                                          const EstimationResult& mle,
                                          FitParameter parameter,
                                          const ProfileOptions& po) {
  if (o.residual != ResidualKind::kPh || o.loss != LossKind::kTrivial) {
    throw std::invalid_argument(
        "a profile likelihood needs the pH residual with the trivial loss (a likelihood)");
  }
  if (!(po.deviance_level > 0.0) || !(po.initial_step > 0.0) || po.max_steps < 1 ||
      !(po.relative_tolerance > 0.0)) {
    throw std::invalid_argument("profile options: level, step and tolerance must be > 0");
  }
  ProfileInterval p;
  if (!Finite(mle.cost) || !Finite(mle.acid.af) || !Finite(mle.acid.dgf) || !(mle.acid.af > 0.0)) {
    return p;
  }
  const Coordinate c{.parameter = parameter,
                     .pka_per_dgf = 1.0 / (model::kGasConstant * mle.temperature_k * model::kLn10)};
  // Start at half the Wald SE when the fit has one (never above the given step): the crossing
  // is then a few doublings away, and the held fits start near their optimum.
  ProfileOptions pw = po;
  if (mle.covariance.computed) {
    const double se = parameter == FitParameter::kAf
                          ? mle.covariance.af_standard_error / (mle.acid.af * model::kLn10)
                          : mle.covariance.dgf_standard_error * c.pka_per_dgf;
    if (se > 0.0 && Finite(se)) pw.initial_step = std::min(po.initial_step, 0.5 * se);
  }
  // Held fits far from the optimum can need more iterations than a full fit.
  EstimatorOptions oh = o;
  oh.max_iterations = std::max(o.max_iterations, kHeldFitIterations);
  const ParameterBounds& b = o.bounds;
  FictitiousAcid lo_acid{.af = b.af_min, .dgf = b.dgf_min};
  FictitiousAcid hi_acid{.af = b.af_max, .dgf = b.dgf_max};
  const double lo = c.ToInternal(lo_acid);
  const double hi = c.ToInternal(hi_acid);
  const Side down = SearchSide(obs, oh, mle, c, -1.0, lo, pw, p.fits);
  const Side up = SearchSide(obs, oh, mle, c, 1.0, hi, pw, p.fits);
  p.ok = down.ok && up.ok;
  if (down.ok) {
    p.lower = c.Natural(down.u);
    p.lower_at_bound = down.at_bound;
  }
  if (up.ok) {
    p.upper = c.Natural(up.u);
    p.upper_at_bound = up.at_bound;
  }
  return p;
}

Identifiability AssessIdentifiability(std::span<const Observation> obs,
                                      double ph_sd,
                                      const FictitiousAcid& start,
                                      const ProfileOptions& profile) {
  Identifiability a;
  EstimatorOptions o;
  o.residual = ResidualKind::kPh;
  o.ph_sd = ph_sd;
  o.covariance_scaling = CovarianceScaling::kRaw;
  a.fit = EstimateObservations(obs, o, start);
  const CovarianceResult& cov = a.fit.covariance;
  if (cov.singular_value_ratio > 0.0) {
    a.cond_jtj = 1.0 / (cov.singular_value_ratio * cov.singular_value_ratio);
  }
  if (cov.computed) {
    a.correlation = cov.covariance(0, 1) / std::sqrt(cov.covariance(0, 0) * cov.covariance(1, 1));
  }
  std::ostringstream why;
  switch (a.fit.status) {
    case EstimationStatus::kFailed:
      why << "the pH-residual fit failed: " << a.fit.message;
      break;
    case EstimationStatus::kRankDeficient:
      why << "the Jacobian is rank-deficient (sigma_min/sigma_max " << cov.singular_value_ratio
          << "): the readings fix at most one combination of Af and dGf";
      break;
    case EstimationStatus::kOnBound:
      why << "the best fit lies on the bound " << ToString(a.fit.bounds) << " of the parameter box";
      break;
    case EstimationStatus::kConverged: {
      a.af = ProfileLikelihoodInterval(obs, o, a.fit, FitParameter::kAf, profile);
      a.dgf = ProfileLikelihoodInterval(obs, o, a.fit, FitParameter::kDgf, profile);
      const auto describe =
          [&why](
              const ProfileInterval& p, const char* name, const char* unit, double lo, double hi) {
            if (!p.ok) {
              why << "the profile of " << name << " could not be evaluated";
            } else if (p.lower_at_bound || p.upper_at_bound) {
              why << "the 95 % profile-likelihood interval of " << name << " reaches the box ("
                  << (p.lower_at_bound ? lo : p.lower) << " to "
                  << (p.upper_at_bound ? hi : p.upper) << " " << unit << ")";
            }
          };
      describe(a.dgf, "dGf", "cal/mol", o.bounds.dgf_min, o.bounds.dgf_max);
      if (why.tellp() == 0) describe(a.af, "Af", "mol/L", o.bounds.af_min, o.bounds.af_max);
      break;
    }
  }
  a.reason = why.str();
  a.identifiable = a.fit.status == EstimationStatus::kConverged && a.reason.empty();
  return a;
}

std::optional<std::string> Validate(const IdentifiabilityOptions& o) {
  if (auto e = Validate(o.wastewater)) return e;
  if (auto e = Validate(o.operating_point)) return e;
  if (o.mid_ph.empty() || o.out_ph.empty()) {
    return std::string("the map needs at least one midpoint and one effluent pH");
  }
  for (const std::vector<double>* v : {&o.mid_ph, &o.out_ph}) {
    for (double x : *v) {
      if (!(x >= 0.0 && x <= 14.0)) return "map pH position outside 0-14";
    }
  }
  if (o.weight_sets.empty()) return std::string("the map needs at least one weight set");
  for (const auto& w : o.weight_sets) {
    double sum = 0.0;
    for (double x : w) {
      if (!(x >= 0.0) || !Finite(x)) return std::string("weights must be finite and >= 0");
      sum += x;
    }
    if (!(sum > 0.0)) return std::string("at least one weight of a set must be > 0");
  }
  if (!(o.ph_sd > 0.0) || !Finite(o.ph_sd)) return std::string("pH sd must be > 0");
  return std::nullopt;
}

std::vector<IdentifiabilityCell> IdentifiabilityMap(const IdentifiabilityOptions& o) {
  if (auto e = Validate(o)) throw std::invalid_argument(*e);
  std::vector<IdentifiabilityCell> cells;
  StudyFitOptions fo;
  fo.ph_sd = o.ph_sd;
  fo.setpoint_ph = o.setpoint_ph;
  fo.base_concentration = o.base_concentration;
  // The base flow that brings the wastewater to each position (shared by weight sets).
  std::vector<std::optional<double>> f_mid, f_out;
  for (double p : o.mid_ph) f_mid.push_back(BaseFlowForPh(o.wastewater, o.operating_point, p));
  for (double p : o.out_ph) f_out.push_back(BaseFlowForPh(o.wastewater, o.operating_point, p));
  const double true_bf =
      BaseFlowForPh(o.wastewater, o.operating_point, o.setpoint_ph).value_or(kStudyNaN);
  for (const auto& w : o.weight_sets) {
    for (std::size_t io = 0; io < o.out_ph.size(); ++io) {
      for (std::size_t im = 0; im < o.mid_ph.size(); ++im) {
        IdentifiabilityCell c;
        c.mid_ph = o.mid_ph[im];
        c.out_ph = o.out_ph[io];
        c.weights = w;
        c.operating_point = o.operating_point;
        if (!f_mid[im] || !f_out[io]) {
          c.unreachable = "pH not reachable with this wastewater and titrant";
        } else if (*f_mid[im] > *f_out[io]) {
          c.unreachable = "midpoint above effluent: the split would exceed 1";
        } else if (!(*f_out[io] > 0.0)) {
          c.unreachable = "no base: the split is undefined";
        } else {
          c.reachable = true;
          c.operating_point.base_flow_lpm = *f_out[io];
          c.operating_point.split = *f_mid[im] / *f_out[io];
          c.readings = TrueReadings(o.wastewater, c.operating_point);
          const std::array<Observation, kNumPoints> obs = Observations(c.readings, w);
          c.assessment = AssessIdentifiability(obs, o.ph_sd, FictitiousAcid{}, o.profile);
          const EstimationResult& f = c.assessment.fit;
          const SetPoint sp = SetPointAt(f.acid, c.readings, fo);
          c.bf_sp_lpm = sp.bf_lpm;
          c.true_bf_lpm = true_bf;
          c.bf_sp_error_lpm = sp.bf_lpm - true_bf;
          if (f.covariance.computed) {
            c.se_af = f.covariance.af_standard_error;
            c.se_dgf = f.covariance.dgf_standard_error;
            c.se_bf_sp = std::sqrt(sp.gradient.dot(f.covariance.covariance * sp.gradient));
          }
        }
        cells.push_back(std::move(c));
      }
    }
  }
  return cells;
}

}  // namespace pmbc::estimation
