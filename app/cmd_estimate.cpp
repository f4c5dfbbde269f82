// `pmbc estimate`: batch regression of the fictitious acid (Af, dGf) from logged readings,
// with standard errors, profile-likelihood intervals, an identifiability verdict and the
// fitted titration curve. [docs/cli.md, docs/estimation.md]
//
// Input: a point log (columns point = in|mid|out, ph, base_mol_per_l, temperature_k, and
// optionally time_s, dilution) or a `pmbc run --out` CSV (ph_*_filt, e_*_est, t_in_k and
// t_out_k, the filtered flows and the split, as the controller fitted them).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "atomic_file.hpp"
#include "cli_error.hpp"
#include "commands.hpp"
#include "csv.hpp"
#include "estimation/estimator_ceres.hpp"
#include "estimation/estimator_thesis.hpp"
#include "estimation/fictitious_acid.hpp"
#include "estimation/identifiability.hpp"
#include "estimation_io.hpp"
#include "model/water.hpp"

namespace pmbc::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
//! Relative step of the curve's pH gradient in Af, and absolute step in dGf [cal/mol].
constexpr double kCurveAfStep = 1e-6;
constexpr double kCurveDgfStep = 1e-2;

struct EstimateArgs {
  std::string in_path;
  std::string out_path;
  std::string curve_path;
  std::string from;
  std::string to;
  bool by_time = false;
  bool adapted_only = false;
  bool skip_bad_rows = false;
  bool allow_extrapolation = false;
  std::string estimator = "ceres";
  std::string residual = "ph";
  std::string weights = "0.333333,0.333333,0.333333";
  std::string ph_sd = "0.0785584";
  std::string covariance;  // empty: raw for ph, residual-variance for inverted
  std::string start = "closed-form";
  std::string base_concentration = "0.1";
  std::string dilution = "from-base";
  std::string curve_points = "201";
  bool ceres_only_given = false;  // --residual, --covariance or --start given
};

// The settings, checked.
struct Settings {
  std::optional<double> from, to;
  bool thesis = false;
  estimation::EstimatorOptions ceres;
  std::array<double, 3> weights{};
  double ph_sd = 0.0785584;
  double base_concentration = 0.1;
  bool dilution_from_base = true;
  int curve_points = 201;
};

// One reading and where it came from.
struct Reading {
  int line = 0;
  double time_s = kNaN;
  estimation::Observation obs;
};

// A set of readings fitted together.
struct Group {
  std::vector<Reading> readings;
  // A run CSV row alone: the controller's data, its model before and after the pass.
  std::optional<estimation::EstimationData> run_data;
  estimation::FictitiousAcid start;
  std::optional<estimation::FictitiousAcid> controller_after;
};

// One fit and its verdict.
struct Outcome {
  double from_s = kNaN, to_s = kNaN;
  int readings = 0;
  std::string result;      // estimate | not_identifiable | no_estimate
  std::string fit_status;  // the estimator's status
  estimation::FictitiousAcid acid;
  double af_se = kNaN, dgf_se = kNaN, corr = kNaN, cost = kNaN, temperature_k = kNaN;
  int iterations = 0;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Constant(kNaN);
  estimation::Identifiability id;
  std::optional<estimation::FictitiousAcid> controller;
  std::string reason;
  double base_max = 0.0;
};

