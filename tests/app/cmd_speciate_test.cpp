// `pmbc speciate` end to end: the built binary on good and bad CSV files.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "model/composition.hpp"
#include "model/equilibrium.hpp"
#include "model/equilibrium_thesis.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::app {
namespace {

using test::Contains;
using test::ReadText;
using test::RunPmbc;
using test::RunResult;
using test::ScratchDir;
using test::SplitLines;
using test::WriteText;

const std::string kHeader = "weak_acid,strong_acid,salt,base,dg,temperature\n";
// Three rows, on lines 2-4; the bad-input tests spoil line 4.
const std::string kRow2 = "0.05,0.0055,0.005,0,5000,298\n";
const std::string kRow3 = "0.05,0.0055,0.005,0.05,5000,298\n";

struct Input {
  double weak_acid, strong_acid, salt, base, dg, temperature;
};

// The header and one line per input, in round-trip number text.
std::string CsvText(const std::vector<Input>& inputs) {
  std::string text = kHeader;
  for (const Input& in : inputs) {
    text += io::JoinCsvCells({io::FormatDouble(in.weak_acid),
                              io::FormatDouble(in.strong_acid),
                              io::FormatDouble(in.salt),
                              io::FormatDouble(in.base),
                              io::FormatDouble(in.dg),
                              io::FormatDouble(in.temperature)}) +
            "\n";
  }
  return text;
}

// Runs `pmbc speciate --in comps.csv --out ph.csv <extra>` on `text`.
RunResult Speciate(const ScratchDir& dir, const std::string& text, const std::string& extra = "") {
  WriteText(dir / "comps.csv", text);
  return RunPmbc(dir, "speciate --in comps.csv --out ph.csv " + extra);
}

// The checks every rejected input must pass: exit code 2, one line on stderr that starts
// "pmbc: error: comps.csv" and holds each of `parts`, nothing on stdout, and nothing but
// the input left in the folder.
void ExpectRejected(const ScratchDir& dir,
                    const RunResult& r,
                    const std::vector<std::string>& parts) {
  EXPECT_EQ(r.exit_code, 2);
  const std::vector<std::string> lines = SplitLines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("pmbc: error: comps.csv", 0), 0u) << lines[0];
  for (const std::string& part : parts) EXPECT_TRUE(Contains(lines[0], part));
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(std::filesystem::exists(dir / "ph.csv"));
  EXPECT_EQ(dir.WorkEntries(), (std::vector<std::string>{"comps.csv"}));
}

TEST(Speciate, WritesInputColumnsThenResultsMatchingSolveSpeciation) {
  ScratchDir dir;
  const std::vector<Input> inputs = {
      {0.05, 0.0055, 0.005, 0.0, 5000, 298},     // the base wastewater, pH about 2.4
      {0.05, 0.0055, 0.005, 0.0552, 5000, 298},  // near neutral
      {0.05, 0.0055, 0.005, 0.1, 5000, 298},     // excess base, pH about 12.6
      {0.03, 0.01, 0.00005, 0.02, 7000, 283},
      {0.06, 0.004, 0.002, 0.07, 6000, 323},
      {0.0, 0.0, 0.0, 0.0, 5000, 298},  // pure water
  };
  const std::string text = CsvText(inputs);
  const RunResult r = Speciate(dir, text);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");

  const io::CsvTable out = io::ReadCsvFile((dir / "ph.csv").string());
  EXPECT_EQ(out.header,
            (std::vector<std::string>{"weak_acid",
                                      "strong_acid",
                                      "salt",
                                      "base",
                                      "dg",
                                      "temperature",
                                      "ph",
                                      "x",
                                      "delta",
                                      "iterations",
                                      "restarts"}));
  const std::vector<std::string> in_lines = SplitLines(text);
  ASSERT_EQ(out.rows.size(), inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const io::CsvRow& row = out.rows[i];
    // The input cells come back as read.
    const std::vector<std::string> in_cells(row.cells.begin(), row.cells.begin() + 6);
    EXPECT_EQ(io::JoinCsvCells(in_cells), in_lines[i + 1]);
    const Input& in = inputs[i];
    const model::SpeciationResult s = model::SolveSpeciation({.weak_acid = in.weak_acid,
                                                              .strong_acid = in.strong_acid,
                                                              .salt = in.salt,
                                                              .base = in.base},
                                                             in.dg,
                                                             in.temperature);
    // Round-trip text: the same build gives the same doubles.
    EXPECT_EQ(out.Number(row, 6), s.ph) << "row " << i;
    EXPECT_EQ(out.Number(row, 7), s.x) << "row " << i;
    EXPECT_EQ(out.Number(row, 8), s.delta) << "row " << i;
    EXPECT_EQ(row.cells[9], std::to_string(s.iterations)) << "row " << i;
    EXPECT_EQ(row.cells[10], "0") << "row " << i;
  }
}

