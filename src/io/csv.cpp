#include "io/csv.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <istream>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "io/atomic_file.hpp"
#include "io/input_error.hpp"

namespace pmbc::io {
namespace {

constexpr std::string_view kSpaces = " \t";
constexpr std::string_view kUtf8ByteOrderMark = "\xEF\xBB\xBF";
// Cells quoted in messages are cut to this many characters, so an error stays one line.
constexpr std::size_t kMaxQuotedChars = 40;

std::string_view Trim(std::string_view s) {
  const std::size_t first = s.find_first_not_of(kSpaces);
  if (first == std::string_view::npos) return {};
  const std::size_t last = s.find_last_not_of(kSpaces);
  return s.substr(first, last - first + 1);
}

// The cells of one line (without its line end), split at commas and trimmed.
std::vector<std::string> SplitCells(std::string_view line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    const std::string_view cell = line.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    cells.emplace_back(Trim(cell));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

// "\"text\"", cut to kMaxQuotedChars characters with "..." when longer.
std::string Quoted(std::string_view text) {
  std::string out = "\"";
  if (text.size() > kMaxQuotedChars) {
    out.append(text.substr(0, kMaxQuotedChars));
    out += "...";
  } else {
    out.append(text);
  }
  out += '"';
  return out;
}

// "comps.csv line 5, column 7": for a cell that has no column name.
std::string NumberedCellLocation(std::string_view file, int line, std::size_t column_index) {
  return std::string(file) + " line " + std::to_string(line) + ", column " +
         std::to_string(column_index + 1);
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ", ";
    out += names[i];
  }
  return out;
}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

}  // namespace

std::optional<std::size_t> CsvTable::FindColumn(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  return std::nullopt;
}

std::size_t CsvTable::ColumnIndex(std::string_view name) const {
  if (const auto index = FindColumn(name)) return *index;
  throw InputError(CellLocation(file, header_line, name) +
                   ": missing from the header, which has: " + JoinNames(header));
}

double CsvTable::Number(const CsvRow& row, std::size_t column) const {
  return ParseNumber(row.cells.at(column), file, row.line, header.at(column));
}

CsvReader::CsvReader(std::istream& in, std::string file) : in_(&in), file_(std::move(file)) {
  std::string line;
  if (!NextLine(line)) {
    throw InputError(file_ + ": the file is empty; expected a header row naming the columns");
  }
  std::vector<std::string> cells = SplitCells(line);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells[i].empty()) {
      throw InputError(NumberedCellLocation(file_, line_number_, i) +
                       ": the column has no name; every header cell must name its column");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (cells[j] == cells[i]) {
        throw InputError(CellLocation(file_, line_number_, cells[i]) +
                         ": the name appears twice in the header (columns " +
                         std::to_string(j + 1) + " and " + std::to_string(i + 1) +
                         "); rename or remove one");
      }
    }
  }
  header_ = std::move(cells);
  header_line_ = line_number_;
}

