// The CSVs of `pmbc estimate`: reading and grouping the logged readings, the estimates'
// rows and the fitted curve. [docs/cli.md, docs/estimation.md]
#include "scenario/estimate_csv.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "io/atomic_file.hpp"
#include "io/input_error.hpp"
#include "model/water.hpp"
#include "scenario/run_csv.hpp"

namespace pmbc::scenario {
namespace {

//! Relative step of the curve's pH gradient in Af, and absolute step in dGf [cal/mol].
constexpr double kCurveAfStep = 1e-6;
constexpr double kCurveDgfStep = 1e-2;

constexpr const char* kEstimateColumns[] = {
    "from_s",         "to_s",           "readings",         "estimator",
    "residual",       "weights",        "result",           "fit_status",
    "af_mol_per_l",   "af_se",          "dgf_cal_per_mol",  "dgf_se",
    "corr_af_dgf",    "af_profile_lo",  "af_profile_hi",    "af_profile_open",
    "dgf_profile_lo", "dgf_profile_hi", "dgf_profile_open", "cond_jtj",
    "cost",           "temperature_k",  "iterations",       "af_controller",
    "dgf_controller", "reason"};

bool InWindow(const EstimateReadOptions& s, double t) {
  if (s.from && !(t >= *s.from)) return false;
  if (s.to && !(t <= *s.to)) return false;
  return true;
}

void Reject(const EstimateReadOptions& s, const std::string& problem, int& skipped) {
  if (!s.skip_bad_rows) throw io::InputError(problem);
  if (s.on_skip) s.on_skip(problem);
  ++skipped;
}

//! The run's controller had a fictitious-acid model in this pass (not the PI baseline).
bool HasModel(const RunCsvRow& row) {
  return std::isfinite(row.af_fict) && std::isfinite(row.dg_fict);
}

}  // namespace

// The run CSV: each row in the window is three readings, as the controller fitted them.
std::vector<estimation::ReadingGroup> RunCsvGroups(const io::CsvTable& t,
                                                   const EstimateReadOptions& s,
                                                   int& skipped) {
  std::vector<estimation::ReadingGroup> groups;
  std::optional<RunCsvRow> previous;
  estimation::ReadingGroup batch;
  for (const io::CsvRow& r : t.rows) {
    RunCsvRow row;
    if (auto problem = ReadRunRow(t, r, row)) {
      Reject(s, *problem, skipped);
      continue;
    }
    const RunCsvRow before = previous.value_or(row);
    previous = row;
    if (!InWindow(s, row.time_s) || (s.adapted_only && !row.adapted)) continue;
    const estimation::EstimationData d = ControllerData(row, before);
    estimation::ReadingGroup g;
    g.run_data = d;
    // A run without the controller's model (the PI baseline: af_fict, dg_fict nan) is
    // fitted from the readings alone; AdaptPar and --start previous then start from the
    // listing's initial model (afic, gfic), where the PMBC controller starts.
    g.start = HasModel(before)
                  ? estimation::FictitiousAcid{.af = before.af_fict, .dgf = before.dg_fict}
                  : estimation::kInitialAcid;
    if (HasModel(row))
      g.controller_after = estimation::FictitiousAcid{.af = row.af_fict, .dgf = row.dg_fict};
    for (const estimation::Observation& o : estimation::Observations(d, s.weights)) {
      g.readings.push_back({.line = row.line, .time_s = row.time_s, .obs = o});
    }
    if (s.by_time) {
      groups.push_back(std::move(g));
    } else {
      if (batch.readings.empty()) batch.start = g.start;
      batch.run_data = batch.readings.empty() ? g.run_data : std::nullopt;
      batch.controller_after = batch.readings.empty() ? g.controller_after : std::nullopt;
      batch.readings.insert(batch.readings.end(), g.readings.begin(), g.readings.end());
    }
  }
  if (!s.by_time && !batch.readings.empty()) groups.push_back(std::move(batch));
  return groups;
}

// The point log: one reading per row.
std::vector<estimation::ReadingGroup> PointLogGroups(const io::CsvTable& t,
                                                     const EstimateReadOptions& s,
                                                     int& skipped) {
  const std::size_t c_point = t.ColumnIndex("point");
  const std::size_t c_ph = t.ColumnIndex("ph");
  const std::size_t c_base = t.ColumnIndex("base_mol_per_l");
  const std::size_t c_t = t.ColumnIndex("temperature_k");
  const std::optional<std::size_t> c_time = t.FindColumn("time_s");
  const std::optional<std::size_t> c_dil = t.FindColumn("dilution");
  if ((s.from || s.to || s.by_time) && !c_time) {
    throw io::InputError(io::CellLocation(t.file, t.header_line, "time_s") +
                         ": --from, --to and --by-time need a time_s column; the header has none");
  }
  std::map<double, estimation::ReadingGroup> by_time;
  estimation::ReadingGroup batch;
  for (const io::CsvRow& r : t.rows) {
    const auto number = [&](std::size_t col, std::string* problem) {
      const io::ParsedNumber p = io::ParseNumberText(r.cells[col]);
      if (p.problem != io::NumberProblem::kNone) {
        *problem = io::CellLocation(t.file, r.line, t.header[col]) + ": " +
                   io::DescribeNumberProblem(r.cells[col], p.problem);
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
      problem = io::CellLocation(t.file, r.line, "point") + ": \"" + label +
                "\" is not a point; choose in, mid or out";
    }
    double ph = 0.0, base = 0.0, temp = 0.0, time = estimation::kBatchNaN, dil = 1.0;
    if (problem.empty()) ph = number(c_ph, &problem);
    if (problem.empty() && !(ph >= 0.0 && ph <= 14.0)) {
      problem = io::CellLocation(t.file, r.line, "ph") + ": pH " + io::FormatDouble(ph) +
                " is outside 0-14";
    }
    if (problem.empty()) base = number(c_base, &problem);
    if (problem.empty() && base < 0.0) {
      problem = io::CellLocation(t.file, r.line, "base_mol_per_l") + ": \"" + r.cells[c_base] +
                "\" is negative; concentrations must be >= 0 mol/L";
    }
    if (problem.empty()) temp = number(c_t, &problem);
    if (problem.empty() && !(temp > 0.0)) {
      problem = io::CellLocation(t.file, r.line, "temperature_k") + ": \"" + r.cells[c_t] +
                "\" is not a temperature; it must be > 0 K (absolute)";
    }
    if (problem.empty() && !s.allow_extrapolation && !model::InsideWaterFitRange(temp)) {
      problem = io::CellLocation(t.file, r.line, "temperature_k") + ": " + io::FormatDouble(temp) +
                " K is outside 273-333 K, the range Kw(T) was fitted on [W89 App. A]; pass "
                "--allow-extrapolation to use it anyway";
    }
    if (problem.empty() && c_time) time = number(*c_time, &problem);
    if (problem.empty()) {
      if (c_dil) {
        dil = number(*c_dil, &problem);
        if (problem.empty() && !(dil > 0.0 && dil <= 1.0)) {
          problem = io::CellLocation(t.file, r.line, "dilution") + ": " + io::FormatDouble(dil) +
                    " is outside (0, 1]";
        }
      } else if (s.dilution_from_base) {
        // At steady state Af_i / Af = AF / (AF + F_i) = 1 - e_i / bc.  [SPEC 2.1]
        dil = 1.0 - base / s.base_concentration;
        if (!(dil > 0.0)) {
          problem = io::CellLocation(t.file, r.line, "base_mol_per_l") + ": " +
                    io::FormatDouble(base) + " mol/L is not below the titrant's " +
                    io::FormatDouble(s.base_concentration) +
                    " mol/L (--base-concentration), so the dilution 1 - e/bc is not > 0; "
                    "give a dilution column or --dilution none";
        }
      }
    }
    if (!problem.empty()) {
      Reject(s, problem, skipped);
      continue;
    }
    if (c_time && !InWindow(s, time)) continue;
    const estimation::LoggedReading reading{
        .line = r.line,
        .time_s = time,
        .obs = {.ph = ph,
                .base = base,
                .dilution = dil,
                .temperature_k = temp,
                .weight = s.weights[static_cast<std::size_t>(point)]}};
    if (s.by_time) {
      by_time[time].readings.push_back(reading);
    } else {
      batch.readings.push_back(reading);
    }
  }
  std::vector<estimation::ReadingGroup> groups;
  if (s.by_time) {
    for (auto& [time, g] : by_time) groups.push_back(std::move(g));
  } else if (!batch.readings.empty()) {
    groups.push_back(std::move(batch));
  }
  return groups;
}

std::vector<std::string> EstimateColumns() {
  return std::vector<std::string>(std::begin(kEstimateColumns), std::end(kEstimateColumns));
}

std::vector<std::string> EstimateCells(const estimation::BatchOutcome& o,
                                       const std::string& estimator,
                                       const std::string& residual,
                                       const std::array<double, estimation::kNumPoints>& weights) {
  const bool est = o.result == "estimate";
  const auto num = [est](double x) { return est ? io::NumberCell(x) : std::string(); };
  const estimation::Identifiability& id = o.id;
  return {io::NumberCell(o.from_s),
          io::NumberCell(o.to_s),
          std::to_string(o.readings),
          estimator,
          residual,
          io::FormatDouble(weights[0]) + "/" + io::FormatDouble(weights[1]) + "/" +
              io::FormatDouble(weights[2]),
          o.result,
          o.fit_status,
          num(o.acid.af),
          num(o.af_se),
          num(o.acid.dgf),
          num(o.dgf_se),
          num(o.corr),
          io::NumberCell(id.af.lower),
          io::NumberCell(id.af.upper),
          id.af.ok ? (id.af.lower_at_bound || id.af.upper_at_bound ? "1" : "0") : "",
          io::NumberCell(id.dgf.lower),
          io::NumberCell(id.dgf.upper),
          id.dgf.ok ? (id.dgf.lower_at_bound || id.dgf.upper_at_bound ? "1" : "0") : "",
          io::NumberCell(id.cond_jtj),
          io::NumberCell(o.cost),
          io::NumberCell(o.temperature_k),
          std::to_string(o.iterations),
          o.controller ? io::NumberCell(o.controller->af) : std::string(),
          o.controller ? io::NumberCell(o.controller->dgf) : std::string(),
          io::TextCell(o.reason)};
}

void WriteCurveRows(std::ostream& os, const estimation::BatchOutcome& o, const CurveOptions& s) {
  const double bc = s.base_concentration;
  double e_max = o.base_max > 0.0 ? 1.25 * o.base_max : 0.25 * bc;
  if (s.dilution_from_base) e_max = std::min(e_max, 0.9 * bc);
  const double t = o.temperature_k;
  const auto ph_at = [&](const estimation::FictitiousAcid& acid, double e) {
    const double dil = s.dilution_from_base ? 1.0 - e / bc : 1.0;
    return estimation::ModelPh({.af = acid.af * dil, .dgf = acid.dgf}, e, t);
  };
  for (int i = 0; i < s.points; ++i) {
    const double e = e_max * i / (s.points - 1);
    const double ph = ph_at(o.acid, e);
    double se = estimation::kBatchNaN;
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
    io::WriteCsvRow(os,
                    {io::NumberCell(o.from_s),
                     io::NumberCell(o.to_s),
                     io::FormatDouble(e),
                     io::FormatDouble(s.dilution_from_base ? 1.0 - e / bc : 1.0),
                     io::NumberCell(ph),
                     io::NumberCell(se)});
  }
}

}  // namespace pmbc::scenario
