// The replay study: the refits of every instant of a recorded closed-loop run where the
// estimator ran, four ways (the controller's readings, the true pH, the true flows, noise-free),
// and their summary per config. [docs/estimation.md section 10]
#include "estimation/estimator_replay.hpp"

#include <algorithm>
#include <cmath>

namespace pmbc::estimation {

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

ReplayFits FitReplay(const std::vector<ReplayInstant>& instants,
                     const std::vector<StudyConfig>& configs,
                     const StudyFitOptions& options) {
  ReplayFits r;
  r.fits.resize(instants.size());
  r.matches.assign(configs.size(), 0);
  for (std::size_t i = 0; i < instants.size(); ++i) {
    for (std::size_t c = 0; c < configs.size(); ++c) {
      r.fits[i].push_back(FitReplayInstant(instants[i], configs[c], options));
      const StudyFit& f = r.fits[i].back().controller;
      if (f.acid.af == instants[i].after.af && f.acid.dgf == instants[i].after.dgf) ++r.matches[c];
    }
  }
  return r;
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