Settings CheckSettings(const EstimateArgs& a) {
  Settings s;
  if (!a.from.empty()) s.from = FlagNumber("--from", a.from);
  if (!a.to.empty()) s.to = FlagNumber("--to", a.to);
  if (s.from && s.to && *s.to < *s.from) {
    throw InputError("--to: " + a.to + " s is before --from (" + a.from + " s)");
  }
  s.thesis = a.estimator == "thesis";
  if (s.thesis && a.ceres_only_given) {
    throw InputError(
        "--residual, --covariance and --start apply to --estimator ceres; AdaptPar minimises "
        "the inverted residual from the controller's previous model");
  }
  s.ceres.residual = estimation::ParseResidualKind(a.residual);
  s.weights = ParseWeightSet("--weights", a.weights, ',');
  s.ceres.weights = s.weights;
  s.ph_sd = FlagNumber("--ph-sd", a.ph_sd);
  if (!(s.ph_sd > 0.0)) throw InputError("--ph-sd: " + a.ph_sd + " must be > 0 pH");
  s.ceres.ph_sd = s.ph_sd;
  s.ceres.covariance_scaling = a.covariance.empty()
                                   ? (s.ceres.residual == estimation::ResidualKind::kPh
                                          ? estimation::CovarianceScaling::kRaw
                                          : estimation::CovarianceScaling::kResidualVariance)
                                   : estimation::ParseCovarianceScaling(a.covariance);
  s.ceres.start =
      a.start == "previous" ? estimation::StartKind::kGiven : estimation::StartKind::kClosedForm;
  s.base_concentration = FlagNumber("--base-concentration", a.base_concentration);
  if (!(s.base_concentration > 0.0)) {
    throw InputError("--base-concentration: " + a.base_concentration + " must be > 0 mol/L");
  }
  s.dilution_from_base = a.dilution == "from-base";
  s.curve_points = static_cast<int>(FlagInteger("--curve-points", a.curve_points, 2, 100000));
  return s;
}

bool InWindow(const Settings& s, double t) {
  if (s.from && !(t >= *s.from)) return false;
  if (s.to && !(t <= *s.to)) return false;
  return true;
}

void Reject(const Settings&, const EstimateArgs& a, const std::string& problem, int& skipped) {
  if (!a.skip_bad_rows) throw InputError(problem);
  std::cerr << "pmbc estimate: warning: skipped: " << problem << "\n";
  ++skipped;
}

// The run CSV: each row in the window is three readings, as the controller fitted them.
std::vector<Group> RunGroups(const CsvTable& t,
                             const Settings& s,
                             const EstimateArgs& a,
                             int& skipped) {
  std::vector<Group> groups;
  std::optional<RunCsvRow> previous;
  Group batch;
  for (const CsvRow& r : t.rows) {
    RunCsvRow row;
    if (auto problem = ReadRunRow(t, r, row)) {
      Reject(s, a, *problem, skipped);
      continue;
    }
    const RunCsvRow before = previous.value_or(row);
    previous = row;
    if (!InWindow(s, row.time_s) || (a.adapted_only && !row.adapted)) continue;
    // The split in force when the estimator ran is the one before the pass's control step.
    const estimation::EstimationData d{.ph = row.ph_filt,
                                       .base = row.base_est,
                                       .influent_temperature_k = row.t_in_k,
                                       .effluent_temperature_k = row.t_out_k,
                                       .wastewater_flow_lpm = row.af_filt_lpm,
                                       .base_flow_lpm = row.bf_filt_lpm,
                                       .split = before.split};
    Group g;
    g.run_data = d;
    g.start = {.af = before.af_fict, .dgf = before.dg_fict};
    g.controller_after = estimation::FictitiousAcid{.af = row.af_fict, .dgf = row.dg_fict};
    for (const estimation::Observation& o : estimation::Observations(d, s.weights)) {
      g.readings.push_back({.line = row.line, .time_s = row.time_s, .obs = o});
    }
    if (a.by_time) {
      groups.push_back(std::move(g));
    } else {
      if (batch.readings.empty()) batch.start = g.start;
      batch.run_data = batch.readings.empty() ? g.run_data : std::nullopt;
      batch.controller_after = batch.readings.empty() ? g.controller_after : std::nullopt;
      batch.readings.insert(batch.readings.end(), g.readings.begin(), g.readings.end());
    }
  }
  if (!a.by_time && !batch.readings.empty()) groups.push_back(std::move(batch));
  return groups;
}