TEST(Speciate, ThesisSolverWarmStartsEachRowFromThePreviousRow) {
  ScratchDir dir;
  // From (x, delta) = (1e-5, 0) the thesis Newton reaches pH 12.6 without a restart; from
  // there the base wastewater at zero base needs one (PMBC.BAS DataGen's restarts).
  const std::vector<Input> inputs = {
      {0.05, 0.0055, 0.005, 0.1, 5000, 298},
      {0.05, 0.0055, 0.005, 0.0, 5000, 298},
      {0.05, 0.0055, 0.005, 0.01, 5000, 298},
  };
  const std::string text = CsvText(inputs);
  const RunResult r = Speciate(dir, text, "--solver thesis");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::CsvTable out = io::ReadCsvFile((dir / "ph.csv").string());
  ASSERT_EQ(out.rows.size(), inputs.size());
  const std::size_t ph = out.ColumnIndex("ph");
  const std::size_t x = out.ColumnIndex("x");
  const std::size_t delta = out.ColumnIndex("delta");
  const std::size_t iterations = out.ColumnIndex("iterations");
  const std::size_t restarts = out.ColumnIndex("restarts");

  model::ThesisNewtonState state;  // (1e-5, 0), carried from row to row
  int total_restarts = 0;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const Input& in = inputs[i];
    const model::Composition c{
        .weak_acid = in.weak_acid, .strong_acid = in.strong_acid, .salt = in.salt, .base = in.base};
    const model::ThesisSpeciationResult s =
        model::ThesisSpeciation(c,
                                model::DissociationConstant(in.dg, in.temperature),
                                model::WaterIonProduct(in.temperature),
                                state);
    const io::CsvRow& row = out.rows[i];
    EXPECT_EQ(out.Number(row, ph), s.ph) << "row " << i;
    EXPECT_EQ(out.Number(row, x), state.x) << "row " << i;
    EXPECT_EQ(out.Number(row, delta), state.delta) << "row " << i;
    EXPECT_EQ(row.cells[iterations], std::to_string(s.iterations)) << "row " << i;
    const int row_restarts = s.singular_restarts + s.negative_restarts;
    EXPECT_EQ(row.cells[restarts], std::to_string(row_restarts)) << "row " << i;
    total_restarts += row_restarts;
    // Both solvers find the same equilibrium. The thesis forms [H+] = alpha + x + delta,
    // which cancels digits in base: ~6e-7 pH at pH 12.6 (alpha + x ~ 0.055, h ~ 2e-13).
    constexpr double kSolverPhAbsTol = 1e-5;
    EXPECT_NEAR(
        out.Number(row, ph), model::SolveSpeciation(c, in.dg, in.temperature).ph, kSolverPhAbsTol)
        << "row " << i;
  }
  EXPECT_GT(total_restarts, 0) << "the case meant to exercise the restarts column had none";
}

TEST(Speciate, AcceptsAnyColumnOrderSpacesAndCrlfAndPassesExtraColumnsThrough) {
  ScratchDir dir;
  const RunResult r = Speciate(dir,
                               "sample , temperature,dg,base,salt,strong_acid,weak_acid\r\n"
                               "A1, 298 ,5000,0,0.005,0.0055,0.05\r\n"
                               "\r\n"
                               "B2,298,5000,0.05,0.005,0.0055,0.05\r\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = SplitLines(ReadText(dir / "ph.csv"));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0],
            "sample,temperature,dg,base,salt,strong_acid,weak_acid,ph,x,delta,"
            "iterations,restarts");
  EXPECT_EQ(lines[1].rfind("A1,298,5000,0,0.005,0.0055,0.05,", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("B2,298,5000,0.05,0.005,0.0055,0.05,", 0), 0u) << lines[2];
  const io::CsvTable out = io::ReadCsvFile((dir / "ph.csv").string());
  const double ph =
      model::SolveSpeciation({.weak_acid = 0.05, .strong_acid = 0.0055, .salt = 0.005}, 5000, 298)
          .ph;
  EXPECT_EQ(out.Number(out.rows[0], out.ColumnIndex("ph")), ph);
}

TEST(Speciate, WritesOnlyTheHeaderForAHeaderWithoutRows) {
  ScratchDir dir;
  const RunResult r = Speciate(dir, kHeader);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadText(dir / "ph.csv"),
            "weak_acid,strong_acid,salt,base,dg,temperature,ph,x,delta,iterations,restarts\n");
}

