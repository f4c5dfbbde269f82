// A small CSV reader and writer for the command line: a header row naming the columns,
// then data rows, each remembered with its line number in the file so that every error
// can say where it is ("comps.csv line 4, column 'salt': ...").
//
// The dialect (docs/cli.md): cells are separated by commas; there is no quoting, so a cell
// cannot contain a comma or a line break; spaces and tabs around a cell are ignored; line
// ends may be LF or CRLF; a UTF-8 byte-order mark before the header is ignored; lines that
// are empty or hold only spaces are skipped (the line numbers still count them). Every data
// row must have exactly as many cells as the header. Column names are case-sensitive.
//
// Numbers are read with std::from_chars (locale-independent): decimal or exponent notation,
// an optional leading '+' or '-', the whole cell consumed; NaN and infinity are rejected.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pmbc::io {

//! One data row of a CSV file.
struct CsvRow {
  int line = 0;                    //!< 1-based line number in the file [-]
  std::vector<std::string> cells;  //!< the cells, trimmed of surrounding spaces and tabs
};

//! A CSV file read whole: its header and its data rows.
struct CsvTable {
  std::string file;                 //!< the file's name as used in messages (the path given)
  int header_line = 0;              //!< 1-based line number of the header row [-]
  std::vector<std::string> header;  //!< column names, in file order, unique and non-empty
  std::vector<CsvRow> rows;         //!< data rows, in file order

  //! Index of column `name` in `header`, or nullopt when there is none.
  [[nodiscard]] std::optional<std::size_t> FindColumn(std::string_view name) const;

  //! Index of column `name` in `header`. Throws InputError naming the file, the header
  //! line and the missing column, and listing the columns the header has.
  [[nodiscard]] std::size_t ColumnIndex(std::string_view name) const;

  //! The cell of `row` in column `column`, read as a finite number with ParseNumber.
  [[nodiscard]] double Number(const CsvRow& row, std::size_t column) const;
};

//! Reads a CSV stream row by row, with ParseCsv's dialect, checks and messages, so that a
//! file of any length is read in memory independent of its length. The constructor reads up
//! to and including the header; each Next() reads one data row.
class CsvReader {
 public:
  //! Reads `in` up to the header; `file` names it in messages. Throws InputError when the
  //! stream holds no header (the file is empty), a header name is empty or repeated, or
  //! reading fails. `in` must outlive the reader.
  CsvReader(std::istream& in, std::string file);

  [[nodiscard]] const std::string& file() const { return file_; }
  //! 1-based line number of the header row [-].
  [[nodiscard]] int header_line() const { return header_line_; }
  //! Column names, in file order, unique and non-empty.
  [[nodiscard]] const std::vector<std::string>& header() const { return header_; }

  //! Reads the next data row into `row` (blank lines skipped); false at the end of the
  //! stream. Throws InputError (naming the file, the line and the column) when the row has
  //! a different number of cells than the header, or when reading fails.
  bool Next(CsvRow& row);

 private:
  // The next line that is not blank, its line end removed, into `line`; false at the end.
  bool NextLine(std::string& line);

  std::istream* in_;
  std::string file_;
  int line_number_ = 0;  // of the last line read
  int header_line_ = 0;
  std::vector<std::string> header_;
};

//! Reads `in` to its end with a CsvReader, throwing its first error (see ParseCsv); keeps
//! nothing. `file` names the stream in messages.
void CheckCsv(std::istream& in, const std::string& file);

//! Parses CSV text; `file` names it in messages. Throws InputError (naming the file, the
//! line and the column) when the text is empty, a header name is empty or repeated, or a
//! row has a different number of cells than the header. A header without rows is valid.
[[nodiscard]] CsvTable ParseCsv(std::string_view text, const std::string& file);

//! Reads and parses the CSV file at `path` (see ParseCsv). Throws InputError naming the
//! file when it does not exist or cannot be read.
[[nodiscard]] CsvTable ReadCsvFile(const std::string& path);

//! "comps.csv line 4, column 'salt'": where a cell is, as every cell error begins.
[[nodiscard]] std::string CellLocation(std::string_view file, int line, std::string_view column);

//! Why a text is not a usable number.
enum class NumberProblem {
  kNone,        //!< it is a finite number
  kEmpty,       //!< nothing but spaces
  kMalformed,   //!< not a number, or trailing characters after one ("0.05x")
  kOutOfRange,  //!< too large (or too small) for a double ("1e400")
  kNotFinite,   //!< "nan", "inf" or "infinity"
};

//! The outcome of ParseNumberText: `value` is meaningful only when `problem` is kNone.
struct ParsedNumber {
  double value = 0.0;
  NumberProblem problem = NumberProblem::kNone;
};

//! Reads `text`, trimmed of surrounding spaces and tabs, as a finite double with
//! std::from_chars; the whole text must be consumed. Never throws.
[[nodiscard]] ParsedNumber ParseNumberText(std::string_view text);

//! Why `text` was rejected, for a message: e.g. "\"0.05x\" is not a number".
[[nodiscard]] std::string DescribeNumberProblem(std::string_view text, NumberProblem problem);

//! Reads a CSV cell as a finite number (ParseNumberText). Throws InputError
//!   "<file> line <line>, column '<column>': <why>"
//! when the cell is empty, malformed, out of range or not finite.
[[nodiscard]] double ParseNumber(std::string_view cell,
                                 std::string_view file,
                                 int line,
                                 std::string_view column);

//! The cells joined with commas (no line end). Throws std::invalid_argument when a cell
//! holds a comma or a line break, which this dialect cannot represent.
[[nodiscard]] std::string JoinCsvCells(const std::vector<std::string>& cells);

//! Writes JoinCsvCells(cells) and a '\n' to `out`.
void WriteCsvRow(std::ostream& out, const std::vector<std::string>& cells);

//! A number cell: the round-trip text (FormatDouble), or empty when not finite.
[[nodiscard]] std::string NumberCell(double x);

//! A text cell: commas become ';' and line breaks spaces (the dialect has no quoting).
[[nodiscard]] std::string TextCell(std::string_view text);

}  // namespace pmbc::io
