// The CSVs of `pmbc estimate`: the readings of a point log or a `pmbc run --out` CSV, checked
// and grouped (one batch, or one group per instant), the estimates' columns and rows, and the
// fitted titration curve. [docs/cli.md, docs/estimation.md]
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "estimation/batch_estimate.hpp"
#include "io/csv.hpp"

namespace pmbc::scenario {

//! What is read, and how.
struct EstimateReadOptions {
  std::optional<double> from, to;    //!< the window of time_s [s]
  bool by_time = false;              //!< one group per instant, else one batch
  bool adapted_only = false;         //!< run CSV: only passes with adapted = 1
  bool skip_bad_rows = false;        //!< skip a bad row (on_skip sees it), else throw InputError
  bool allow_extrapolation = false;  //!< point log: temperatures outside Kw's 273-333 K
  bool dilution_from_base = true;    //!< point log without a dilution column: 1 - e/bc, else 1
  double base_concentration = 0.1;   //!< titrant bc [mol/L]
  std::array<double, estimation::kNumPoints> weights{};  //!< of in, mid, out
  std::function<void(const std::string&)> on_skip;       //!< told of every skipped row
};

//! The run CSV: each row in the window is three readings, as the controller fitted them.
//! Counts skipped rows in `skipped`.
std::vector<estimation::ReadingGroup> RunCsvGroups(const io::CsvTable& t,
                                                   const EstimateReadOptions& s,
                                                   int& skipped);

//! The point log: one reading per row (point, ph, base_mol_per_l, temperature_k; optional
//! time_s, dilution). Counts skipped rows in `skipped`.
std::vector<estimation::ReadingGroup> PointLogGroups(const io::CsvTable& t,
                                                     const EstimateReadOptions& s,
                                                     int& skipped);

//! The columns of the estimates CSV.
std::vector<std::string> EstimateColumns();

//! One outcome as a row of the estimates CSV; `estimator` and `residual` as the row names
//! them, `weights` of in, mid, out.
std::vector<std::string> EstimateCells(const estimation::BatchOutcome& o,
                                       const std::string& estimator,
                                       const std::string& residual,
                                       const std::array<double, estimation::kNumPoints>& weights);

//! The fitted curve's settings.
struct CurveOptions {
  double base_concentration = 0.1;  //!< titrant bc [mol/L]
  bool dilution_from_base = true;   //!< the acid diluted by 1 - e/bc, else not at all
  int points = 201;                 //!< points of the curve
};

//! The fitted titration curve of one estimate: pH against base e, the acid diluted by
//! 1 - e/bc (the mixers' steady state) or not at all, at the fit's temperature; the pH's SE
//! by the gradient of the model pH and the estimate's covariance.
void WriteCurveRows(std::ostream& os, const estimation::BatchOutcome& o, const CurveOptions& s);

}  // namespace pmbc::scenario
