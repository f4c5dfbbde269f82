// `pmbc estimator-study`: how well the controller's two parameters are identified.
//   --mode monte-carlo      bias, sd and RMSE of Af, dGf and BF_sp with their Monte Carlo
//                           standard errors, and the coverage of 95 % intervals, per
//                           estimator form and weight set, at one wastewater and operating point
//   --mode identifiability  cond(J'J), corr(Af, dGf) and profile-likelihood intervals over a
//                           map of midpoint and effluent pH positions
//   --mode replay           each fit along a recorded run (pmbc run --out) against the
//                           noise-free fit at that instant
// A CSV (--out) and a Markdown summary on standard output. [docs/cli.md, docs/estimation.md]
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "atomic_file.hpp"
#include "cli_error.hpp"
#include "commands.hpp"
#include "csv.hpp"
#include "estimation/estimator_study.hpp"
#include "estimation/identifiability.hpp"
#include "estimation_io.hpp"

namespace pmbc::app {
namespace {

using estimation::ConfigStudy;
using estimation::StudyConfig;
using estimation::StudyFit;

struct StudyArgs {
  std::string mode = "monte-carlo";
  std::string out_path;
  std::string summary_path;
  // the wastewater and operating point
  std::string weak_acid = "0.05", strong_acid = "0.0055", salt = "0.005", dg = "5000";
  std::string temperature = "298";
  std::string wastewater_flow = "2", base_flow = "1.11", split = "0.6";
  std::string base_concentration = "0.1", setpoint = "7";
  std::string forms = "thesis,inverted,ph";
  std::string weight_sets = "0.333333/0.333333/0.333333,0.25/0.25/0.5,0.1/0.4/0.5";
  // monte-carlo
  std::string replicates = "2000", seed = "1", noise = "rhinehart", readings = "filtered";
  std::string meter_sd = "0.12", fit_sd;
  std::string fits_out;
  bool no_delta = false;
  // identifiability
  std::string mid_ph = "2.5:11.5:0.5", out_ph = "3:12:0.5", ph_sd = "0.0785584";
  // replay
  std::string run_path, from, to, out_of_step;
};

// Which flags belong to which mode (a flag of another mode is an error).
struct ModeFlags {
  std::vector<CLI::Option*> monte_carlo, identifiability, replay, not_replay, not_monte_carlo,
      not_identifiability;
};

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

std::string Percent(const estimation::Proportion& p) {
  if (p.n == 0) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f ± %.1f %%", 100.0 * p.p, 100.0 * p.mcse);
  return buf;
}

std::vector<double> ParsePhList(std::string_view flag, const std::string& text) {
  std::vector<double> v;
  const std::size_t c1 = text.find(':');
  if (c1 != std::string::npos) {
    const std::size_t c2 = text.find(':', c1 + 1);
    if (c2 == std::string::npos) {
      throw InputError(std::string(flag) + ": \"" + text +
                       "\" is not FIRST:LAST:STEP or a list a,b,c");
    }
    const double first = FlagNumber(flag, text.substr(0, c1));
    const double last = FlagNumber(flag, text.substr(c1 + 1, c2 - c1 - 1));
    const double step = FlagNumber(flag, text.substr(c2 + 1));
    if (!(step > 0.0) || last < first) {
      throw InputError(std::string(flag) + ": \"" + text + "\" needs STEP > 0 and LAST >= FIRST");
    }
    const auto n = static_cast<long long>(std::floor((last - first) / step + 1e-9)) + 1;
    if (n > 1000)
      throw InputError(std::string(flag) + ": \"" + text + "\" has more than 1000 positions");
    for (long long i = 0; i < n; ++i) v.push_back(first + static_cast<double>(i) * step);
  } else {
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = text.find(',', start);
      v.push_back(FlagNumber(
          flag,
          text.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  for (double x : v) {
    if (!(x >= 0.0 && x <= 14.0)) {
      throw InputError(std::string(flag) + ": pH " + FormatDouble(x) + " is outside 0-14");
    }
  }
  return v;
}

std::vector<StudyConfig> ParseConfigs(const StudyArgs& a) {
  std::vector<estimation::StudyForm> forms;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = a.forms.find(',', start);
    const std::string name =
        a.forms.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    try {
      forms.push_back(estimation::ParseStudyForm(name));
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--forms: ") + e.what());
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::vector<std::array<double, 3>> sets;
  start = 0;
  for (;;) {
    const std::size_t comma = a.weight_sets.find(',', start);
    sets.push_back(ParseWeightSet(
        "--weight-sets",
        std::string_view(a.weight_sets)
            .substr(start, comma == std::string::npos ? std::string::npos : comma - start),
        '/'));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::vector<StudyConfig> c;
  for (auto f : forms) {
    for (const auto& w : sets) c.push_back({.form = f, .weights = w});
  }
  return c;
}

estimation::TrueWastewater Wastewater(const StudyArgs& a) {
  estimation::TrueWastewater w;
  w.composition.weak_acid = FlagNumber("--weak-acid", a.weak_acid);
  w.composition.strong_acid = FlagNumber("--strong-acid", a.strong_acid);
  w.composition.salt = FlagNumber("--salt", a.salt);
  w.dg_cal_per_mol = FlagNumber("--dg", a.dg);
  w.temperature_k = FlagNumber("--temperature", a.temperature);
  for (auto [flag, x] : {std::pair{"--weak-acid", w.composition.weak_acid},
                         std::pair{"--strong-acid", w.composition.strong_acid},
                         std::pair{"--salt", w.composition.salt}}) {
    if (x < 0.0)
      throw InputError(std::string(flag) + ": " + FormatDouble(x) +
                       " is negative; concentrations must be >= 0 mol/L");
  }
  if (!(w.temperature_k > 0.0)) {
    throw InputError("--temperature: " + a.temperature + " must be > 0 K (absolute)");
  }
  return w;
}

estimation::OperatingPoint Operating(const StudyArgs& a) {
  estimation::OperatingPoint op;
  op.wastewater_flow_lpm = FlagNumber("--wastewater-flow", a.wastewater_flow);
  op.base_flow_lpm = FlagNumber("--base-flow", a.base_flow);
  op.split = FlagNumber("--split", a.split);
  op.base_concentration = FlagNumber("--base-concentration", a.base_concentration);
  if (auto e = estimation::Validate(op)) throw InputError(*e);
  return op;
}

double Setpoint(const StudyArgs& a) {
  const double sp = FlagNumber("--setpoint", a.setpoint);
  if (!(sp >= 0.0 && sp <= 14.0))
    throw InputError("--setpoint: " + a.setpoint + " is outside 0-14");
  return sp;
}

void WriteSummary(const StudyArgs& a, const std::string& text) {
  std::cout << text;
  if (!a.summary_path.empty()) {
    WriteFileAtomically(a.summary_path, [&text](std::ostream& os) { os << text; });
  }
}

std::string WastewaterLine(const estimation::TrueWastewater& w,
                           const estimation::OperatingPoint& op) {
  std::ostringstream os;
  os << "wastewater: weak acid " << Sig(w.composition.weak_acid, 6) << ", strong acid "
     << Sig(w.composition.strong_acid, 6) << ", salt " << Sig(w.composition.salt, 6)
     << " mol/L, dG " << Sig(w.dg_cal_per_mol, 6) << " cal/mol, T " << Sig(w.temperature_k, 6)
     << " K; AF " << Sig(op.wastewater_flow_lpm, 6) << " L/min, bc "
     << Sig(op.base_concentration, 6) << " mol/L";
  return os.str();
}

// ---- monte-carlo ----------------------------------------------------------------------

int RunMonteCarloMode(const StudyArgs& a) {
  estimation::MonteCarloOptions o;
  o.wastewater = Wastewater(a);
  o.operating_point = Operating(a);
  o.configs = ParseConfigs(a);
  o.replicates = static_cast<int>(FlagInteger("--replicates", a.replicates, 2, 10'000'000));
  o.seed = static_cast<std::uint64_t>(
      FlagInteger("--seed", a.seed, 0, std::numeric_limits<long long>::max()));
  try {
    o.noise.kind = estimation::ParseNoiseKind(a.noise);
    o.noise.readings = estimation::ParseReadingKind(a.readings);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  o.noise.meter_sd = FlagNumber("--meter-sd", a.meter_sd);
  if (o.noise.meter_sd < 0.0) throw InputError("--meter-sd: " + a.meter_sd + " must be >= 0 pH");
  if (!a.fit_sd.empty()) {
    o.fit_sd_override = FlagNumber("--fit-sd", a.fit_sd);
    if (!(*o.fit_sd_override > 0.0)) throw InputError("--fit-sd: " + a.fit_sd + " must be > 0 pH");
  } else if (o.noise.meter_sd == 0.0) {
    throw InputError("--meter-sd: with no noise give the fits' sd with --fit-sd");
  }
  o.fit.setpoint_ph = Setpoint(a);
  o.fit.base_concentration = o.operating_point.base_concentration;
  o.fit.delta_method = !a.no_delta;
  if (auto e = estimation::Validate(o)) throw InputError(*e);

  std::string fits_csv;
  std::function<void(const estimation::ReplicateFit&)> observer;
  if (!a.fits_out.empty()) {
    fits_csv = JoinCsvCells({"replicate",
                             "form",
                             "weights",
                             "ph_in",
                             "ph_mid",
                             "ph_out",
                             "status",
                             "usable",
                             "af_mol_per_l",
                             "dgf_cal_per_mol",
                             "bf_sp_lpm",
                             "af_se_reported",
                             "dgf_se_reported",
                             "bf_sp_se_reported",
                             "af_se_delta",
                             "dgf_se_delta",
                             "bf_sp_se_delta"}) +
               "\n";
    observer = [&](const estimation::ReplicateFit& r) {
      const StudyFit& f = r.fit;
      const StudyConfig& c = o.configs[r.config];
      const auto se = [](bool has, const Eigen::Matrix3d& m, int i) {
        return has ? NumberCell(std::sqrt(m(i, i))) : std::string();
      };
      fits_csv += JoinCsvCells({std::to_string(r.replicate),
                                estimation::ToString(c.form),
                                estimation::WeightsLabel(c.weights),
                                FormatDouble(r.ph[0]),
                                FormatDouble(r.ph[1]),
                                FormatDouble(r.ph[2]),
                                estimation::ToString(f.status),
                                f.usable ? "1" : "0",
                                NumberCell(f.acid.af),
                                NumberCell(f.acid.dgf),
                                NumberCell(f.bf_sp_lpm),
                                se(f.has_reported, f.reported, 0),
                                se(f.has_reported, f.reported, 1),
                                se(f.has_reported, f.reported, 2),
                                se(f.has_delta, f.delta, 0),
                                se(f.has_delta, f.delta, 1),
                                se(f.has_delta, f.delta, 2)}) +
                  "\n";
    };
  }
  const estimation::MonteCarloResult r = estimation::RunMonteCarlo(o, observer);

  // The statistics CSV: one row per config and quantity, and the joint coverage.
  const auto write = [&](std::ostream& os) {
    WriteCsvRow(os,
                {"form",
                 "weights",
                 "quantity",
                 "reference",
                 "reference_status",
                 "n",
                 "fits",
                 "converged",
                 "on_bound",
                 "rank_deficient",
                 "failed",
                 "mean",
                 "bias",
                 "bias_mcse",
                 "sd",
                 "sd_mcse",
                 "rmse",
                 "rmse_mcse",
                 "coverage_reported",
                 "coverage_reported_mcse",
                 "n_reported",
                 "coverage_delta",
                 "coverage_delta_mcse",
                 "n_delta",
                 "rms_se_reported",
                 "rms_se_delta"});
    for (const ConfigStudy& c : r.configs) {
      const std::vector<std::string> head = {estimation::ToString(c.config.form),
                                             estimation::WeightsLabel(c.config.weights)};
      const std::vector<std::string> counts = {std::to_string(c.fits),
                                               std::to_string(c.converged),
                                               std::to_string(c.on_bound),
                                               std::to_string(c.rank_deficient),
                                               std::to_string(c.failed)};
      const std::pair<const char*, const estimation::QuantityStudy*> qs[] = {
          {"af", &c.af}, {"dgf", &c.dgf}, {"bf_sp", &c.bf_sp}};
      for (const auto& [name, q] : qs) {
        const estimation::SampleStats& s = q->stats;
        std::vector<std::string> row = head;
        row.push_back(name);
        row.push_back(NumberCell(s.reference));
        row.push_back(estimation::ToString(c.reference.status));
        row.push_back(std::to_string(s.n));
        row.insert(row.end(), counts.begin(), counts.end());
        for (double x : {s.mean,
                         s.bias,
                         s.bias_mcse,
                         s.sd,
                         s.sd_mcse,
                         s.rmse,
                         s.rmse_mcse,
                         q->coverage_reported.p,
                         q->coverage_reported.mcse}) {
          row.push_back(NumberCell(x));
        }
        row.push_back(std::to_string(q->coverage_reported.n));
        row.push_back(NumberCell(q->coverage_delta.p));
        row.push_back(NumberCell(q->coverage_delta.mcse));
        row.push_back(std::to_string(q->coverage_delta.n));
        row.push_back(NumberCell(q->rms_se_reported));
        row.push_back(NumberCell(q->rms_se_delta));
        WriteCsvRow(os, row);
      }
      std::vector<std::string> row = head;
      row.push_back("af_dgf_joint");
      row.push_back("");
      row.push_back(estimation::ToString(c.reference.status));
      row.push_back(std::to_string(c.used));
      row.insert(row.end(), counts.begin(), counts.end());
      for (int i = 0; i < 7; ++i) row.push_back("");
      row.push_back(NumberCell(c.joint_reported.p));
      row.push_back(NumberCell(c.joint_reported.mcse));
      row.push_back(std::to_string(c.joint_reported.n));
      row.push_back(NumberCell(c.joint_delta.p));
      row.push_back(NumberCell(c.joint_delta.mcse));
      row.push_back(std::to_string(c.joint_delta.n));
      row.push_back("");
      row.push_back("");
      WriteCsvRow(os, row);
    }
  };
  WriteFileAtomically(a.out_path, write);
  if (!a.fits_out.empty()) {
    WriteFileAtomically(a.fits_out, [&fits_csv](std::ostream& os) { os << fits_csv; });
  }

  std::ostringstream md;
  md << "## pmbc estimator-study --mode monte-carlo\n\n"
     << WastewaterLine(o.wastewater, o.operating_point) << "; BF "
     << Sig(o.operating_point.base_flow_lpm, 6) << " L/min, split "
     << Sig(o.operating_point.split, 6) << "\n\n"
     << "noise-free readings (in/mid/out): pH " << Sig(r.truth.ph[0], 5) << " / "
     << Sig(r.truth.ph[1], 5) << " / " << Sig(r.truth.ph[2], 5) << ", base 0 / "
     << Sig(r.truth.base[1], 5) << " / " << Sig(r.truth.base[2], 5) << " mol/L\n\n"
     << "noise: " << estimation::ToString(o.noise.kind) << ", "
     << estimation::ToString(o.noise.readings) << " readings of sd " << Sig(r.reading_sd, 6)
     << " pH (meter sd " << Sig(o.noise.meter_sd, 6) << "); pH residual's sd " << Sig(r.fit_sd, 6)
     << " pH; " << o.replicates << " replicates, seed " << o.seed
     << " (PCG64, stream = replicate; every form sees the same readings)\n\n"
     << "base flow that brings the true effluent to pH " << Sig(o.fit.setpoint_ph, 4)
     << " at this split: " << Sig(r.true_bf_for_setpoint, 6) << " L/min\n\n"
     << "Reference = the form's noise-free fit. Coverage of 95 % intervals: reported = the "
        "estimator's covariance (ph: raw, z; inverted: s^2 with 1 dof, t(1) = 12.71; thesis: "
        "none), delta = the fit differentiated with respect to the readings (z).\n";
  const std::pair<const char*, const estimation::QuantityStudy ConfigStudy::*> qs[] = {
      {"Af [mol/L]", &ConfigStudy::af},
      {"dGf [cal/mol]", &ConfigStudy::dgf},
      {"BF_sp = SSINV(setpoint) [L/min]", &ConfigStudy::bf_sp}};
  for (const auto& [title, member] : qs) {
    md << "\n### " << title << "\n\n"
       << "| form | weights | used | reference | bias ± MCSE | sd ± MCSE | RMSE ± MCSE | "
          "coverage reported | coverage delta | rms SE / sd (reported, delta) |\n"
       << "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const ConfigStudy& c : r.configs) {
      const estimation::QuantityStudy& q = c.*member;
      const estimation::SampleStats& s = q.stats;
      md << "| " << estimation::ToString(c.config.form) << " | "
         << estimation::WeightsLabel(c.config.weights) << " | " << s.n << " | "
         << Sig(s.reference, 6) << " | " << PlusMinus(s.bias, s.bias_mcse) << " | "
         << PlusMinus(s.sd, s.sd_mcse) << " | " << PlusMinus(s.rmse, s.rmse_mcse) << " | "
         << Percent(q.coverage_reported) << " | " << Percent(q.coverage_delta) << " | "
         << Sig(q.rms_se_reported / s.sd, 3) << ", " << Sig(q.rms_se_delta / s.sd, 3) << " |\n";
    }
  }
  md << "\n### Outcomes and joint coverage of (Af, dGf)\n\n"
     << "| form | weights | noise-free fit | converged | on bound | rank-deficient | failed | "
        "joint reported | joint delta |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const ConfigStudy& c : r.configs) {
    md << "| " << estimation::ToString(c.config.form) << " | "
       << estimation::WeightsLabel(c.config.weights) << " | "
       << estimation::ToString(c.reference.status) << " | " << c.converged << " | " << c.on_bound
       << " | " << c.rank_deficient << " | " << c.failed << " | " << Percent(c.joint_reported)
       << " | " << Percent(c.joint_delta) << " |\n";
  }
  md << "\nwritten to " << a.out_path << (a.fits_out.empty() ? "" : " and " + a.fits_out) << "\n";
  WriteSummary(a, md.str());
  return kExitOk;
}

// ---- identifiability ------------------------------------------------------------------

constexpr double kStudyNaNApp = std::numeric_limits<double>::quiet_NaN();

double TrueBf(const std::vector<estimation::IdentifiabilityCell>& cells) {
  for (const auto& c : cells) {
    if (c.reachable) return c.true_bf_lpm;
  }
  return kStudyNaNApp;
}

int RunIdentifiabilityMode(const StudyArgs& a) {
  estimation::IdentifiabilityOptions o;
  o.wastewater = Wastewater(a);
  o.operating_point = Operating(a);
  o.mid_ph = ParsePhList("--mid-ph", a.mid_ph);
  o.out_ph = ParsePhList("--out-ph", a.out_ph);
  o.weight_sets.clear();
  for (const StudyConfig& c : ParseConfigs(a)) {
    if (c.form != estimation::StudyForm::kPh) continue;
    o.weight_sets.push_back(c.weights);
  }
  o.ph_sd = FlagNumber("--ph-sd", a.ph_sd);
  if (!(o.ph_sd > 0.0)) throw InputError("--ph-sd: " + a.ph_sd + " must be > 0 pH");
  o.setpoint_ph = Setpoint(a);
  o.base_concentration = o.operating_point.base_concentration;
  if (auto e = estimation::Validate(o)) throw InputError(*e);
  const std::vector<estimation::IdentifiabilityCell> cells = estimation::IdentifiabilityMap(o);

  WriteFileAtomically(a.out_path, [&](std::ostream& os) {
    WriteCsvRow(os, {"weights",          "mid_ph",          "out_ph",          "reachable",
                     "base_flow_lpm",    "split",           "ph_in",           "status",
                     "identifiable",     "af_mol_per_l",    "dgf_cal_per_mol", "af_se",
                     "dgf_se",           "corr_af_dgf",     "cond_jtj",        "af_profile_lo",
                     "af_profile_hi",    "af_profile_open", "dgf_profile_lo",  "dgf_profile_hi",
                     "dgf_profile_open", "bf_sp_lpm",       "bf_sp_se",        "true_bf_lpm",
                     "bf_sp_error_lpm",  "reason"});
    for (const auto& c : cells) {
      const estimation::Identifiability& id = c.assessment;
      const bool r = c.reachable;
      const auto open = [r](const estimation::ProfileInterval& p) {
        return r && p.ok ? std::string(p.lower_at_bound || p.upper_at_bound ? "1" : "0") : "";
      };
      WriteCsvRow(os,
                  {estimation::WeightsLabel(c.weights),
                   FormatDouble(c.mid_ph),
                   FormatDouble(c.out_ph),
                   r ? "1" : "0",
                   r ? NumberCell(c.operating_point.base_flow_lpm) : "",
                   r ? NumberCell(c.operating_point.split) : "",
                   r ? NumberCell(c.readings.ph[0]) : "",
                   r ? estimation::ToString(id.fit.status) : "",
                   r && id.identifiable ? "1" : "0",
                   r ? NumberCell(id.fit.acid.af) : "",
                   r ? NumberCell(id.fit.acid.dgf) : "",
                   NumberCell(c.se_af),
                   NumberCell(c.se_dgf),
                   NumberCell(id.correlation),
                   NumberCell(id.cond_jtj),
                   NumberCell(id.af.lower),
                   NumberCell(id.af.upper),
                   open(id.af),
                   NumberCell(id.dgf.lower),
                   NumberCell(id.dgf.upper),
                   open(id.dgf),
                   NumberCell(c.bf_sp_lpm),
                   NumberCell(c.se_bf_sp),
                   NumberCell(c.true_bf_lpm),
                   NumberCell(c.bf_sp_error_lpm),
                   TextCell(r ? id.reason : c.unreachable)});
    }
  });

  std::ostringstream md;
  md << "## pmbc estimator-study --mode identifiability\n\n"
     << WastewaterLine(o.wastewater, o.operating_point) << "; readings' sd " << Sig(o.ph_sd, 6)
     << " pH; pH residual (likelihood), noise-free readings at each position\n\n"
     << "Cells: dGf's 95 % profile-likelihood half-width [cal/mol] (\"open\": the interval "
        "reaches the box 0-20000 cal/mol or the fit is not usable; \"-\": the position is not "
        "reachable, midpoint above effluent). Second table: the error of the base set point "
        "SSINV(setpoint) of the noise-free fit against the base flow that brings the true "
        "effluent to the setpoint ("
     << Sig(cells.empty() ? kStudyNaNApp : TrueBf(cells), 6)
     << " L/min), in % (the model's error when it extrapolates from readings taken there). "
        "Third: log10 cond(J'J) of the column-scaled Jacobian.\n";
  const std::size_t nm = o.mid_ph.size(), no = o.out_ph.size();
  const char* titles[] = {
      ": dGf profile half-width [cal/mol]", ": BF_sp error [%]", ": log10 cond(J'J)"};
  for (std::size_t w = 0; w < o.weight_sets.size(); ++w) {
    int reach = 0, ident = 0;
    for (int table = 0; table < 3; ++table) {
      md << "\n### weights " << estimation::WeightsLabel(o.weight_sets[w]) << titles[table]
         << "\n\n| effluent \\ midpoint |";
      for (double m : o.mid_ph) md << " " << Sig(m, 4) << " |";
      md << "\n|---|";
      for (std::size_t i = 0; i < nm; ++i) md << "---|";
      md << "\n";
      for (std::size_t io = 0; io < no; ++io) {
        md << "| " << Sig(o.out_ph[io], 4) << " |";
        for (std::size_t im = 0; im < nm; ++im) {
          const auto& c = cells[w * nm * no + io * nm + im];
          const estimation::Identifiability& id = c.assessment;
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
  md << "\nwritten to " << a.out_path << "\n";
  WriteSummary(a, md.str());
  return kExitOk;
}

// ---- replay ---------------------------------------------------------------------------

int RunReplayMode(const StudyArgs& a) {
  if (a.run_path.empty()) throw InputError("--mode replay needs --run FILE (a pmbc run --out CSV)");
  const std::vector<StudyConfig> configs = ParseConfigs(a);
  std::optional<double> from, to;
  if (!a.from.empty()) from = FlagNumber("--from", a.from);
  if (!a.to.empty()) to = FlagNumber("--to", a.to);
  estimation::StudyFitOptions fo;
  fo.ph_sd = FlagNumber("--ph-sd", a.ph_sd);
  if (!(fo.ph_sd > 0.0)) throw InputError("--ph-sd: " + a.ph_sd + " must be > 0 pH");
  fo.setpoint_ph = Setpoint(a);
  fo.base_concentration = FlagNumber("--base-concentration", a.base_concentration);
  if (!(fo.base_concentration > 0.0)) {
    throw InputError("--base-concentration: " + a.base_concentration + " must be > 0 mol/L");
  }
  fo.delta_method = false;
  const double out_of_step =
      a.out_of_step.empty() ? 3.0 * fo.ph_sd : FlagNumber("--out-of-step", a.out_of_step);

  const CsvTable table = ReadCsvFile(a.run_path);
  const std::vector<RunCsvRow> rows = ReadRunCsv(table);
  std::vector<estimation::ReplayInstant> instants;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RunCsvRow& r = rows[i];
    if (!r.adapted || (from && r.time_s < *from) || (to && r.time_s > *to)) continue;
    const RunCsvRow& b = i > 0 ? rows[i - 1] : r;
    estimation::ReplayInstant in;
    in.time_s = r.time_s;
    in.controller = {.ph = r.ph_filt,
                     .base = r.base_est,
                     .influent_temperature_k = r.t_in_k,
                     .effluent_temperature_k = r.t_out_k,
                     .wastewater_flow_lpm = r.af_filt_lpm,
                     .base_flow_lpm = r.bf_filt_lpm,
                     .split = b.split};
    in.true_ph = in.controller;
    in.true_ph.ph = r.ph_true;
    // The pass ran with the previous pass's valve output and split, and its own true AF.
    in.noise_free = estimation::NoiseFreeReadings(
        r.ph_true, r.af_lpm, b.base_flow_lpm, b.split, fo.base_concentration, r.t_in_k, r.t_out_k);
    in.true_flows = in.noise_free;
    in.true_flows.ph = r.ph_filt;
    in.previous = {.af = b.af_fict, .dgf = b.dg_fict};
    in.after = {.af = r.af_fict, .dgf = r.dg_fict};
    instants.push_back(in);
  }
  if (instants.empty()) {
    throw InputError(a.run_path + ": no pass with adapted = 1" +
                     (from || to ? std::string(" in the window --from/--to") : std::string()));
  }
  std::vector<std::vector<estimation::ReplayFit>> fits(instants.size());
  std::vector<int> matches(configs.size(), 0);
  for (std::size_t i = 0; i < instants.size(); ++i) {
    for (std::size_t c = 0; c < configs.size(); ++c) {
      fits[i].push_back(estimation::FitReplayInstant(instants[i], configs[c], fo));
      const StudyFit& f = fits[i].back().controller;
      if (f.acid.af == instants[i].after.af && f.acid.dgf == instants[i].after.dgf) ++matches[c];
    }
  }
  const std::vector<estimation::ReplaySummary> sums =
      estimation::SummarizeReplay(configs, instants, fits, out_of_step);

  WriteFileAtomically(a.out_path, [&](std::ostream& os) {
    std::vector<std::string> h = {"time_s", "form", "weights", "out_of_step_ph"};
    for (const char* k : {"controller", "true_ph", "true_flows", "noise_free"}) {
      for (const char* q : {"status", "af", "dgf", "bf_sp"}) h.push_back(std::string(k) + "_" + q);
    }
    h.insert(h.end(), {"controller_af_se", "controller_dgf_se", "run_af", "run_dgf"});
    WriteCsvRow(os, h);
    for (std::size_t i = 0; i < instants.size(); ++i) {
      for (std::size_t c = 0; c < configs.size(); ++c) {
        const estimation::ReplayFit& f = fits[i][c];
        std::vector<std::string> row = {FormatDouble(instants[i].time_s),
                                        estimation::ToString(configs[c].form),
                                        estimation::WeightsLabel(configs[c].weights),
                                        FormatDouble(estimation::OutOfStep(instants[i]))};
        for (const StudyFit* s : {&f.controller, &f.true_ph, &f.true_flows, &f.noise_free}) {
          row.push_back(estimation::ToString(s->status));
          row.push_back(NumberCell(s->acid.af));
          row.push_back(NumberCell(s->acid.dgf));
          row.push_back(NumberCell(s->bf_sp_lpm));
        }
        const bool rep = f.controller.has_reported;
        row.push_back(rep ? NumberCell(std::sqrt(f.controller.reported(0, 0))) : "");
        row.push_back(rep ? NumberCell(std::sqrt(f.controller.reported(1, 1))) : "");
        row.push_back(FormatDouble(instants[i].after.af));
        row.push_back(FormatDouble(instants[i].after.dgf));
        WriteCsvRow(os, row);
      }
    }
  });

  std::ostringstream md;
  md << "## pmbc estimator-study --mode replay\n\n"
     << "run: " << a.run_path << ", " << instants.size() << " passes with adapted = 1 ("
     << Sig(instants.front().time_s, 6) << "-" << Sig(instants.back().time_s, 6) << " s)\n\n"
     << "Each pass refitted four ways: controller = the filtered readings, CalBase's e and "
        "the filtered flows (what the controller fitted); true pH = the true pH with the "
        "controller's e and flows; true flows = the filtered readings with the steady-state e "
        "of the true flows; noise-free = the true pH with the steady-state e of the true "
        "flows. Differences controller minus noise-free, over passes where both fits "
        "are usable; out of step: max |pH_filt - pH_true| > "
     << Sig(out_of_step, 3) << " pH.\n\n"
     << "| form | weights | usable both | controller unusable | noise-free unusable | "
        "rms dln(Af) | rms ddGf [cal/mol] | rms dBF_sp [L/min] | rms dBF_sp, true pH | "
        "rms dBF_sp, true flows | rms dBF_sp in step (n) | out of step (n) | noise-free inside "
        "95 % (Af, dGf) | refit = run's model |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t c = 0; c < sums.size(); ++c) {
    const estimation::ReplaySummary& s = sums[c];
    md << "| " << estimation::ToString(s.config.form) << " | "
       << estimation::WeightsLabel(s.config.weights) << " | " << s.both_usable << " | "
       << s.controller_unusable << " | " << s.noise_free_unusable << " | " << Sig(s.rms_dlog_af, 3)
       << " | " << Sig(s.rms_ddgf, 3) << " | " << Sig(s.rms_dbf, 3) << " | "
       << Sig(s.rms_dbf_true_ph, 3) << " | " << Sig(s.rms_dbf_true_flows, 3) << " | "
       << Sig(s.rms_dbf_in_step, 3) << " (" << s.in_step << ") | " << Sig(s.rms_dbf_out_of_step, 3)
       << " (" << s.out_of_step << ") | " << Percent(s.covered_af) << ", " << Percent(s.covered_dgf)
       << " | " << matches[c] << " of " << instants.size() << " |\n";
  }
  md << "\nwritten to " << a.out_path << "\n";
  WriteSummary(a, md.str());
  return kExitOk;
}

int RunStudy(const StudyArgs& a, const ModeFlags& flags) {
  const auto reject = [&a](const std::vector<CLI::Option*>& opts, const char* modes) {
    for (const CLI::Option* o : opts) {
      if (o->count() > 0) {
        throw InputError(o->get_name() + " applies to --mode " + modes + " only, not --mode " +
                         a.mode);
      }
    }
  };
  if (a.mode != "monte-carlo") reject(flags.monte_carlo, "monte-carlo");
  if (a.mode != "identifiability") reject(flags.identifiability, "identifiability");
  if (a.mode != "replay") reject(flags.replay, "replay");
  if (a.mode == "replay") reject(flags.not_replay, "monte-carlo and identifiability");
  if (a.mode == "monte-carlo") reject(flags.not_monte_carlo, "identifiability and replay");
  if (a.mode == "identifiability") {
    for (const CLI::Option* o : flags.not_identifiability) {
      if (o->count() > 0) {
        throw InputError(o->get_name() +
                         " does not apply to --mode identifiability: the map uses the pH "
                         "residual (the likelihood) with each of --weight-sets");
      }
    }
  }
  if (a.mode == "monte-carlo") return RunMonteCarloMode(a);
  if (a.mode == "identifiability") return RunIdentifiabilityMode(a);
  return RunReplayMode(a);
}

}  // namespace

void AddEstimatorStudyCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<StudyArgs>();
  auto flags = std::make_shared<ModeFlags>();
  auto* sub = app.add_subcommand(
      "estimator-study",
      "How well the fictitious acid's (Af, dGf) are identified: Monte Carlo over the pH-meter\n"
      "noise, an identifiability map over midpoint and effluent pH, or refits along a run.");
  sub->footer(
      "Defaults: the thesis's base wastewater and start (0.05/0.0055/0.005 mol/L, dG 5000, "
      "298 K, AF 2, BF 1.11 L/min, split 0.6, bc 0.1). A CSV (--out) and a Markdown summary "
      "on standard output.\nExit codes: 0 ok, 1 numerical failure, 2 usage or input error. "
      "See docs/cli.md and docs/estimation.md.");
  sub->add_option("--mode", args->mode, "monte-carlo, identifiability or replay")
      ->check(CLI::IsMember({"monte-carlo", "identifiability", "replay"}))
      ->capture_default_str();
  sub->add_option("--out", args->out_path, "output CSV (written whole or not at all)")
      ->required()
      ->type_name("FILE");
  sub->add_option("--summary", args->summary_path, "also write the Markdown summary to FILE")
      ->type_name("FILE");
  const auto opt = [&](const char* name, std::string& v, const char* help) {
    return sub->add_option(name, v, help)->capture_default_str();
  };
  flags->not_replay = {opt("--weak-acid", args->weak_acid, "true weak acid HW [mol/L]"),
                       opt("--strong-acid", args->strong_acid, "true strong acid HS [mol/L]"),
                       opt("--salt", args->salt, "true common-ion salt [mol/L]"),
                       opt("--dg", args->dg, "true weak acid's dG [cal/mol]"),
                       opt("--temperature", args->temperature, "influent temperature [K]"),
                       opt("--wastewater-flow", args->wastewater_flow, "AF [L/min]")};
  flags->monte_carlo = {
      opt("--base-flow", args->base_flow, "monte-carlo: BF [L/min]"),
      opt("--split", args->split, "monte-carlo: split BF1/BF [-]"),
      opt("--replicates", args->replicates, "monte-carlo: replicates"),
      opt("--seed", args->seed, "monte-carlo: seed of PCG64 (stream = replicate)"),
      opt("--noise", args->noise, "monte-carlo: rhinehart (the thesis's formula) or box-muller"),
      opt("--readings", args->readings, "monte-carlo: filtered (0.6/0.4, the controller's) or raw"),
      opt("--meter-sd", args->meter_sd, "monte-carlo: pH-meter noise sd [pH]"),
      sub->add_option("--fit-sd",
                      args->fit_sd,
                      "monte-carlo: the pH residual's sd [pH] (default: the readings' sd)"),
      sub->add_option("--fits-out", args->fits_out, "monte-carlo: CSV of every replicate's fit")
          ->type_name("FILE"),
      sub->add_flag("--no-delta", args->no_delta, "monte-carlo: skip the delta-method covariance")};
  flags->identifiability = {
      opt("--mid-ph",
          args->mid_ph,
          "identifiability: midpoint pH positions FIRST:LAST:STEP or a,b,c"),
      opt("--out-ph", args->out_ph, "identifiability: effluent pH positions")};
  flags->replay = {
      sub->add_option("--run", args->run_path, "replay: a pmbc run --out CSV")->type_name("FILE"),
      sub->add_option("--from", args->from, "replay: first time [s]"),
      sub->add_option("--to", args->to, "replay: last time [s]"),
      sub->add_option("--out-of-step",
                      args->out_of_step,
                      "replay: max |pH_filt - pH_true| beyond which a pass is out of step [pH] "
                      "(3 sd)")};
  opt("--base-concentration", args->base_concentration, "titrant bc [mol/L]");
  opt("--setpoint", args->setpoint, "SSINV's target for BF_sp [pH]");
  flags->not_identifiability = {
      opt("--forms", args->forms, "monte-carlo, replay: estimator forms thesis,inverted,ph")};
  opt("--weight-sets", args->weight_sets, "weight sets a/b/c,a/b/c,...");
  flags->not_monte_carlo = {
      opt("--ph-sd", args->ph_sd, "identifiability, replay: readings' sd [pH]")};
  sub->callback(
      [&action, args, flags] { action = [args, flags] { return RunStudy(*args, *flags); }; });
}

}  // namespace pmbc::app