bool CsvReader::NextLine(std::string& line) {
  while (std::getline(*in_, line)) {
    ++line_number_;
    // A UTF-8 byte-order mark before the first line is ignored.
    if (line_number_ == 1 && std::string_view(line).starts_with(kUtf8ByteOrderMark)) {
      line.erase(0, kUtf8ByteOrderMark.size());
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF line end
    if (!Trim(line).empty()) return true;                       // blank lines are skipped
  }
  if (in_->bad()) throw InputError(file_ + ": reading the file failed");
  return false;
}

bool CsvReader::Next(CsvRow& row) {
  std::string line;
  if (!NextLine(line)) return false;
  std::vector<std::string> cells = SplitCells(line);
  const std::size_t want = header_.size();
  const std::string counts = "the row has " + std::to_string(cells.size()) +
                             " cells but the header (line " + std::to_string(header_line_) +
                             ") has " + std::to_string(want) + " columns";
  if (cells.size() < want) {
    throw InputError(CellLocation(file_, line_number_, header_[cells.size()]) + ": missing cell; " +
                     counts);
  }
  if (cells.size() > want) {
    throw InputError(NumberedCellLocation(file_, line_number_, want) + " (after '" +
                     header_.back() + "'): extra cell " + Quoted(cells[want]) + "; " + counts);
  }
  row.line = line_number_;
  row.cells = std::move(cells);
  return true;
}

void CheckCsv(std::istream& in, const std::string& file) {
  CsvReader reader(in, file);
  CsvRow row;
  while (reader.Next(row)) {
  }
}

CsvTable ParseCsv(std::string_view text, const std::string& file) {
  std::istringstream in{std::string(text)};
  CsvReader reader(in, file);
  CsvTable table;
  table.file = file;
  table.header = reader.header();
  table.header_line = reader.header_line();
  CsvRow row;
  while (reader.Next(row)) table.rows.push_back(std::move(row));
  return table;
}

CsvTable ReadCsvFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path + ": is a folder, not a file; give the path of a CSV file");
  }
  const std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) {
    const int err = errno;
    throw InputError(path + ": cannot open for reading: " + std::strerror(err));
  }
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buffer, 1, sizeof buffer, f.get());
    text.append(buffer, n);
    if (n < sizeof buffer) break;
  }
  if (std::ferror(f.get())) {
    throw InputError(path + ": reading the file failed");
  }
  return ParseCsv(text, path);
}

std::string CellLocation(std::string_view file, int line, std::string_view column) {
  return std::string(file) + " line " + std::to_string(line) + ", column '" + std::string(column) +
         "'";
}

ParsedNumber ParseNumberText(std::string_view text) {
  text = Trim(text);
  if (text.empty()) return {.value = 0.0, .problem = NumberProblem::kEmpty};
  std::string_view body = text;
  // std::from_chars takes '-' but not '+'; take one '+' that a digit or '.' follows.
  if (body.front() == '+') {
    body.remove_prefix(1);
    if (body.empty() || body.front() == '+' || body.front() == '-') {
      return {.value = 0.0, .problem = NumberProblem::kMalformed};
    }
  }
  double value = 0.0;
  const char* const last = body.data() + body.size();
  const auto [ptr, ec] = std::from_chars(body.data(), last, value);
  if (ec == std::errc::result_out_of_range) {
    return {.value = 0.0, .problem = NumberProblem::kOutOfRange};
  }
  if (ec != std::errc() || ptr != last) {
    return {.value = 0.0, .problem = NumberProblem::kMalformed};
  }
  if (!std::isfinite(value)) return {.value = 0.0, .problem = NumberProblem::kNotFinite};
  return {.value = value, .problem = NumberProblem::kNone};
}

std::string DescribeNumberProblem(std::string_view text, NumberProblem problem) {
  const std::string quoted = Quoted(Trim(text));
  switch (problem) {
    case NumberProblem::kNone:
      return quoted + " is a number";
    case NumberProblem::kEmpty:
      return "empty; expected a number";
    case NumberProblem::kMalformed:
      return quoted + " is not a number";
    case NumberProblem::kOutOfRange:
      return quoted + " is out of the range of a double";
    case NumberProblem::kNotFinite:
      return quoted + " is not a finite number";
  }
  return quoted + " is not a number";
}

double ParseNumber(std::string_view cell,
                   std::string_view file,
                   int line,
                   std::string_view column) {
  const ParsedNumber parsed = ParseNumberText(cell);
  if (parsed.problem != NumberProblem::kNone) {
    throw InputError(CellLocation(file, line, column) + ": " +
                     DescribeNumberProblem(cell, parsed.problem));
  }
  return parsed.value;
}

std::string JoinCsvCells(const std::vector<std::string>& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (cells[i].find_first_of(",\r\n") != std::string::npos) {
      throw std::invalid_argument("JoinCsvCells: cell " + std::to_string(i + 1) + " " +
                                  Quoted(cells[i]) +
                                  " holds a comma or a line break, which pmbc's CSV cannot quote");
    }
    if (i > 0) out += ',';
    out += cells[i];
  }
  return out;
}

void WriteCsvRow(std::ostream& out, const std::vector<std::string>& cells) {
  out << JoinCsvCells(cells) << '\n';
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

}  // namespace pmbc::io
