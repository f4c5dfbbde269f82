// The CSV reader and writer (src/io/csv.hpp), and number parsing.
#include "io/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/input_error.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::io {
namespace {

using test::Contains;

// The message of the InputError `f` throws, or "<no InputError>".
std::string InputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

TEST(ParseCsv, KeepsHeaderAndRowsWithTheirFileLineNumbers) {
  const CsvTable t = ParseCsv("a,b,c\n1,2,3\n4,5,6\n", "t.csv");
  EXPECT_EQ(t.file, "t.csv");
  EXPECT_EQ(t.header_line, 1);
  EXPECT_EQ(t.header, (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].line, 2);
  EXPECT_EQ(t.rows[0].cells, (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(t.rows[1].line, 3);
  EXPECT_EQ(t.rows[1].cells, (std::vector<std::string>{"4", "5", "6"}));
}

TEST(ParseCsv, SkipsBlankLinesButCountsThemInLineNumbers) {
  const CsvTable t = ParseCsv("\n  \na,b\n\n1,2\n \t \n3,4\n\n", "t.csv");
  EXPECT_EQ(t.header_line, 3);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].line, 5);
  EXPECT_EQ(t.rows[1].line, 7);
}

TEST(ParseCsv, AcceptsCrlfLineEndsAndTrimsSpacesAroundCells) {
  const CsvTable t = ParseCsv(" a ,\tb\r\n 1 , 2\t\r\n\r\n3,4\r\n", "t.csv");
  EXPECT_EQ(t.header, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].cells, (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(t.rows[1].line, 4);
  EXPECT_EQ(t.rows[1].cells, (std::vector<std::string>{"3", "4"}));
}

TEST(ParseCsv, ReadsALastLineWithoutLineEnd) {
  const CsvTable t = ParseCsv("a,b\n1,2", "t.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0].cells, (std::vector<std::string>{"1", "2"}));
}

TEST(ParseCsv, IgnoresAUtf8ByteOrderMarkBeforeTheHeader) {
  const CsvTable t = ParseCsv("\xEF\xBB\xBFweak_acid,salt\n1,2\n", "t.csv");
  EXPECT_EQ(t.header.front(), "weak_acid");
}

TEST(ParseCsv, AcceptsAHeaderWithoutRows) {
  const CsvTable t = ParseCsv("a,b\n", "t.csv");
  EXPECT_EQ(t.header.size(), 2u);
  EXPECT_TRUE(t.rows.empty());
}

TEST(ParseCsv, RejectsEmptyTextNamingTheFile) {
  EXPECT_EQ(InputErrorOf([] { (void)ParseCsv("", "e.csv"); }),
            "e.csv: the file is empty; expected a header row naming the columns");
  EXPECT_TRUE(Contains(InputErrorOf([] { (void)ParseCsv(" \r\n\n\t\n", "e.csv"); }),
                       "e.csv: the file is empty"));
}

TEST(ParseCsv, RejectsADuplicateColumnNamingItAndBothPositions) {
  EXPECT_EQ(InputErrorOf([] { (void)ParseCsv("\nsalt,base,salt\n1,2,3\n", "d.csv"); }),
            "d.csv line 2, column 'salt': the name appears twice in the header (columns 1 and "
            "3); rename or remove one");
}

TEST(ParseCsv, RejectsAnEmptyColumnName) {
  EXPECT_EQ(InputErrorOf([] { (void)ParseCsv("a, ,c\n1,2,3\n", "n.csv"); }),
            "n.csv line 1, column 2: the column has no name; every header cell must name its "
            "column");
}

TEST(ParseCsv, RejectsARowWithTooFewCellsNamingTheFirstMissingColumn) {
  EXPECT_EQ(InputErrorOf([] { (void)ParseCsv("a,b,c\n1,2,3\n\n4,5\n", "f.csv"); }),
            "f.csv line 4, column 'c': missing cell; the row has 2 cells but the header "
            "(line 1) has 3 columns");
}

TEST(ParseCsv, RejectsARowWithTooManyCellsNamingTheExtraCell) {
  EXPECT_EQ(InputErrorOf([] { (void)ParseCsv("a,b\n1,2\n3,4,5\n", "m.csv"); }),
            "m.csv line 3, column 3 (after 'b'): extra cell \"5\"; the row has 3 cells but the "
            "header (line 1) has 2 columns");
  // A trailing comma is an extra, empty cell.
  EXPECT_TRUE(Contains(InputErrorOf([] { (void)ParseCsv("a,b\n1,2,\n", "m.csv"); }),
                       "m.csv line 2, column 3 (after 'b'): extra cell \"\""));
}

TEST(CsvTable, ColumnIndexFindsColumnsInAnyOrder) {
  const CsvTable t = ParseCsv("salt,weak_acid,dg\n1,2,3\n", "t.csv");
  EXPECT_EQ(t.ColumnIndex("weak_acid"), 1u);
  EXPECT_EQ(t.ColumnIndex("dg"), 2u);
  EXPECT_EQ(t.ColumnIndex("salt"), 0u);
  EXPECT_FALSE(t.FindColumn("Salt").has_value());  // names are case-sensitive
}

TEST(CsvTable, ColumnIndexThrowsNamingTheFileHeaderLineAndMissingColumn) {
  const CsvTable t = ParseCsv("\nweak_acid,base\n1,2\n", "c.csv");
  EXPECT_EQ(InputErrorOf([&] { (void)t.ColumnIndex("salt"); }),
            "c.csv line 2, column 'salt': missing from the header, which has: weak_acid, base");
}

TEST(CsvTable, NumberReadsACellAndNamesItsLineAndColumnWhenBad) {
  const CsvTable t = ParseCsv("a,b\n1.5,2\n3,x\n", "t.csv");
  EXPECT_EQ(t.Number(t.rows[0], 0), 1.5);
  EXPECT_EQ(InputErrorOf([&] { (void)t.Number(t.rows[1], 1); }),
            "t.csv line 3, column 'b': \"x\" is not a number");
}

TEST(ParseNumber, ReadsDecimalExponentAndSignedNumbers) {
  EXPECT_EQ(ParseNumber("0.05", "f", 2, "c"), 0.05);
  EXPECT_EQ(ParseNumber("5e-3", "f", 2, "c"), 0.005);
  EXPECT_EQ(ParseNumber("1E+2", "f", 2, "c"), 100.0);
  EXPECT_EQ(ParseNumber("-0.1", "f", 2, "c"), -0.1);
  EXPECT_EQ(ParseNumber("+7", "f", 2, "c"), 7.0);
  EXPECT_EQ(ParseNumber(".5", "f", 2, "c"), 0.5);
  EXPECT_EQ(ParseNumber("298", "f", 2, "c"), 298.0);
}

TEST(ParseNumber, AllowsSpacesAndTabsAroundTheNumber) {
  EXPECT_EQ(ParseNumber("  0.0055\t", "f", 2, "c"), 0.0055);
}

TEST(ParseNumber, ReadsBackFormatDoubleExactly) {
  for (const double v : {0.1,
                         0.0055,
                         1.0 / 3.0,
                         2.4435827456640107,
                         1e-300,
                         5e-324,
                         std::numeric_limits<double>::max(),
                         -123456.789}) {
    EXPECT_EQ(ParseNumber(FormatDouble(v), "f", 2, "c"), v) << FormatDouble(v);
  }
}

TEST(ParseNumber, RejectsTrailingCharactersNamingFileLineAndColumn) {
  EXPECT_EQ(InputErrorOf([] { (void)ParseNumber("0.05x", "comps.csv", 4, "salt"); }),
            "comps.csv line 4, column 'salt': \"0.05x\" is not a number");
}

TEST(ParseNumber, RejectsEmptyAndBlankCells) {
  EXPECT_EQ(InputErrorOf([] { (void)ParseNumber("", "comps.csv", 3, "base"); }),
            "comps.csv line 3, column 'base': empty; expected a number");
  EXPECT_EQ(ParseNumberText(" \t ").problem, NumberProblem::kEmpty);
}

TEST(ParseNumber, RejectsNanAndInfinity) {
  for (const char* text : {"nan", "NaN", "-nan", "inf", "-inf", "infinity"}) {
    EXPECT_EQ(ParseNumberText(text).problem, NumberProblem::kNotFinite) << text;
  }
  EXPECT_EQ(InputErrorOf([] { (void)ParseNumber("nan", "comps.csv", 2, "salt"); }),
            "comps.csv line 2, column 'salt': \"nan\" is not a finite number");
}

TEST(ParseNumber, RejectsNumbersOutOfTheRangeOfADouble) {
  EXPECT_EQ(ParseNumberText("1e400").problem, NumberProblem::kOutOfRange);
  EXPECT_EQ(ParseNumberText("-1e400").problem, NumberProblem::kOutOfRange);
  EXPECT_TRUE(Contains(InputErrorOf([] { (void)ParseNumber("1e400", "f.csv", 2, "dg"); }),
                       "f.csv line 2, column 'dg': \"1e400\" is out of the range"));
}

TEST(ParseNumber, RejectsTextThatIsNotOneDecimalNumber) {
  for (const char* text : {"x",
                           "0.05x",
                           "1.2.3",
                           "--1",
                           "+-1",
                           "++1",
                           "+",
                           "-",
                           ".",
                           "1e",
                           "1 2",
                           "0x10",
                           "1,5",
                           "5 mol/L",
                           "\"0.05\""}) {
    EXPECT_EQ(ParseNumberText(text).problem, NumberProblem::kMalformed) << text;
  }
}

TEST(ParseNumber, QuotesAtMostFortyCharactersOfABadCell) {
  const std::string cell(100, 'z');
  const std::string message = InputErrorOf([&] { (void)ParseNumber(cell, "f", 2, "c"); });
  EXPECT_TRUE(Contains(message, "\"" + std::string(40, 'z') + "...\" is not a number"));
  EXPECT_EQ(message.find(std::string(41, 'z')), std::string::npos);
}

TEST(ReadCsvFile, ReadsAFileWithCrlfLineEnds) {
  test::ScratchDir dir;
  test::WriteText(dir / "in.csv", "a,b\r\n1,2\r\n");
  const std::string path = (dir / "in.csv").string();
  const CsvTable t = ReadCsvFile(path);
  EXPECT_EQ(t.file, path);
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0].cells, (std::vector<std::string>{"1", "2"}));
}

TEST(ReadCsvFile, ThrowsNamingAMissingFile) {
  test::ScratchDir dir;
  const std::string path = (dir / "absent.csv").string();
  EXPECT_EQ(InputErrorOf([&] { (void)ReadCsvFile(path); }),
            path + ": cannot open for reading: No such file or directory");
}

TEST(ReadCsvFile, ThrowsNamingAFolder) {
  test::ScratchDir dir;
  const std::string path = dir.work().string();
  EXPECT_TRUE(
      Contains(InputErrorOf([&] { (void)ReadCsvFile(path); }), path + ": is a folder, not a file"));
}

TEST(JoinCsvCells, JoinsCellsWithCommas) {
  EXPECT_EQ(JoinCsvCells({"a", "", "1.5"}), "a,,1.5");
  EXPECT_EQ(JoinCsvCells({"only"}), "only");
  EXPECT_EQ(JoinCsvCells({}), "");
}

TEST(JoinCsvCells, RejectsCellsHoldingCommasOrLineBreaks) {
  EXPECT_THROW((void)JoinCsvCells({"a", "b,c"}), std::invalid_argument);
  EXPECT_THROW((void)JoinCsvCells({"a\nb"}), std::invalid_argument);
  EXPECT_THROW((void)JoinCsvCells({"a\r"}), std::invalid_argument);
}

TEST(WriteCsvRow, WritesTheJoinedCellsAndALineFeed) {
  std::ostringstream out;
  WriteCsvRow(out, {"ph", "x"});
  WriteCsvRow(out, {"7", "1e-05"});
  EXPECT_EQ(out.str(), "ph,x\n7,1e-05\n");
}

TEST(WriteCsvRow, OutputReadsBackAsTheSameTable) {
  std::ostringstream out;
  WriteCsvRow(out, {"a", "b"});
  WriteCsvRow(out, {FormatDouble(0.1), FormatDouble(-2.5e-12)});
  const CsvTable t = ParseCsv(out.str(), "round.csv");
  EXPECT_EQ(t.header, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(t.Number(t.rows[0], 0), 0.1);
  EXPECT_EQ(t.Number(t.rows[0], 1), -2.5e-12);
}

TEST(CsvReader, ReadsRowByRowWhatParseCsvReadsWhole) {
  const std::string text = "\xEF\xBB\xBF a ,b\r\n\n1,2\r\n \t \n3 , 4\n5,6";
  const CsvTable whole = ParseCsv(text, "t.csv");
  std::istringstream in(text);
  CsvReader reader(in, "t.csv");
  EXPECT_EQ(reader.header(), whole.header);
  EXPECT_EQ(reader.header_line(), 1);
  CsvRow row;
  std::size_t n = 0;
  while (reader.Next(row)) {
    ASSERT_LT(n, whole.rows.size());
    EXPECT_EQ(row.line, whole.rows[n].line);
    EXPECT_EQ(row.cells, whole.rows[n].cells);
    ++n;
  }
  EXPECT_EQ(n, 3u);
  EXPECT_EQ(whole.rows.back().line, 6);
}

TEST(CsvReader, ThrowsABadRowsErrorOnlyWhenTheRowIsRead) {
  std::istringstream in("a,b\n1,2\n3\n");
  CsvReader reader(in, "t.csv");
  CsvRow row;
  EXPECT_TRUE(reader.Next(row));
  EXPECT_EQ(InputErrorOf([&] { (void)reader.Next(row); }),
            InputErrorOf([] { (void)ParseCsv("a,b\n1,2\n3\n", "t.csv"); }));
  std::istringstream empty(" \n\n");
  EXPECT_EQ(InputErrorOf([&] { CsvReader r(empty, "t.csv"); }),
            "t.csv: the file is empty; expected a header row naming the columns");
  std::istringstream bad("a,b\n1,2,3\n");
  EXPECT_TRUE(Contains(InputErrorOf([&] { CheckCsv(bad, "t.csv"); }),
                       "t.csv line 2, column 3 (after 'b'): extra cell \"3\""));
}

}  // namespace
}  // namespace pmbc::io