// The point log: one reading per row.
std::vector<Group> LogGroups(const CsvTable& t,
                             const Settings& s,
                             const EstimateArgs& a,
                             int& skipped) {
  const std::size_t c_point = t.ColumnIndex("point");
  const std::size_t c_ph = t.ColumnIndex("ph");
  const std::size_t c_base = t.ColumnIndex("base_mol_per_l");
  const std::size_t c_t = t.ColumnIndex("temperature_k");
  const std::optional<std::size_t> c_time = t.FindColumn("time_s");
  const std::optional<std::size_t> c_dil = t.FindColumn("dilution");
  if ((s.from || s.to || a.by_time) && !c_time) {
    throw InputError(CellLocation(t.file, t.header_line, "time_s") +
                     ": --from, --to and --by-time need a time_s column; the header has none");
  }
  std::map<double, Group> by_time;
  Group batch;
  for (const CsvRow& r : t.rows) {
    const auto number = [&](std::size_t col, std::string* problem) {
      const ParsedNumber p = ParseNumberText(r.cells[col]);
      if (p.problem != NumberProblem::kNone) {
        *problem = CellLocation(t.file, r.line, t.header[col]) + ": " +
                   DescribeNumberProblem(r.cells[col], p.problem);
      }
      return p.value;
    };
    std::string problem;
    const std::string& label = r.cells[c_point];
    int point = -1;
    if (label == "in") point = 0;
    if (label == "mid") point = 1;
    if (label == "out") point = 2;
    if (point < 0) {
      problem = CellLocation(t.file, r.line, "point") + ": \"" + label +
                "\" is not a point; choose in, mid or out";
    }
    double ph = 0.0, base = 0.0, temp = 0.0, time = kNaN, dil = 1.0;
    if (problem.empty()) ph = number(c_ph, &problem);
    if (problem.empty() && !(ph >= 0.0 && ph <= 14.0)) {
      problem =
          CellLocation(t.file, r.line, "ph") + ": pH " + FormatDouble(ph) + " is outside 0-14";
    }
    if (problem.empty()) base = number(c_base, &problem);
    if (problem.empty() && base < 0.0) {
      problem = CellLocation(t.file, r.line, "base_mol_per_l") + ": \"" + r.cells[c_base] +
                "\" is negative; concentrations must be >= 0 mol/L";
    }
    if (problem.empty()) temp = number(c_t, &problem);
    if (problem.empty() && !(temp > 0.0)) {
      problem = CellLocation(t.file, r.line, "temperature_k") + ": \"" + r.cells[c_t] +
                "\" is not a temperature; it must be > 0 K (absolute)";
    }
    if (problem.empty() && !a.allow_extrapolation && !model::InsideWaterFitRange(temp)) {
      problem = CellLocation(t.file, r.line, "temperature_k") + ": " + FormatDouble(temp) +
                " K is outside 273-333 K, the range Kw(T) was fitted on [W89 App. A]; pass "
                "--allow-extrapolation to use it anyway";
    }
    if (problem.empty() && c_time) time = number(*c_time, &problem);
    if (problem.empty()) {
      if (c_dil) {
        dil = number(*c_dil, &problem);
        if (problem.empty() && !(dil > 0.0 && dil <= 1.0)) {
          problem = CellLocation(t.file, r.line, "dilution") + ": " + FormatDouble(dil) +
                    " is outside (0, 1]";
        }
      } else if (s.dilution_from_base) {
        // At steady state Af_i / Af = AF / (AF + F_i) = 1 - e_i / bc.  [SPEC 2.1]
        dil = 1.0 - base / s.base_concentration;
        if (!(dil > 0.0)) {
          problem = CellLocation(t.file, r.line, "base_mol_per_l") + ": " + FormatDouble(base) +
                    " mol/L is not below the titrant's " + FormatDouble(s.base_concentration) +
                    " mol/L (--base-concentration), so the dilution 1 - e/bc is not > 0; "
                    "give a dilution column or --dilution none";
        }
      }
    }
    if (!problem.empty()) {
      Reject(s, a, problem, skipped);
      continue;
    }
    if (c_time && !InWindow(s, time)) continue;
    const Reading reading{.line = r.line,
                          .time_s = time,
                          .obs = {.ph = ph,
                                  .base = base,
                                  .dilution = dil,
                                  .temperature_k = temp,
                                  .weight = s.weights[static_cast<std::size_t>(point)]}};
    if (a.by_time) {
      by_time[time].readings.push_back(reading);
    } else {
      batch.readings.push_back(reading);
    }
  }
  std::vector<Group> groups;
  if (a.by_time) {
    for (auto& [time, g] : by_time) groups.push_back(std::move(g));
  } else if (!batch.readings.empty()) {
    groups.push_back(std::move(batch));
  }
  return groups;
}

