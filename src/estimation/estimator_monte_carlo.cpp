// The Monte Carlo study of the estimators: replicate readings drawn with the pH-meter noise,
// the fits of every config, and their bias, sd, RMSE and coverage with Monte Carlo standard
// errors. [W89 6.8; docs/estimation.md section 10]
#include "estimation/estimator_monte_carlo.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pmbc::estimation {
namespace {

bool Finite(double x) { return std::isfinite(x); }

std::string Num(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

}  // namespace

EstimatorAccuracy Summarize(std::span<const double> x, double reference) {
  EstimatorAccuracy s;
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
      const Eigen::Vector3d est = FitValues(f);
      const Eigen::Vector3d ref = FitValues(cs.reference);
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
    const Eigen::Vector3d ref = FitValues(cs.reference);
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

}  // namespace pmbc::estimation
