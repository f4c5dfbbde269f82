// `pmbc titrate` end to end: the built binary, its CSV, its summary and its errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "io/csv.hpp"
#include "model/composition.hpp"
#include "model/equilibrium.hpp"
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

// The thesis's base wastewater [mol/L], dG [cal/mol], T [K]. [SPEC 1.5]
constexpr model::Composition kBaseWastewater{
    .weak_acid = 0.05, .strong_acid = 0.0055, .salt = 0.005};
constexpr double kBaseDg = 5000.0;
constexpr double kBaseT = 298.0;

// Base [mol/L] that brings `acid` exactly to pH `ph`: the charge balance solved for eps,
//   eps = alpha + Kw/h - h + x(h),  x(h) = (Ka beta - h gamma) / (Ka + h). [W89 Eq. 3.4.1]
double ExactBaseAtPh(const model::Composition& acid, double dg, double t, double ph) {
  const double h = std::pow(10.0, -ph);
  const double ka = model::DissociationConstant(dg, t);
  const double kw = model::WaterIonProduct(t);
  return acid.strong_acid + kw / h - h + (ka * acid.weak_acid - h * acid.salt) / (ka + h);
}

// The number after `label` in `text` (up to the next space).
double NumberAfter(const std::string& text, const std::string& label) {
  const std::size_t at = text.find(label);
  if (at == std::string::npos) return NAN;
  return std::strtod(text.c_str() + at + label.size(), nullptr);
}

// Rejected flags: exit code 2, one line on stderr naming the flag, no file.
void ExpectRejected(const ScratchDir& dir, const RunResult& r, const std::string& flag) {
  EXPECT_EQ(r.exit_code, 2);
  const std::vector<std::string> lines = SplitLines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_TRUE(Contains(lines[0], "pmbc: error: " + flag + ":"));
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(dir.WorkEntries().empty());
}

TEST(Titrate, WritesTheRequestedPointsWithMonotonePhAndPositiveGain) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir, "titrate --points 51 --base-max 0.08 --out t.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::CsvTable t = io::ReadCsvFile((dir / "t.csv").string());
  EXPECT_EQ(t.header, (std::vector<std::string>{"base_mol_per_l", "ph", "gain"}));
  ASSERT_EQ(t.rows.size(), 51u);
  EXPECT_EQ(t.Number(t.rows.front(), 0), 0.0);
  EXPECT_EQ(t.Number(t.rows.back(), 0), 0.08);
  for (std::size_t i = 1; i < t.rows.size(); ++i) {
    EXPECT_GT(t.Number(t.rows[i], 0), t.Number(t.rows[i - 1], 0)) << "row " << i;
    EXPECT_GT(t.Number(t.rows[i], 1), t.Number(t.rows[i - 1], 1)) << "row " << i;
    EXPECT_GT(t.Number(t.rows[i], 2), 0.0) << "row " << i;
  }
}

TEST(Titrate, DefaultsAreTheThesisBaseWastewaterFrom0To0Point1MolPerLIn201Points) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir, "titrate");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::CsvTable t = io::ParseCsv(r.out, "stdout");
  ASSERT_EQ(t.rows.size(), 201u);
  EXPECT_EQ(t.Number(t.rows.front(), 0), 0.0);
  EXPECT_EQ(t.Number(t.rows.back(), 0), 0.1);
  EXPECT_EQ(t.Number(t.rows.front(), 1),
            model::SolveSpeciation(kBaseWastewater, kBaseDg, kBaseT).ph);
  model::Composition at_end = kBaseWastewater;
  at_end.base = 0.1;
  constexpr double kPhAbsTol = 1e-12;  // warm-started vs cold-started robust solve
  EXPECT_NEAR(
      t.Number(t.rows.back(), 1), model::SolveSpeciation(at_end, kBaseDg, kBaseT).ph, kPhAbsTol);
}

TEST(Titrate, CompositionFlagsChangeTheCurve) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir,
                              "titrate --weak-acid 0.03 --strong-acid 0.01 --salt 0.00005 "
                              "--dg 7000 --temperature 283 --base-min 0.01 --base-max 0.05 "
                              "--points 5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::CsvTable t = io::ParseCsv(r.out, "stdout");
  ASSERT_EQ(t.rows.size(), 5u);
  const model::Composition acid{.weak_acid = 0.03, .strong_acid = 0.01, .salt = 0.00005};
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    model::Composition c = acid;
    c.base = 0.01 + 0.01 * static_cast<double>(i);
    constexpr double kBaseAbsTol = 1e-15;  // 0.01 + 0.04 i / 4 vs 0.01 + 0.01 i
    EXPECT_NEAR(t.Number(t.rows[i], 0), c.base, kBaseAbsTol);
    constexpr double kPhAbsTol = 1e-9;
    EXPECT_NEAR(t.Number(t.rows[i], 1), model::SolveSpeciation(c, 7000, 283).ph, kPhAbsTol)
        << "row " << i;
  }
}

TEST(Titrate, GainIsTheSlopeOfThePhColumn) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir, "titrate --points 2001");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::CsvTable t = io::ParseCsv(r.out, "stdout");
  // Central differences on the smooth parts of the curve, before and after equivalence
  // (base 0.01, 0.03 and 0.08 mol/L).
  for (const std::size_t i : {200u, 600u, 1600u}) {
    const double slope = (t.Number(t.rows[i + 1], 1) - t.Number(t.rows[i - 1], 1)) /
                         (t.Number(t.rows[i + 1], 0) - t.Number(t.rows[i - 1], 0));
    const double gain = t.Number(t.rows[i], 2);
    constexpr double kGainRelTol = 1e-3;  // central difference error at a 5e-5 mol/L step
    EXPECT_NEAR(gain, slope, kGainRelTol * std::abs(slope)) << "row " << i;
  }
}