Outcome Fit(const Group& g, const Settings& s) {
  Outcome out;
  out.readings = static_cast<int>(g.readings.size());
  std::vector<estimation::Observation> obs;
  for (const Reading& r : g.readings) {
    obs.push_back(r.obs);
    if (std::isfinite(r.time_s)) {
      out.from_s = std::isnan(out.from_s) ? r.time_s : std::min(out.from_s, r.time_s);
      out.to_s = std::isnan(out.to_s) ? r.time_s : std::max(out.to_s, r.time_s);
    }
    out.base_max = std::max(out.base_max, r.obs.base);
  }
  out.controller = g.controller_after;
  double wsum = 0.0;
  for (const auto& o : obs) wsum += o.weight;
  if (!(wsum > 0.0)) {
    out.result = "no_estimate";
    out.fit_status = "failed";
    out.reason = "every reading in the group has weight 0";
    return out;
  }
  out.id = estimation::AssessIdentifiability(obs, s.ph_sd, g.start);
  bool usable = false;
  if (s.thesis) {
    // AdaptPar fits the controller's three readings of one pass (checked by the caller).
    estimation::ThesisEstimatorOptions to;
    to.weights = s.weights;
    const estimation::ThesisEstimatorResult r = estimation::AdaptPar(g.start, *g.run_data, to);
    out.acid = r.acid;
    out.iterations = r.iterations;
    out.temperature_k =
        0.5 * (g.run_data->influent_temperature_k + g.run_data->effluent_temperature_k);
    out.fit_status = !r.converged ? "failed" : r.exgrt_clamped ? "on_bound" : "converged";
    usable = r.converged;
  } else {
    const estimation::EstimationResult r = estimation::EstimateObservations(obs, s.ceres, g.start);
    out.acid = r.acid;
    out.iterations = r.iterations;
    out.temperature_k = r.temperature_k;
    out.cost = r.cost;
    out.fit_status = estimation::ToString(r.status);
    usable = r.usable();
    if (r.covariance.computed) {
      out.cov = r.covariance.covariance;
      out.af_se = r.covariance.af_standard_error;
      out.dgf_se = r.covariance.dgf_standard_error;
      out.corr = out.cov(0, 1) / (out.af_se * out.dgf_se);
    }
    if (!usable) out.reason = r.message;
  }
  if (!out.id.identifiable) {
    out.result = "not_identifiable";
    out.reason = "not identifiable: " + out.id.reason;
  } else if (!usable) {
    out.result = "no_estimate";
    if (out.reason.empty()) out.reason = "the estimator's fit is " + out.fit_status;
  } else {
    out.result = "estimate";
  }
  return out;
}

