// Shared by `pmbc estimate` and `pmbc estimator-study`: flag values read as the CSV cells
// are (std::from_chars), weight sets, the cells they write, and the reader of a `pmbc run`
// CSV (the columns the estimator saw at each pass). [docs/cli.md]
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "csv.hpp"

namespace pmbc::app {

//! The flag's text as a finite number; InputError "--flag: \"x\" is not a number" otherwise.
double FlagNumber(std::string_view flag, const std::string& text);

//! The flag's text as a whole number in [min, max]; InputError otherwise.
long long FlagInteger(std::string_view flag, const std::string& text, long long min, long long max);

//! Three weights "a<sep>b<sep>c" (finite, >= 0, not all 0); InputError naming the flag.
std::array<double, 3> ParseWeightSet(std::string_view flag, std::string_view text, char sep);

//! A number cell: the round-trip text (FormatDouble), or empty when not finite.
std::string NumberCell(double x);

//! A text cell: commas become ';' and line breaks spaces (the CSV dialect has no quoting).
std::string TextCell(std::string_view text);

//! The columns of a `pmbc run --out` CSV that the estimator saw. [docs/cli.md, The run CSV]
struct RunCsvRow {
  int line = 0;                      //!< line in the file [-]
  double time_s = 0.0;               //!< [s]
  std::array<double, 3> ph_true{};   //!< ph_in, ph_mid, ph_out [-]
  std::array<double, 3> ph_filt{};   //!< ph_in_filt, ph_mid_filt, ph_out_filt [-]
  std::array<double, 3> base_est{};  //!< 0, e_mid_est, e_out_est [mol/L]
  double t_in_k = 298.0, t_mid_k = 298.0, t_out_k = 298.0;  //!< [K]
  double af_lpm = 2.0;                           //!< true wastewater flow of the pass [L/min]
  double base_flow_lpm = 1.11;                   //!< valve output after the pass [L/min]
  double split = 0.6;                            //!< the split after the pass [-]
  double af_fict = 0.0555, dg_fict = 4750.0;     //!< the model after the pass [mol/L, cal/mol]
  double af_filt_lpm = 2.0, bf_filt_lpm = 1.11;  //!< filtered flows [L/min]
  bool adapted = false;                          //!< the estimator ran in this pass
};

//! True when the table has the run CSV's columns (ph_in_filt ... adapted).
bool IsRunCsv(const CsvTable& table);

//! Reads one row; on a bad cell (not a number, pH outside 0-14, a negative concentration or
//! flow, a split outside [0, 1], a temperature <= 0, adapted not 0 or 1) returns the message
//! "<file> line N, column 'c': ..." and leaves `row` incomplete.
std::optional<std::string> ReadRunRow(const CsvTable& table, const CsvRow& in, RunCsvRow& row);

//! Every row of a run CSV; the first bad cell is an InputError.
std::vector<RunCsvRow> ReadRunCsv(const CsvTable& table);

}  // namespace pmbc::app