TEST(Titrate, WritesOnlyCsvToStdoutAndOneSummaryLineToStderr) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir, "titrate --points 11");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = SplitLines(r.out);
  ASSERT_EQ(lines.size(), 12u);
  EXPECT_EQ(lines[0], "base_mol_per_l,ph,gain");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const io::CsvTable row = io::ParseCsv("a,b,c\n" + lines[i], "line");
    for (std::size_t c = 0; c < 3; ++c) {
      EXPECT_NO_THROW((void)row.Number(row.rows[0], c)) << lines[i];
    }
  }
  const std::vector<std::string> err = SplitLines(r.err);
  ASSERT_EQ(err.size(), 1u) << r.err;
  EXPECT_TRUE(Contains(err[0], "at zero base"));
  EXPECT_TRUE(dir.WorkEntries().empty());
}

TEST(Titrate, PrintsAHumanSummaryToStdoutWhenWritingAFile) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir, "titrate --out titration.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(SplitLines(ReadText(dir / "titration.csv")).size(), 202u);
  EXPECT_TRUE(Contains(r.out, "201 points"));
  EXPECT_TRUE(Contains(r.out, "titration.csv"));

  const double ph0 = model::SolveSpeciation(kBaseWastewater, kBaseDg, kBaseT).ph;
  constexpr double kPrintedPhAbsTol = 1e-4;  // printed to 5 significant digits
  EXPECT_NEAR(NumberAfter(r.out, "pH at zero base:"), ph0, kPrintedPhAbsTol) << r.out;

  // The base at pH 7: the linear interpolation between the two CSV points around pH 7,
  // printed to 6 significant digits.
  const io::CsvTable t = io::ReadCsvFile((dir / "titration.csv").string());
  double interpolated = NAN;
  for (std::size_t i = 0; i + 1 < t.rows.size(); ++i) {
    const double b0 = t.Number(t.rows[i], 0), p0 = t.Number(t.rows[i], 1);
    const double b1 = t.Number(t.rows[i + 1], 0), p1 = t.Number(t.rows[i + 1], 1);
    if (p0 <= 7.0 && 7.0 < p1) interpolated = b0 + (7.0 - p0) * (b1 - b0) / (p1 - p0);
  }
  const double printed = NumberAfter(r.out, "base at pH 7:");
  constexpr double kPrintedRelTol = 1e-5;  // 6 significant digits
  EXPECT_NEAR(printed, interpolated, kPrintedRelTol * interpolated) << r.out;
  // Linear interpolation across the jump at equivalence is off by up to one grid step
  // (0.0005 mol/L) from the exact base of the charge balance.
  const double exact = ExactBaseAtPh(kBaseWastewater, kBaseDg, kBaseT, 7.0);
  constexpr double kGridStep = 0.1 / 200.0;  // [mol/L]
  EXPECT_NEAR(printed, exact, kGridStep) << r.out;
}

TEST(Titrate, SaysWhenPh7IsNotReached) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir, "titrate --base-max 0.01 --out t.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "base at pH 7:       not reached")) << r.out;
}

TEST(Titrate, RejectsANegativeConcentrationFlag) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir, "titrate --salt -0.1 --out t.csv");
  ExpectRejected(dir, r, "--salt");
  EXPECT_EQ(r.err,
            "pmbc: error: --salt: \"-0.1\" is negative; concentrations must be >= 0 mol/L\n");
}

TEST(Titrate, RejectsAMalformedOrNanFlag) {
  for (const char* args : {"--weak-acid 0.05x", "--weak-acid nan", "--weak-acid ''"}) {
    ScratchDir dir;
    ExpectRejected(dir, RunPmbc(dir, std::string("titrate --out t.csv ") + args), "--weak-acid");
  }
}

TEST(Titrate, RejectsABaseRangeThatIsEmpty) {
  ScratchDir dir;
  ExpectRejected(
      dir, RunPmbc(dir, "titrate --base-min 0.1 --base-max 0.1 --out t.csv"), "--base-max");
}

TEST(Titrate, RejectsTooFewOrNonIntegerPoints) {
  for (const char* points : {"1", "0", "-5", "2.5", "x", "1000001"}) {
    ScratchDir dir;
    ExpectRejected(
        dir, RunPmbc(dir, std::string("titrate --out t.csv --points ") + points), "--points");
  }
}

TEST(Titrate, RejectsATemperatureOutsideTheWaterFitRangeUnlessAllowed) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir, "titrate --temperature 350 --out t.csv");
  ExpectRejected(dir, r, "--temperature");
  EXPECT_TRUE(Contains(r.err, "--allow-extrapolation"));
  const RunResult allowed =
      RunPmbc(dir, "titrate --temperature 350 --allow-extrapolation --out t.csv");
  EXPECT_EQ(allowed.exit_code, 0) << allowed.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "t.csv"));
}

TEST(Titrate, RejectsAnOutputFolderThatDoesNotExist) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir, "titrate --out no/such/folder/t.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(
      Contains(r.err, "--out 'no/such/folder/t.csv': the folder 'no/such/folder' does not exist"));
  EXPECT_EQ(r.out, "");
}

TEST(Titrate, HelpExitsZeroAndShowsTheDefaults) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir, "titrate --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(Contains(r.out, "--weak-acid NUMBER=0.05"));
  EXPECT_TRUE(Contains(r.out, "Weak acid HW, beta [mol/L]"));
  EXPECT_TRUE(Contains(r.out, "--points INTEGER=201"));
}

}  // namespace
}  // namespace pmbc::app