std::vector<std::string> OutcomeCells(const Outcome& o, const EstimateArgs& a, const Settings& s) {
  const bool est = o.result == "estimate";
  const auto num = [est](double x) { return est ? NumberCell(x) : std::string(); };
  const estimation::Identifiability& id = o.id;
  return {NumberCell(o.from_s),
          NumberCell(o.to_s),
          std::to_string(o.readings),
          a.estimator,
          s.thesis ? std::string("inverted") : a.residual,
          FormatDouble(s.weights[0]) + "/" + FormatDouble(s.weights[1]) + "/" +
              FormatDouble(s.weights[2]),
          o.result,
          o.fit_status,
          num(o.acid.af),
          num(o.af_se),
          num(o.acid.dgf),
          num(o.dgf_se),
          num(o.corr),
          NumberCell(id.af.lower),
          NumberCell(id.af.upper),
          id.af.ok ? (id.af.lower_at_bound || id.af.upper_at_bound ? "1" : "0") : "",
          NumberCell(id.dgf.lower),
          NumberCell(id.dgf.upper),
          id.dgf.ok ? (id.dgf.lower_at_bound || id.dgf.upper_at_bound ? "1" : "0") : "",
          NumberCell(id.cond_jtj),
          NumberCell(o.cost),
          NumberCell(o.temperature_k),
          std::to_string(o.iterations),
          o.controller ? NumberCell(o.controller->af) : std::string(),
          o.controller ? NumberCell(o.controller->dgf) : std::string(),
          TextCell(o.reason)};
}

constexpr const char* kEstimateColumns[] = {
    "from_s",         "to_s",           "readings",         "estimator",
    "residual",       "weights",        "result",           "fit_status",
    "af_mol_per_l",   "af_se",          "dgf_cal_per_mol",  "dgf_se",
    "corr_af_dgf",    "af_profile_lo",  "af_profile_hi",    "af_profile_open",
    "dgf_profile_lo", "dgf_profile_hi", "dgf_profile_open", "cond_jtj",
    "cost",           "temperature_k",  "iterations",       "af_controller",
    "dgf_controller", "reason"};

// The fitted titration curve of one estimate: pH against base e, the acid diluted by
// 1 - e/bc (the mixers' steady state) or not at all, at the fit's temperature; the pH's SE
// by the gradient of the model pH and the estimate's covariance.
void AppendCurve(std::ostream& os, const Outcome& o, const Settings& s) {
  const double bc = s.base_concentration;
  double e_max = o.base_max > 0.0 ? 1.25 * o.base_max : 0.25 * bc;
  if (s.dilution_from_base) e_max = std::min(e_max, 0.9 * bc);
  const double t = o.temperature_k;
  const auto ph_at = [&](const estimation::FictitiousAcid& acid, double e) {
    const double dil = s.dilution_from_base ? 1.0 - e / bc : 1.0;
    return estimation::ModelPh({.af = acid.af * dil, .dgf = acid.dgf}, e, t);
  };
  for (int i = 0; i < s.curve_points; ++i) {
    const double e = e_max * i / (s.curve_points - 1);
    const double ph = ph_at(o.acid, e);
    double se = kNaN;
    if (o.cov.allFinite()) {
      const double ha = kCurveAfStep * o.acid.af;
      estimation::FictitiousAcid ap = o.acid, am = o.acid, dp = o.acid, dm = o.acid;
      ap.af += ha;
      am.af -= ha;
      dp.dgf += kCurveDgfStep;
      dm.dgf -= kCurveDgfStep;
      const Eigen::Vector2d g((ph_at(ap, e) - ph_at(am, e)) / (2.0 * ha),
                              (ph_at(dp, e) - ph_at(dm, e)) / (2.0 * kCurveDgfStep));
      se = std::sqrt(g.dot(o.cov * g));
    }
    WriteCsvRow(os,
                {NumberCell(o.from_s),
                 NumberCell(o.to_s),
                 FormatDouble(e),
                 FormatDouble(s.dilution_from_base ? 1.0 - e / bc : 1.0),
                 NumberCell(ph),
                 NumberCell(se)});
  }
}

