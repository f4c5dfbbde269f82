// The Markdown summaries of `pmbc estimator-study` (Monte Carlo, identifiability, replay).
// [docs/estimation.md section 10]
#include "estimation/estimator_study_summary.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace pmbc::estimation {
namespace {

std::string Sig(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

// "v ± m" with m to 2 significant digits and v to the same decimal place (at least 3 digits).
std::string PlusMinus(double v, double m) {
  if (!std::isfinite(v)) return "-";
  if (!std::isfinite(m) || m <= 0.0) return Sig(v, 4);
  return Sig(v, 4) + " ± " + Sig(m, 2);
}

std::string Percent(const Proportion& p) {
  if (p.n == 0) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f ± %.1f %%", 100.0 * p.p, 100.0 * p.mcse);
  return buf;
}

std::string WastewaterLine(const TrueWastewater& w, const OperatingPoint& op) {
  std::ostringstream os;
  os << "wastewater: weak acid " << Sig(w.composition.weak_acid, 6) << ", strong acid "
     << Sig(w.composition.strong_acid, 6) << ", salt " << Sig(w.composition.salt, 6)
     << " mol/L, dG " << Sig(w.dg_cal_per_mol, 6) << " cal/mol, T " << Sig(w.temperature_k, 6)
     << " K; AF " << Sig(op.wastewater_flow_lpm, 6) << " L/min, bc "
     << Sig(op.base_concentration, 6) << " mol/L";
  return os.str();
}

double TrueBf(const std::vector<IdentifiabilityCell>& cells) {
  for (const auto& c : cells) {
    if (c.reachable) return c.true_bf_lpm;
  }
  return kStudyNaN;
}

}  // namespace

std::string MonteCarloMarkdown(const MonteCarloOptions& o, const MonteCarloResult& r) {
  std::ostringstream md;
  md << "## pmbc estimator-study --mode monte-carlo\n\n"
     << WastewaterLine(o.wastewater, o.operating_point) << "; BF "
     << Sig(o.operating_point.base_flow_lpm, 6) << " L/min, split "
     << Sig(o.operating_point.split, 6) << "\n\n"
     << "noise-free readings (in/mid/out): pH " << Sig(r.truth.ph[0], 5) << " / "
     << Sig(r.truth.ph[1], 5) << " / " << Sig(r.truth.ph[2], 5) << ", base 0 / "
     << Sig(r.truth.base[1], 5) << " / " << Sig(r.truth.base[2], 5) << " mol/L\n\n"
     << "noise: " << ToString(o.noise.kind) << ", " << ToString(o.noise.readings)
     << " readings of sd " << Sig(r.reading_sd, 6) << " pH (meter sd " << Sig(o.noise.meter_sd, 6)
     << "); pH residual's sd " << Sig(r.fit_sd, 6) << " pH; " << o.replicates
     << " replicates, seed " << o.seed
     << " (PCG64, stream = replicate; every form sees the same readings)\n\n"
     << "base flow that brings the true effluent to pH " << Sig(o.fit.setpoint_ph, 4)
     << " at this split: " << Sig(r.true_bf_for_setpoint, 6) << " L/min\n\n"
     << "Reference = the form's noise-free fit. Coverage of 95 % intervals: reported = the "
        "estimator's covariance ("
     << ToString(o.fit.covariance)
     << (o.fit.covariance == CovarianceScaling::kResidualVariance ? ", t(1) = 12.71" : ", z")
     << "; thesis: none), delta = the fit differentiated with respect to the readings (z).\n";
  const std::pair<const char*, const QuantityStudy ConfigStudy::*> qs[] = {
      {"Af [mol/L]", &ConfigStudy::af},
      {"dGf [cal/mol]", &ConfigStudy::dgf},
      {"BF_sp = SSINV(setpoint) [L/min]", &ConfigStudy::bf_sp}};
  for (const auto& [title, member] : qs) {
    md << "\n### " << title << "\n\n"
       << "| form | weights | used | reference | bias ± MCSE | sd ± MCSE | RMSE ± MCSE | "
          "coverage reported | coverage delta | rms SE / sd (reported, delta) |\n"
       << "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const ConfigStudy& c : r.configs) {
      const QuantityStudy& q = c.*member;
      const EstimatorAccuracy& s = q.stats;
      md << "| " << ToString(c.config.form) << " | " << WeightsLabel(c.config.weights) << " | "
         << s.n << " | " << Sig(s.reference, 6) << " | " << PlusMinus(s.bias, s.bias_mcse) << " | "
         << PlusMinus(s.sd, s.sd_mcse) << " | " << PlusMinus(s.rmse, s.rmse_mcse) << " | "
         << Percent(q.coverage_reported) << " | " << Percent(q.coverage_delta) << " | "
         << Sig(q.rms_se_reported / s.sd, 3) << ", " << Sig(q.rms_se_delta / s.sd, 3) << " |\n";
    }
  }
  md << "\n### Outcomes and joint coverage of (Af, dGf)\n\n"
     << "| form | weights | noise-free fit | converged | on bound | rank-deficient | failed | "
        "joint reported | joint delta |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const ConfigStudy& c : r.configs) {
    md << "| " << ToString(c.config.form) << " | " << WeightsLabel(c.config.weights) << " | "
       << ToString(c.reference.status) << " | " << c.converged << " | " << c.on_bound << " | "
       << c.rank_deficient << " | " << c.failed << " | " << Percent(c.joint_reported) << " | "
       << Percent(c.joint_delta) << " |\n";
  }
  return md.str();
}