TEST(Speciate, RejectsANegativeConcentrationNamingLineAndColumn) {
  ScratchDir dir;
  const RunResult r = Speciate(dir, kHeader + kRow2 + kRow3 + "0.05,0.0055,-0.1,0,5000,298\n");
  ExpectRejected(dir, r, {});
  EXPECT_EQ(r.err,
            "pmbc: error: comps.csv line 4, column 'salt': \"-0.1\" is negative; concentrations "
            "must be >= 0 mol/L\n");
}

TEST(Speciate, RejectsANanConcentration) {
  ScratchDir dir;
  const RunResult r = Speciate(dir, kHeader + kRow2 + kRow3 + "nan,0.0055,0.005,0,5000,298\n");
  ExpectRejected(dir, r, {"comps.csv line 4, column 'weak_acid'", "not a finite number"});
}

TEST(Speciate, RejectsAMissingColumnNamingIt) {
  ScratchDir dir;
  const RunResult r = Speciate(dir,
                               "weak_acid,strong_acid,base,dg,temperature\n"
                               "0.05,0.0055,0,5000,298\n");
  ExpectRejected(dir, r, {"comps.csv line 1, column 'salt'", "missing from the header"});
}

TEST(Speciate, RejectsADuplicateColumn) {
  ScratchDir dir;
  const RunResult r = Speciate(dir,
                               "weak_acid,strong_acid,salt,base,dg,temperature,salt\n"
                               "0.05,0.0055,0.005,0,5000,298,0.005\n");
  ExpectRejected(dir, r, {"comps.csv line 1, column 'salt'", "twice", "columns 3 and 7"});
}

TEST(Speciate, RejectsAnInputColumnNamedLikeAnOutputColumn) {
  ScratchDir dir;
  const RunResult r = Speciate(dir,
                               "weak_acid,strong_acid,salt,base,dg,temperature,ph\n"
                               "0.05,0.0055,0.005,0,5000,298,2.4\n");
  ExpectRejected(dir, r, {"comps.csv line 1, column 'ph'", "output column"});
}

TEST(Speciate, RejectsAMalformedNumber) {
  ScratchDir dir;
  const RunResult r = Speciate(dir, kHeader + kRow2 + kRow3 + "0.05,0.0055,0.05x,0,5000,298\n");
  ExpectRejected(dir, r, {"comps.csv line 4, column 'salt'", "\"0.05x\" is not a number"});
}

TEST(Speciate, RejectsAnEmptyCell) {
  ScratchDir dir;
  const RunResult r = Speciate(dir, kHeader + kRow2 + kRow3 + "0.05,0.0055,0.005, ,5000,298\n");
  ExpectRejected(dir, r, {"comps.csv line 4, column 'base'", "empty"});
}

TEST(Speciate, RejectsARowWithTooFewCells) {
  ScratchDir dir;
  const RunResult r = Speciate(dir, kHeader + kRow2 + kRow3 + "0.05,0.0055,0.005,0,5000\n");
  ExpectRejected(
      dir, r, {"comps.csv line 4, column 'temperature'", "missing cell", "5 cells", "6 columns"});
}

TEST(Speciate, RejectsARowWithTooManyCells) {
  ScratchDir dir;
  const RunResult r = Speciate(dir, kHeader + kRow2 + kRow3 + "0.05,0.0055,0.005,0,5000,298,1\n");
  ExpectRejected(
      dir,
      r,
      {"comps.csv line 4, column 7 (after 'temperature')", "extra cell", "7 cells", "6 columns"});
}

TEST(Speciate, RejectsAnEmptyFile) {
  ScratchDir dir;
  const RunResult r = Speciate(dir, "");
  ExpectRejected(dir, r, {"comps.csv: the file is empty"});
}

TEST(Speciate, RejectsATemperatureOutsideTheWaterFitRange) {
  for (const char* t : {"350", "272.9", "333.5"}) {
    ScratchDir dir;
    const RunResult r = Speciate(
        dir, kHeader + kRow2 + kRow3 + "0.05,0.0055,0.005,0,5000," + std::string(t) + "\n");
    ExpectRejected(
        dir, r, {"comps.csv line 4, column 'temperature'", "273-333 K", "--allow-extrapolation"});
  }
}

