#include "scenario/run_csv.hpp"

#include <cmath>
#include <limits>

#include "io/atomic_file.hpp"
#include "io/input_error.hpp"

namespace pmbc::scenario {
namespace {

using R = control::PassRecord;

// The columns of a run, in file order. [docs/cli.md, The run CSV]
constexpr RunCsvColumn kColumns[] = {
    {"time_s", [](const R& r) { return r.time_s; }},
    {"set_point", [](const R& r) { return r.setpoint_ph; }},
    {"ph_in", [](const R& r) { return r.ph[0]; }},
    {"ph_mid", [](const R& r) { return r.ph[1]; }},
    {"ph_out", [](const R& r) { return r.ph[2]; }},
    {"ph_in_meas", [](const R& r) { return r.ph_measured[0]; }},
    {"ph_mid_meas", [](const R& r) { return r.ph_measured[1]; }},
    {"ph_out_meas", [](const R& r) { return r.ph_measured[2]; }},
    {"ph_in_filt", [](const R& r) { return r.ph_filtered[0]; }},
    {"ph_mid_filt", [](const R& r) { return r.ph_filtered[1]; }},
    {"ph_out_filt", [](const R& r) { return r.ph_filtered[2]; }},
    {"base_flow_sp_lpm", [](const R& r) { return r.base_flow_sp_lpm; }},
    {"base_flow_lpm", [](const R& r) { return r.base_flow_lpm; }},
    {"split", [](const R& r) { return r.split; }},
    {"af_fict", [](const R& r) { return r.af_fict; }},
    {"dg_fict", [](const R& r) { return r.dg_fict; }},
    {"iae", [](const R& r) { return r.iae; }},
    {"weak_acid_in", [](const R& r) { return r.influent.composition.weak_acid; }},
    {"strong_acid_in", [](const R& r) { return r.influent.composition.strong_acid; }},
    {"salt_in", [](const R& r) { return r.influent.composition.salt; }},
    {"dg_in", [](const R& r) { return r.influent.dg_cal_per_mol; }},
    {"t_in_k", [](const R& r) { return r.influent.temperature_k; }},
    {"af_lpm", [](const R& r) { return r.influent.flow_lpm; }},
    {"t_mid_k", [](const R& r) { return r.t_mid_k; }},
    {"t_out_k", [](const R& r) { return r.t_out_k; }},
    {"e_mid_est", [](const R& r) { return r.e_mid_est; }},
    {"e_out_est", [](const R& r) { return r.e_out_est; }},
    {"af_filt_lpm", [](const R& r) { return r.wastewater_flow_filt_lpm; }},
    {"bf_filt_lpm", [](const R& r) { return r.base_flow_filt_lpm; }},
    {"sv", [](const R& r) { return r.sv; }},
    {"ph_ss_target", [](const R& r) { return r.ph_ss_target; }},
    {"control", [](const R& r) { return r.control_instant ? 1.0 : 0.0; }},
    {"adapted", [](const R& r) { return r.adapted ? 1.0 : 0.0; }},
};

constexpr RunCsvColumn kBlenderColumn = {"ph_blend", [](const R& r) { return r.ph_blend; }};

// The columns the estimator saw, read in the order of RunCsvRow.
constexpr std::string_view kReadColumns[] = {
    "time_s",      "ph_in",       "ph_mid",      "ph_out",        "ph_in_filt",
    "ph_mid_filt", "ph_out_filt", "e_mid_est",   "e_out_est",     "t_in_k",
    "t_mid_k",     "t_out_k",     "af_lpm",      "base_flow_lpm", "split",
    "af_fict",     "dg_fict",     "af_filt_lpm", "bf_filt_lpm",   "adapted"};

//! "nan" (or "-nan"), as io::FormatDouble writes a NaN, with spaces around it.
bool IsNanCell(std::string_view cell) {
  while (!cell.empty() && cell.front() == ' ') cell.remove_prefix(1);
  while (!cell.empty() && cell.back() == ' ') cell.remove_suffix(1);
  if (!cell.empty() && (cell.front() == '-' || cell.front() == '+')) cell.remove_prefix(1);
  return cell == "nan" || cell == "NaN" || cell == "NAN";
}

// Read when present (RunCsvRow::setpoint_ph).
constexpr std::string_view kSetpointColumn = "set_point";

constexpr bool IsWrittenColumn(std::string_view name) {
  for (const RunCsvColumn& c : kColumns) {
    if (c.name == name) return true;
  }
  return false;
}

constexpr bool ReadColumnsAreWritten() {
  for (std::string_view name : kReadColumns) {
    if (!IsWrittenColumn(name)) return false;
  }
  return true;
}
static_assert(ReadColumnsAreWritten(), "the reader reads a column the writer does not write");
static_assert(IsWrittenColumn(kSetpointColumn),
              "the reader reads a column the writer does not write");

}  // namespace

std::span<const RunCsvColumn> RunCsvColumns() { return kColumns; }

const RunCsvColumn& RunCsvBlenderColumn() { return kBlenderColumn; }

std::string RunCsvHeader(bool blender) {
  std::string out;
  for (const RunCsvColumn& c : kColumns) {
    if (!out.empty()) out += ',';
    out += c.name;
  }
  if (blender) {
    out += ',';
    out += kBlenderColumn.name;
  }
  out += '\n';
  return out;
}

void AppendRunCsvRow(std::string& out, const control::PassRecord& r, bool blender) {
  bool first = true;
  for (const RunCsvColumn& c : kColumns) {
    if (!first) out += ',';
    first = false;
    out += io::FormatDouble(c.value(r));
  }
  if (blender) {
    out += ',';
    out += io::FormatDouble(kBlenderColumn.value(r));
  }
  out += '\n';
}

RunCsvWriter::RunCsvWriter(std::ostream& os, bool blender) : os_(os), blender_(blender) {
  os_ << RunCsvHeader(blender_);
}

void RunCsvWriter::Write(const control::PassRecord& r) {
  line_.clear();
  AppendRunCsvRow(line_, r, blender_);
  os_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
}

bool IsRunCsv(const io::CsvTable& table) {
  for (std::string_view c : kReadColumns) {
    if (!table.FindColumn(c)) return false;
  }
  return true;
}

std::optional<std::string> ReadRunRow(const io::CsvTable& t, const io::CsvRow& in, RunCsvRow& row) {
  row.line = in.line;
  std::array<double, std::size(kReadColumns)> v{};
  for (std::size_t i = 0; i < std::size(kReadColumns); ++i) {
    const std::string_view name = kReadColumns[i];
    const std::size_t col = t.ColumnIndex(name);
    const std::string& cell = in.cells[col];
    const std::string where = io::CellLocation(t.file, in.line, name);
    const std::string_view n(name);
    const io::ParsedNumber p = io::ParseNumberText(cell);
    // A run without a fictitious-acid model (the PI baseline) writes nan for it (docs/cli.md).
    if ((n == "af_fict" || n == "dg_fict") && IsNanCell(cell)) {
      v[i] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    if (p.problem != io::NumberProblem::kNone)
      return where + ": " + io::DescribeNumberProblem(cell, p.problem);
    const double x = p.value;
    if (n.starts_with("ph_") && !(x >= 0.0 && x <= 14.0)) {
      return where + ": pH " + io::FormatDouble(x) + " is outside 0-14";
    }
    if ((n.starts_with("e_") || n == "af_fict") && x < 0.0) {
      return where + ": \"" + cell + "\" is negative; concentrations must be >= 0 mol/L";
    }
    if ((n == "af_lpm" || n == "af_filt_lpm") && !(x > 0.0)) {
      return where + ": wastewater flow " + io::FormatDouble(x) + " L/min must be > 0";
    }
    if ((n == "base_flow_lpm" || n == "bf_filt_lpm") && x < 0.0) {
      return where + ": base flow " + io::FormatDouble(x) + " L/min must be >= 0";
    }
    if (n == "split" && !(x >= 0.0 && x <= 1.0)) {
      return where + ": split " + io::FormatDouble(x) + " is outside [0, 1]";
    }
    if (n.starts_with("t_") && !(x > 0.0)) {
      return where + ": \"" + cell + "\" is not a temperature; it must be > 0 K (absolute)";
    }
    if (n == "adapted" && x != 0.0 && x != 1.0) {
      return where + ": \"" + cell + "\" must be 0 or 1";
    }
    v[i] = x;
  }
  row.time_s = v[0];
  row.ph_true = {v[1], v[2], v[3]};
  row.ph_filt = {v[4], v[5], v[6]};
  row.base_est = {0.0, v[7], v[8]};
  row.t_in_k = v[9];
  row.t_mid_k = v[10];
  row.t_out_k = v[11];
  row.af_lpm = v[12];
  row.base_flow_lpm = v[13];
  row.split = v[14];
  row.af_fict = v[15];
  row.dg_fict = v[16];
  row.af_filt_lpm = v[17];
  row.bf_filt_lpm = v[18];
  row.adapted = v[19] == 1.0;
  // The set point column is optional: run CSVs written before it existed have none.
  if (const std::optional<std::size_t> col = t.FindColumn(kSetpointColumn)) {
    const std::string& cell = in.cells[*col];
    const std::string where = io::CellLocation(t.file, in.line, kSetpointColumn);
    const io::ParsedNumber p = io::ParseNumberText(cell);
    if (p.problem != io::NumberProblem::kNone)
      return where + ": " + io::DescribeNumberProblem(cell, p.problem);
    if (!(p.value >= 0.0 && p.value <= 14.0)) {
      return where + ": set point " + io::FormatDouble(p.value) + " pH is outside 0-14";
    }
    row.setpoint_ph = p.value;
  }
  return std::nullopt;
}

std::vector<RunCsvRow> ReadRunCsv(const io::CsvTable& table) {
  if (!IsRunCsv(table)) {
    for (std::string_view c : kReadColumns) {
      try {
        (void)table.ColumnIndex(c);
      } catch (const io::InputError& e) {
        throw io::InputError(std::string(e.what()) + " (expected a pmbc run --out CSV)");
      }
    }
  }
  std::vector<RunCsvRow> rows;
  rows.reserve(table.rows.size());
  for (const io::CsvRow& r : table.rows) {
    RunCsvRow row;
    if (auto problem = ReadRunRow(table, r, row)) throw io::InputError(*problem);
    rows.push_back(row);
  }
  return rows;
}

estimation::EstimationData ControllerData(const RunCsvRow& row, const RunCsvRow& before) {
  return {.ph = row.ph_filt,
          .base = row.base_est,
          .influent_temperature_k = row.t_in_k,
          .effluent_temperature_k = row.t_out_k,
          .wastewater_flow_lpm = row.af_filt_lpm,
          .base_flow_lpm = row.bf_filt_lpm,
          .split = before.split};
}

}  // namespace pmbc::scenario
