#include "estimation_io.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "atomic_file.hpp"
#include "cli_error.hpp"

namespace pmbc::app {
namespace {

// The run CSV's columns read, in the order of RunCsvRow.
constexpr const char* kRunColumns[] = {"time_s",     "ph_in",         "ph_mid",      "ph_out",
                                       "ph_in_filt", "ph_mid_filt",   "ph_out_filt", "e_mid_est",
                                       "e_out_est",  "t_in_k",        "t_mid_k",     "t_out_k",
                                       "af_lpm",     "base_flow_lpm", "split",       "af_fict",
                                       "dg_fict",    "af_filt_lpm",   "bf_filt_lpm", "adapted"};

}  // namespace

double FlagNumber(std::string_view flag, const std::string& text) {
  const ParsedNumber parsed = ParseNumberText(text);
  if (parsed.problem != NumberProblem::kNone) {
    throw InputError(std::string(flag) + ": " + DescribeNumberProblem(text, parsed.problem));
  }
  return parsed.value;
}

long long FlagInteger(std::string_view flag,
                      const std::string& text,
                      long long min,
                      long long max) {
  long long value = 0;
  const char* const first = text.data();
  const char* const last = first + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last || value < min || value > max) {
    throw InputError(std::string(flag) + ": \"" + text + "\" is not a whole number from " +
                     std::to_string(min) + " to " + std::to_string(max));
  }
  return value;
}

std::array<double, 3> ParseWeightSet(std::string_view flag, std::string_view text, char sep) {
  std::array<double, 3> w{};
  std::size_t start = 0;
  double sum = 0.0;
  const std::string sep_text(1, sep);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::size_t end = i < 2 ? text.find(sep, start) : text.size();
    if (end == std::string_view::npos ||
        (i == 2 && text.find(sep, start) != std::string_view::npos)) {
      throw InputError(std::string(flag) + ": \"" + std::string(text) +
                       "\" is not three weights a" + sep_text + "b" + sep_text +
                       "c (influent, midpoint, effluent)");
    }
    const std::string cell(text.substr(start, end - start));
    const ParsedNumber p = ParseNumberText(cell);
    if (p.problem != NumberProblem::kNone) {
      throw InputError(std::string(flag) + ": weight " + std::to_string(i + 1) + ": " +
                       DescribeNumberProblem(cell, p.problem));
    }
    if (p.value < 0.0) {
      throw InputError(std::string(flag) + ": weight \"" + cell +
                       "\" is negative; weights must be >= 0");
    }
    w[i] = p.value;
    sum += p.value;
    start = end + 1;
  }
  if (!(sum > 0.0)) {
    throw InputError(std::string(flag) + ": \"" + std::string(text) +
                     "\": at least one weight must be > 0");
  }
  return w;
}

std::string NumberCell(double x) { return std::isfinite(x) ? FormatDouble(x) : std::string(); }

std::string TextCell(std::string_view text) {
  std::string s(text);
  for (char& c : s) {
    if (c == ',') c = ';';
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

bool IsRunCsv(const CsvTable& table) {
  for (const char* c : kRunColumns) {
    if (!table.FindColumn(c)) return false;
  }
  return true;
}

std::optional<std::string> ReadRunRow(const CsvTable& t, const CsvRow& in, RunCsvRow& row) {
  row.line = in.line;
  std::array<double, std::size(kRunColumns)> v{};
  for (std::size_t i = 0; i < std::size(kRunColumns); ++i) {
    const char* name = kRunColumns[i];
    const std::size_t col = t.ColumnIndex(name);
    const std::string& cell = in.cells[col];
    const std::string where = CellLocation(t.file, in.line, name);
    const ParsedNumber p = ParseNumberText(cell);
    if (p.problem != NumberProblem::kNone)
      return where + ": " + DescribeNumberProblem(cell, p.problem);
    const double x = p.value;
    const std::string_view n(name);
    if (n.starts_with("ph_") && !(x >= 0.0 && x <= 14.0)) {
      return where + ": pH " + FormatDouble(x) + " is outside 0-14";
    }
    if ((n.starts_with("e_") || n == "af_fict") && x < 0.0) {
      return where + ": \"" + cell + "\" is negative; concentrations must be >= 0 mol/L";
    }
    if ((n == "af_lpm" || n == "af_filt_lpm") && !(x > 0.0)) {
      return where + ": wastewater flow " + FormatDouble(x) + " L/min must be > 0";
    }
    if ((n == "base_flow_lpm" || n == "bf_filt_lpm") && x < 0.0) {
      return where + ": base flow " + FormatDouble(x) + " L/min must be >= 0";
    }
    if (n == "split" && !(x >= 0.0 && x <= 1.0)) {
      return where + ": split " + FormatDouble(x) + " is outside [0, 1]";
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
  return std::nullopt;
}

std::vector<RunCsvRow> ReadRunCsv(const CsvTable& table) {
  if (!IsRunCsv(table)) {
    for (const char* c : kRunColumns) {
      try {
        (void)table.ColumnIndex(c);
      } catch (const InputError& e) {
        throw InputError(std::string(e.what()) + " (expected a pmbc run --out CSV)");
      }
    }
  }
  std::vector<RunCsvRow> rows;
  rows.reserve(table.rows.size());
  for (const CsvRow& r : table.rows) {
    RunCsvRow row;
    if (auto problem = ReadRunRow(table, r, row)) throw InputError(*problem);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace pmbc::app