TEST(Speciate, AcceptsTheEndsOfTheWaterFitRange) {
  ScratchDir dir;
  const RunResult r =
      Speciate(dir, kHeader + "0.05,0.0055,0.005,0,5000,273\n" + "0.05,0.0055,0.005,0,5000,333\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "ph.csv"));
}

TEST(Speciate, AcceptsATemperatureOutsideTheFitRangeWithAllowExtrapolation) {
  ScratchDir dir;
  const RunResult r =
      Speciate(dir, kHeader + "0.05,0.0055,0.005,0.06,5000,350\n", "--allow-extrapolation");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::CsvTable out = io::ReadCsvFile((dir / "ph.csv").string());
  const double ph =
      model::SolveSpeciation(
          {.weak_acid = 0.05, .strong_acid = 0.0055, .salt = 0.005, .base = 0.06}, 5000, 350)
          .ph;
  EXPECT_EQ(out.Number(out.rows[0], out.ColumnIndex("ph")), ph);
}

TEST(Speciate, RejectsANonPositiveTemperatureEvenWithAllowExtrapolation) {
  ScratchDir dir;
  const RunResult r = Speciate(
      dir, kHeader + kRow2 + kRow3 + "0.05,0.0055,0.005,0,5000,0\n", "--allow-extrapolation");
  ExpectRejected(dir, r, {"comps.csv line 4, column 'temperature'", "> 0 K"});
}

TEST(Speciate, RejectsAMissingInputFileNamingIt) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir, "speciate --in comps.csv --out ph.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "pmbc: error: --in 'comps.csv': cannot open for reading: No such file or directory\n");
  EXPECT_TRUE(dir.WorkEntries().empty());
}

TEST(Speciate, ReportsTheFirstBadRowAndLeavesAnExistingOutputUntouched) {
  ScratchDir dir;
  WriteText(dir / "ph.csv", "old results\n");
  WriteText(dir / "comps.csv",
            kHeader + kRow2 + "0.05,0.0055,0.005,abc,5000,298\n" + "0.05,-1,0.005,0,5000,298\n");
  const RunResult r = RunPmbc(dir, "speciate --in comps.csv --out ph.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "comps.csv line 3, column 'base'"));
  EXPECT_EQ(ReadText(dir / "ph.csv"), "old results\n");
  EXPECT_EQ(dir.WorkEntries(), (std::vector<std::string>{"comps.csv", "ph.csv"}));
}

TEST(Speciate, FailsWithExitCodeOneWhenTheThesisNewtonDoesNotConverge) {
  ScratchDir dir;
  // From the previous row's state at pH 12.6, the thesis Newton for this acidic stream
  // produces [H+] < 0 on every pass (its restarts never recover).
  const RunResult r =
      Speciate(dir,
               kHeader + "0.05,0.0055,0.005,0.1,5000,298\n" + "0.06,0.004,0.002,0,6000,323\n",
               "--solver thesis");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(Contains(r.err, "comps.csv line 3: the thesis speciation did not converge"));
  EXPECT_FALSE(std::filesystem::exists(dir / "ph.csv"));
  // The robust solver has no trouble with the same rows.
  const RunResult robust = RunPmbc(dir, "speciate --in comps.csv --out ph.csv");
  EXPECT_EQ(robust.exit_code, 0) << robust.err;
}

TEST(Speciate, RejectsAnUnknownSolverWithExitCodeTwo) {
  ScratchDir dir;
  const RunResult r = Speciate(dir, kHeader + kRow2, "--solver newton");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "--solver"));
  EXPECT_FALSE(std::filesystem::exists(dir / "ph.csv"));
}

TEST(Speciate, RequiresInAndOut) {
  ScratchDir dir;
  EXPECT_EQ(RunPmbc(dir, "speciate --out ph.csv").exit_code, 2);
  WriteText(dir / "comps.csv", kHeader + kRow2);
  EXPECT_EQ(RunPmbc(dir, "speciate --in comps.csv").exit_code, 2);
}

TEST(Speciate, HelpExitsZeroAndNamesTheColumns) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir, "speciate --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.out, "weak_acid, strong_acid, salt, base [mol/L]"));
  EXPECT_TRUE(Contains(r.out, "--solver"));
  EXPECT_TRUE(Contains(r.out, "--allow-extrapolation"));
}

}  // namespace
}  // namespace pmbc::app
