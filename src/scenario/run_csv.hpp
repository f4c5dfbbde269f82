// The run CSV (`pmbc run --out`): one row per 0.2 s pass. Its columns are declared once
// here, for the writer (`pmbc run`) and for the reader of the columns the estimator saw
// (`pmbc estimate`, `pmbc estimator-study --mode replay`). [docs/cli.md, The run CSV]
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "control/closed_loop.hpp"
#include "estimation/fictitious_acid.hpp"
#include "io/csv.hpp"

namespace pmbc::scenario {

//! One column of the run CSV: its name and its value in a pass.
struct RunCsvColumn {
  std::string_view name;
  double (*value)(const control::PassRecord& r);
};

//! The run CSV's columns, in file order (a run with the blender adds RunCsvBlenderColumn()).
std::span<const RunCsvColumn> RunCsvColumns();
//! The column a run with the finishing blender adds last: ph_blend.
const RunCsvColumn& RunCsvBlenderColumn();

//! The header line of a run CSV (with its newline).
std::string RunCsvHeader(bool blender);
//! Appends the row of pass `r` (with its newline): every number in shortest round-trip form.
void AppendRunCsvRow(std::string& out, const control::PassRecord& r, bool blender);

//! Writes a run CSV row by row as the passes complete (`pmbc run --out`): the header when
//! constructed, then one row per Write; keeps no more than one row in memory.
class RunCsvWriter {
 public:
  RunCsvWriter(std::ostream& os, bool blender);
  void Write(const control::PassRecord& r);

 private:
  std::ostream& os_;
  bool blender_;
  std::string line_;  // the row being formatted, reused
};

//! The columns of a `pmbc run --out` CSV that the estimator saw.
struct RunCsvRow {
  int line = 0;         //!< line in the file [-]
  double time_s = 0.0;  //!< [s]
  //! set_point, the effluent pH set point of the pass; NaN in a CSV written before the
  //! column existed (it is optional) [pH]
  double setpoint_ph = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 3> ph_true{};   //!< ph_in, ph_mid, ph_out [-]
  std::array<double, 3> ph_filt{};   //!< ph_in_filt, ph_mid_filt, ph_out_filt [-]
  std::array<double, 3> base_est{};  //!< 0, e_mid_est, e_out_est [mol/L]
  double t_in_k = 298.0, t_mid_k = 298.0, t_out_k = 298.0;  //!< [K]
  double af_lpm = 2.0;          //!< true wastewater flow of the pass [L/min]
  double base_flow_lpm = 1.11;  //!< valve output after the pass [L/min]
  double split = 0.6;           //!< the split after the pass [-]
  //! the model after the pass [mol/L]; NaN (and dg_fict too) when the run has none (PI)
  double af_fict = estimation::kInitialAcid.af;
  double dg_fict = estimation::kInitialAcid.dgf;  //!< [cal/mol]
  double af_filt_lpm = 2.0, bf_filt_lpm = 1.11;   //!< filtered flows [L/min]
  bool adapted = false;                           //!< the estimator ran in this pass
};

//! True when the table has the run CSV's columns that RunCsvRow reads.
bool IsRunCsv(const io::CsvTable& table);

//! Reads one row; on a bad cell (not a number, pH or set point outside 0-14, a negative
//! concentration or flow, a split outside [0, 1], a temperature <= 0, adapted not 0 or 1) returns
//! the message
//! "<file> line N, column 'c': ..." and leaves `row` incomplete.
std::optional<std::string> ReadRunRow(const io::CsvTable& table,
                                      const io::CsvRow& in,
                                      RunCsvRow& row);

//! Every row of a run CSV; the first bad cell is an io::InputError.
std::vector<RunCsvRow> ReadRunCsv(const io::CsvTable& table);

//! What the controller fitted at the pass `row`: the filtered pH, CalBase's e, the
//! temperatures, the filtered flows, and the split in force when the estimator ran (that of
//! `before`, the previous pass: the split before the pass's control step).
estimation::EstimationData ControllerData(const RunCsvRow& row, const RunCsvRow& before);

}  // namespace pmbc::scenario