std::string Sig(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

int RunEstimate(const EstimateArgs& a) {
  const Settings s = CheckSettings(a);
  const CsvTable table = ReadCsvFile(a.in_path);
  const bool run_csv = IsRunCsv(table);
  if (!run_csv && a.adapted_only) {
    throw InputError("--adapted-only: " + a.in_path +
                     " is not a pmbc run CSV (no ph_in_filt ... adapted columns)");
  }
  if (!run_csv && s.thesis) {
    throw InputError("--estimator thesis: AdaptPar needs the controller's flows and split; " +
                     a.in_path + " is a point log, not a pmbc run CSV; use --estimator ceres");
  }
  int skipped = 0;
  const std::vector<Group> groups =
      run_csv ? RunGroups(table, s, a, skipped) : LogGroups(table, s, a, skipped);
  if (groups.empty()) {
    throw InputError(a.in_path + ": no readings to fit" +
                     (s.from || s.to ? std::string(" in the window --from/--to") : std::string()) +
                     (a.adapted_only ? std::string(" with adapted = 1") : std::string()));
  }
  if (s.thesis) {
    for (const Group& g : groups) {
      if (!g.run_data) {
        throw InputError(
            "--estimator thesis fits the three readings of one pass; the window holds " +
            std::to_string(g.readings.size() / 3) +
            " passes: use --by-time, or a window of one pass");
      }
    }
  }
  std::vector<Outcome> outcomes;
  outcomes.reserve(groups.size());
  for (const Group& g : groups) outcomes.push_back(Fit(g, s));

  std::vector<std::string> header(std::begin(kEstimateColumns), std::end(kEstimateColumns));
  WriteFileAtomically(a.out_path, [&](std::ostream& os) {
    WriteCsvRow(os, header);
    for (const Outcome& o : outcomes) WriteCsvRow(os, OutcomeCells(o, a, s));
  });
  if (!a.curve_path.empty()) {
    WriteFileAtomically(a.curve_path, [&](std::ostream& os) {
      WriteCsvRow(os, {"from_s", "to_s", "base_mol_per_l", "dilution", "ph", "ph_se"});
      for (const Outcome& o : outcomes) {
        if (o.result == "estimate") AppendCurve(os, o, s);
      }
    });
  }

  int n_est = 0, n_not = 0, n_no = 0;
  for (const Outcome& o : outcomes) {
    (o.result == "estimate" ? n_est : o.result == "not_identifiable" ? n_not : n_no)++;
  }
  int n_read = 0;
  for (const Group& g : groups) n_read += static_cast<int>(g.readings.size());
  std::cout << "pmbc estimate: " << a.in_path << " (" << (run_csv ? "pmbc run CSV" : "point log")
            << "), " << n_read << " readings in " << groups.size()
            << (groups.size() == 1 ? " fit" : " fits") << "; " << a.estimator
            << (s.thesis ? "" : " " + a.residual) << ", weights " << a.weights;
  if (skipped > 0) std::cout << "; " << skipped << " bad rows skipped";
  std::cout << "\n";
  if (outcomes.size() == 1) {
    const Outcome& o = outcomes.front();
    if (o.result == "estimate") {
      std::cout << "  Af  = " << Sig(o.acid.af, 6) << " mol/L"
                << (std::isfinite(o.af_se) ? " (SE " + Sig(o.af_se, 3) + ")" : "") << "\n"
                << "  dGf = " << Sig(o.acid.dgf, 6) << " cal/mol"
                << (std::isfinite(o.dgf_se) ? " (SE " + Sig(o.dgf_se, 3) + ")" : "") << "\n";
      if (o.id.dgf.ok) {
        std::cout << "  95 % profile-likelihood intervals (pH residual): Af "
                  << Sig(o.id.af.lower, 4) << "-" << Sig(o.id.af.upper, 4) << " mol/L, dGf "
                  << Sig(o.id.dgf.lower, 5) << "-" << Sig(o.id.dgf.upper, 5) << " cal/mol\n";
      }
    } else {
      std::cout << "  " << (o.result == "not_identifiable" ? "" : "no estimate: ") << o.reason
                << "\n";
    }
  } else {
    std::cout << "  " << n_est << " estimates, " << n_not << " not identifiable, " << n_no
              << " without an estimate\n";
  }
  std::cout << "  written to " << a.out_path << (a.curve_path.empty() ? "" : " and " + a.curve_path)
            << "\n";
  return kExitOk;
}

}  // namespace

void AddEstimateCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<EstimateArgs>();
  auto* sub = app.add_subcommand(
      "estimate",
      "Batch regression of the fictitious acid (Af, dGf) from logged readings: estimates with\n"
      "standard errors, profile-likelihood intervals, an identifiability verdict, and the\n"
      "fitted titration curve.");
  sub->footer(
      "Input: a point log (point = in|mid|out, ph, base_mol_per_l, temperature_k; optional "
      "time_s, dilution) or a pmbc run CSV (ph_*_filt, e_*_est, t_in_k, t_out_k, filtered "
      "flows, split).\nExit codes: 0 ok (also when not identifiable: see the result column), "
      "2 usage or input error (no file written). See docs/cli.md.");
  sub->add_option("--in", args->in_path, "input CSV: a point log or a pmbc run CSV")
      ->required()
      ->type_name("FILE");
  sub->add_option("--out", args->out_path, "estimates CSV (written whole or not at all)")
      ->required()
      ->type_name("FILE");
  sub->add_option("--curve", args->curve_path, "fitted titration curve CSV")->type_name("FILE");
  sub->add_option("--from", args->from, "window start, time_s >= FROM [s]")->type_name("S");
  sub->add_option("--to", args->to, "window end, time_s <= TO [s]")->type_name("S");
  sub->add_flag("--by-time",
                args->by_time,
                "one fit per instant (rows with the same time_s; each row of a run CSV)");
  sub->add_flag("--adapted-only",
                args->adapted_only,
                "run CSV: only the passes where the controller's estimator ran (adapted = 1)");
  sub->add_flag("--skip-bad-rows",
                args->skip_bad_rows,
                "skip bad rows (each reported on stderr) instead of stopping at the first");
  sub->add_flag("--allow-extrapolation",
                args->allow_extrapolation,
                "point log: accept temperatures outside 273-333 K [W89 App. A]");
  sub->add_option("--estimator", args->estimator, "ceres (default) or thesis (AdaptPar; run CSV)")
      ->check(CLI::IsMember({"ceres", "thesis"}))
      ->capture_default_str();
  CLI::Option* residual =
      sub->add_option("--residual", args->residual, "ceres: ph (default) or inverted")
          ->check(CLI::IsMember({"ph", "inverted"}))
          ->capture_default_str();
  sub->add_option("--weights", args->weights, "weights of in,mid,out (a,b,c)")
      ->capture_default_str()
      ->type_name("A,B,C");
  sub->add_option("--ph-sd", args->ph_sd, "sd of the readings [pH] (filtered: 0.0785584)")
      ->capture_default_str();
  CLI::Option* covariance =
      sub->add_option(
             "--covariance",
             args->covariance,
             "raw or residual-variance (default: raw for ph, residual-variance for inverted)")
          ->check(CLI::IsMember({"raw", "residual-variance"}));
  CLI::Option* start =
      sub->add_option("--start",
                      args->start,
                      "closed-form (default) or previous (run CSV: the controller's model before)")
          ->check(CLI::IsMember({"closed-form", "previous"}))
          ->capture_default_str();
  sub->add_option("--base-concentration",
                  args->base_concentration,
                  "titrant bc [mol/L]: dilution 1 - e/bc and the curve")
      ->capture_default_str();
  sub->add_option("--dilution",
                  args->dilution,
                  "point log without a dilution column: from-base (1 - e/bc) or none (1)")
      ->check(CLI::IsMember({"from-base", "none"}))
      ->capture_default_str();
  sub->add_option("--curve-points", args->curve_points, "points of the curve, 2-100000")
      ->capture_default_str();
  sub->callback([&action, args, residual, covariance, start] {
    args->ceres_only_given = residual->count() > 0 || covariance->count() > 0 || start->count() > 0;
    action = [args] { return RunEstimate(*args); };
  });
}

}  // namespace pmbc::app