std::string IdentifiabilityMarkdown(const IdentifiabilityOptions& o,
                                    const std::vector<IdentifiabilityCell>& cells) {
  std::ostringstream md;
  md << "## pmbc estimator-study --mode identifiability\n\n"
     << WastewaterLine(o.wastewater, o.operating_point) << "; readings' sd " << Sig(o.ph_sd, 6)
     << " pH; pH residual (likelihood), noise-free readings at each position\n\n"
     << "Cells: dGf's 95 % profile-likelihood half-width [cal/mol] (\"open\": the interval "
        "reaches the box 0-20000 cal/mol or the fit is not usable; \"-\": the position is not "
        "reachable, midpoint above effluent). Second table: the error of the base set point "
        "SSINV(setpoint) of the noise-free fit against the base flow that brings the true "
        "effluent to the setpoint ("
     << Sig(cells.empty() ? kStudyNaN : TrueBf(cells), 6)
     << " L/min), in % (the model's error when it extrapolates from readings taken there). "
        "Third: log10 cond(J'J) of the column-scaled Jacobian.\n";
  const std::size_t nm = o.mid_ph.size(), no = o.out_ph.size();
  const char* titles[] = {
      ": dGf profile half-width [cal/mol]", ": BF_sp error [%]", ": log10 cond(J'J)"};
  for (std::size_t w = 0; w < o.weight_sets.size(); ++w) {
    int reach = 0, ident = 0;
    for (int table = 0; table < 3; ++table) {
      md << "\n### weights " << WeightsLabel(o.weight_sets[w]) << titles[table]
         << "\n\n| effluent \\ midpoint |";
      for (double m : o.mid_ph) md << " " << Sig(m, 4) << " |";
      md << "\n|---|";
      for (std::size_t i = 0; i < nm; ++i) md << "---|";
      md << "\n";
      for (std::size_t io = 0; io < no; ++io) {
        md << "| " << Sig(o.out_ph[io], 4) << " |";
        for (std::size_t im = 0; im < nm; ++im) {
          const auto& c = cells[w * nm * no + io * nm + im];
          const Identifiability& id = c.assessment;
          std::string cell = "-";
          if (c.reachable) {
            if (table == 0) {
              ++reach;
              if (id.identifiable) ++ident;
              cell = id.identifiable ? Sig(0.5 * (id.dgf.upper - id.dgf.lower), 3) : "open";
            } else if (table == 1) {
              cell = Sig(100.0 * c.bf_sp_error_lpm / c.true_bf_lpm, 2);
            } else {
              cell = std::isfinite(id.cond_jtj) ? Sig(std::log10(id.cond_jtj), 2) : "inf";
            }
          }
          md << " " << cell << " |";
        }
        md << "\n";
      }
      if (table == 0) {
        md << "\nidentifiable at " << ident << " of " << reach << " reachable positions\n";
      }
    }
  }
  return md.str();
}

std::string ReplayMarkdown(const std::string& run_path,
                           const std::vector<ReplayInstant>& instants,
                           const std::vector<ReplaySummary>& summaries,
                           const std::vector<int>& matches,
                           double out_of_step_ph) {
  std::ostringstream md;
  md << "## pmbc estimator-study --mode replay\n\n"
     << "run: " << run_path << ", " << instants.size() << " passes with adapted = 1 ("
     << Sig(instants.front().time_s, 6) << "-" << Sig(instants.back().time_s, 6) << " s)\n\n"
     << "Each pass refitted four ways: controller = the filtered readings, CalBase's e and "
        "the filtered flows (what the controller fitted); true pH = the true pH with the "
        "controller's e and flows; true flows = the filtered readings with the steady-state e "
        "of the true flows; noise-free = the true pH with the steady-state e of the true "
        "flows. Differences controller minus noise-free, over passes where both fits "
        "are usable; out of step: max |pH_filt - pH_true| > "
     << Sig(out_of_step_ph, 3) << " pH.\n\n"
     << "| form | weights | usable both | controller unusable | noise-free unusable | "
        "rms dln(Af) | rms ddGf [cal/mol] | rms dBF_sp [L/min] | rms dBF_sp, true pH | "
        "rms dBF_sp, true flows | rms dBF_sp in step (n) | out of step (n) | noise-free inside "
        "95 % (Af, dGf) | refit = run's model |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t c = 0; c < summaries.size(); ++c) {
    const ReplaySummary& s = summaries[c];
    md << "| " << ToString(s.config.form) << " | " << WeightsLabel(s.config.weights) << " | "
       << s.both_usable << " | " << s.controller_unusable << " | " << s.noise_free_unusable << " | "
       << Sig(s.rms_dlog_af, 3) << " | " << Sig(s.rms_ddgf, 3) << " | " << Sig(s.rms_dbf, 3)
       << " | " << Sig(s.rms_dbf_true_ph, 3) << " | " << Sig(s.rms_dbf_true_flows, 3) << " | "
       << Sig(s.rms_dbf_in_step, 3) << " (" << s.in_step << ") | " << Sig(s.rms_dbf_out_of_step, 3)
       << " (" << s.out_of_step << ") | " << Percent(s.covered_af) << ", " << Percent(s.covered_dgf)
       << " | " << matches[c] << " of " << instants.size() << " |\n";
  }
  return md.str();
}

}  // namespace pmbc::estimation
