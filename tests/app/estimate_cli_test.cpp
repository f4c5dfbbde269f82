// `pmbc estimate` through the binary: on a run CSV it recovers the controller's own fit at
// each instant (thesis and Ceres estimators), a point log gives the estimate, a fitted curve
// and standard errors, readings on one plateau give 'not identifiable', and every bad input
// exits 2 naming its line, with no file written.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "test_util/test_util.hpp"

namespace pmbc::app {
using namespace pmbc::test;  // the scratch folder and RunPmbc
namespace {

// A titration of one weak acid (0.05 mol/L, dG 5000 cal/mol) without dilution, as a point
// log: pmbc titrate's output relabelled.
std::string PointLog(const ScratchDir& dir,
                     const std::string& base_min,
                     const std::string& base_max,
                     int points) {
  const RunResult r = RunPmbc(dir,
                              "titrate --weak-acid 0.05 --strong-acid 0 --salt 0 --base-min " +
                                  base_min + " --base-max " + base_max + " --points " +
                                  std::to_string(points) + " --out t.csv");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const CsvText t = ReadCsvText(dir / "t.csv");
  std::string log = "point,ph,base_mol_per_l,temperature_k,time_s\n";
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    log += "out," + t.rows[i][1] + "," + t.rows[i][0] + ",298," + std::to_string(i) + "\n";
  }
  return log;
}

struct RunCase {
  std::string run_flags;       // flags of pmbc run
  std::string estimate_flags;  // the same estimator for pmbc estimate
  std::string name;
};

void PrintTo(const RunCase& c, std::ostream* os) { *os << c.name; }

class RecoversTheControllersFit : public ::testing::TestWithParam<RunCase> {};

TEST_P(RecoversTheControllersFit, AtEveryInstantWhereItRan) {
  const RunCase& c = GetParam();
  ScratchDir dir;
  const RunResult run = RunPmbc(dir, "run --duration 120 --out run.csv " + c.run_flags);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const RunResult r = RunPmbc(
      dir, "estimate --in run.csv --out est.csv --by-time --adapted-only " + c.estimate_flags);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "pmbc run CSV"));
  const CsvText t = ReadCsvText(dir / "est.csv");
  ASSERT_GT(t.rows.size(), 50u);
  int compared = 0;
  for (const auto& row : t.rows) {
    if (row[t.Col("fit_status")] != "converged") continue;
    ++compared;
    // The same data, start and options: the same doubles, printed the same.
    EXPECT_EQ(row[t.Col("af_mol_per_l")], row[t.Col("af_controller")]) << row[0];
    EXPECT_EQ(row[t.Col("dgf_cal_per_mol")], row[t.Col("dgf_controller")]) << row[0];
    EXPECT_EQ(row[t.Col("result")], "estimate") << row[0];
  }
  EXPECT_EQ(compared, static_cast<int>(t.rows.size()));
}

INSTANTIATE_TEST_SUITE_P(
    Estimators,
    RecoversTheControllersFit,
    ::testing::Values(RunCase{"", "--estimator thesis", "Thesis"},
                      RunCase{"--estimator ceres", "--residual inverted", "CeresInverted"},
                      RunCase{
                          "--estimator ceres --residual ph --split computed --weights 0.1,0.4,0.5",
                          "--residual ph --weights 0.1,0.4,0.5",
                          "CeresPhComputedSplit"}),
    [](const auto& info) { return info.param.name; });

TEST(EstimateCli, AWindowOfOnePassIsThatPassesFit) {
  ScratchDir dir;
  ASSERT_EQ(RunPmbc(dir, "run --duration 60 --out run.csv --estimator ceres").exit_code, 0);
  const CsvText run = ReadCsvText(dir / "run.csv");
  std::string time;
  std::string af;
  for (const auto& row : run.rows) {
    if (row[run.Col("adapted")] == "1" && std::stod(row[run.Col("time_s")]) > 30.0) {
      time = row[run.Col("time_s")];
      af = row[run.Col("af_fict")];
      break;
    }
  }
  ASSERT_FALSE(time.empty());
  const RunResult r = RunPmbc(
      dir,
      "estimate --in run.csv --out est.csv --residual inverted --from " + time + " --to " + time);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvText t = ReadCsvText(dir / "est.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][t.Col("readings")], "3");
  EXPECT_EQ(t.rows[0][t.Col("af_mol_per_l")], af);
}

TEST(EstimateCli, PointLogGivesTheAcidWithStandardErrorsAndTheCurve) {
  constexpr double kRelTol = 1e-7;  // exact readings of a single weak acid
  ScratchDir dir;
  WriteText(dir / "log.csv", PointLog(dir, "0", "0.06", 13));
  const RunResult r = RunPmbc(
      dir,
      "estimate --in log.csv --out est.csv --curve curve.csv --dilution none --curve-points 11");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "13 readings in 1 fit"));
  const CsvText t = ReadCsvText(dir / "est.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  const auto& row = t.rows[0];
  EXPECT_EQ(row[t.Col("result")], "estimate");
  EXPECT_NEAR(std::stod(row[t.Col("af_mol_per_l")]), 0.05, kRelTol * 0.05);
  EXPECT_NEAR(std::stod(row[t.Col("dgf_cal_per_mol")]), 5000.0, kRelTol * 5000.0);
  EXPECT_GT(std::stod(row[t.Col("dgf_se")]), 0.0);
  EXPECT_LT(std::stod(row[t.Col("dgf_profile_lo")]), 5000.0);
  EXPECT_GT(std::stod(row[t.Col("dgf_profile_hi")]), 5000.0);
  EXPECT_EQ(row[t.Col("from_s")], "0");
  EXPECT_EQ(row[t.Col("to_s")], "12");
  const CsvText curve = ReadCsvText(dir / "curve.csv");
  ASSERT_EQ(curve.rows.size(), 11u);
  EXPECT_EQ(curve.header[4], "ph");
  EXPECT_NEAR(std::stod(curve.rows[0][4]), 2.49838, 1e-4);  // the acid alone
  // --from/--to picks rows by time_s; --by-time fits each instant (one reading: not
  // identifiable).
  const RunResult w =
      RunPmbc(dir, "estimate --in log.csv --out w.csv --dilution none --from 2 --to 9");
  ASSERT_EQ(w.exit_code, 0) << w.err;
  EXPECT_EQ(ReadCsvText(dir / "w.csv").rows[0][2], "8");
  const RunResult b = RunPmbc(dir, "estimate --in log.csv --out b.csv --dilution none --by-time");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(ReadCsvText(dir / "b.csv").rows.size(), 13u);
  EXPECT_TRUE(Contains(b.out, "0 estimates, 13 not identifiable"));
}

TEST(EstimateCli, ReadingsOnOnePlateauAreNotIdentifiableNotANumber) {
  ScratchDir dir;
  for (const auto& [lo, hi] : {std::pair{"0", "0.004"}, std::pair{"0.06", "0.08"}}) {
    WriteText(dir / "log.csv", PointLog(dir, lo, hi, 6));
    const RunResult r = RunPmbc(dir, "estimate --in log.csv --out est.csv --dilution none");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(Contains(r.out, "not identifiable")) << lo;
    const CsvText t = ReadCsvText(dir / "est.csv");
    ASSERT_EQ(t.rows.size(), 1u);
    EXPECT_EQ(t.rows[0][t.Col("result")], "not_identifiable");
    EXPECT_EQ(t.rows[0][t.Col("af_mol_per_l")], "");
    EXPECT_EQ(t.rows[0][t.Col("dgf_cal_per_mol")], "");
    EXPECT_TRUE(Contains(t.rows[0][t.Col("reason")], "reaches the box"));
  }
}

TEST(EstimateCli, SameInputGivesTheSameBytes) {
  ScratchDir dir;
  WriteText(dir / "log.csv", PointLog(dir, "0", "0.05", 9));
  ASSERT_EQ(RunPmbc(dir, "estimate --in log.csv --out a.csv --curve ca.csv").exit_code, 0);
  ASSERT_EQ(RunPmbc(dir, "estimate --in log.csv --out b.csv --curve cb.csv").exit_code, 0);
  EXPECT_EQ(ReadText(dir / "a.csv"), ReadText(dir / "b.csv"));
  EXPECT_EQ(ReadText(dir / "ca.csv"), ReadText(dir / "cb.csv"));
}

struct BadInput {
  std::string name;
  std::string log;    // the point log (empty: use a run CSV)
  std::string flags;  // extra flags
  std::string message;
};

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

class EstimateBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(EstimateBadInput, ExitsTwoNamingTheRowAndWritesNothing) {
  const BadInput& c = GetParam();
  ScratchDir dir;
  WriteText(dir / "log.csv", c.log);
  const RunResult r = RunPmbc(dir, "estimate --in log.csv --out est.csv " + c.flags);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(Contains(r.err, c.message));
  EXPECT_FALSE(std::filesystem::exists(dir / "est.csv"));
}

const std::string kHeader = "point,ph,base_mol_per_l,temperature_k,time_s\n";
const std::string kGood = "in,2.5,0,298,0\nmid,3.9,0.025,298,0\nout,7.1,0.0357,298,0\n";

INSTANTIATE_TEST_SUITE_P(
    Inputs,
    EstimateBadInput,
    ::testing::Values(
        BadInput{"NaN",
                 kHeader + kGood + "out,nan,0.03,298,1\n",
                 "",
                 "log.csv line 5, column 'ph': \"nan\" is not a finite number"},
        BadInput{"PhAbove14",
                 kHeader + kGood + "out,14.5,0.03,298,1\n",
                 "",
                 "log.csv line 5, column 'ph': pH 14.5 is outside 0-14"},
        BadInput{"NegativePh",
                 kHeader + "in,-0.2,0,298,0\n" + kGood,
                 "",
                 "log.csv line 2, column 'ph': pH -0.2 is outside 0-14"},
        BadInput{"NegativeBase",
                 kHeader + kGood + "mid,4,-0.01,298,1\n",
                 "",
                 "log.csv line 5, column 'base_mol_per_l': \"-0.01\" is negative"},
        BadInput{"UnknownPoint",
                 kHeader + "inlet,2.5,0,298,0\n",
                 "",
                 "log.csv line 2, column 'point': \"inlet\" is not a point; choose in, mid or out"},
        BadInput{"Malformed",
                 kHeader + "in,2.5x,0,298,0\n",
                 "",
                 "log.csv line 2, column 'ph': \"2.5x\" is not a number"},
        BadInput{"TemperatureOutsideFit",
                 kHeader + "in,2.5,0,350,0\n",
                 "",
                 "350 K is outside 273-333 K"},
        BadInput{"TemperatureZero", kHeader + "in,2.5,0,0,0\n", "", "is not a temperature"},
        BadInput{"BaseAboveTitrant",
                 kHeader + "out,12,0.2,298,0\n",
                 "",
                 "is not below the titrant's 0.1 mol/L"},
        BadInput{"BadDilution",
                 "point,ph,base_mol_per_l,temperature_k,dilution\nin,2.5,0,298,1.5\n",
                 "",
                 "column 'dilution': 1.5 is outside (0, 1]"},
        BadInput{"MissingColumn",
                 "point,ph,temperature_k\nin,2.5,298\n",
                 "",
                 "column 'base_mol_per_l': missing from the header"},
        BadInput{"WindowWithoutTime",
                 "point,ph,base_mol_per_l,temperature_k\nin,2.5,0,298\n",
                 "--from 1",
                 "--from, --to and --by-time need a time_s column"},
        BadInput{"EmptyWindow", kHeader + kGood, "--from 5 --to 6", "no readings to fit"},
        BadInput{"ToBeforeFrom", kHeader + kGood, "--from 5 --to 1", "--to: 1 s is before --from"},
        BadInput{"ThesisOnAPointLog",
                 kHeader + kGood,
                 "--estimator thesis",
                 "AdaptPar needs the controller's flows and split"},
        BadInput{"ResidualWithThesis",
                 kHeader + kGood,
                 "--estimator thesis --residual ph",
                 "--residual, --covariance and --start apply to --estimator ceres"},
        BadInput{
            "AdaptedOnlyOnAPointLog", kHeader + kGood, "--adapted-only", "is not a pmbc run CSV"},
        BadInput{"BadWeights",
                 kHeader + kGood,
                 "--weights 1,2",
                 "--weights: \"1,2\" is not three weights"},
        BadInput{"BadSd", kHeader + kGood, "--ph-sd 0", "--ph-sd: 0 must be > 0 pH"},
        BadInput{"BadResidual", kHeader + kGood, "--residual log", "--residual"},
        BadInput{"EmptyFile", "", "", "the file is empty"}),
    [](const auto& info) { return info.param.name; });

TEST(EstimateCli, SkipBadRowsReportsEachAndFitsTheRest) {
  ScratchDir dir;
  WriteText(dir / "log.csv", kHeader + kGood + "out,nan,0.03,298,1\nmid,4,-1,298,1\n");
  const RunResult r = RunPmbc(dir, "estimate --in log.csv --out est.csv --skip-bad-rows");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.err, "skipped: log.csv line 5, column 'ph'"));
  EXPECT_TRUE(Contains(r.err, "skipped: log.csv line 6, column 'base_mol_per_l'"));
  EXPECT_TRUE(Contains(r.out, "3 readings in 1 fit; ceres ph"));
  EXPECT_TRUE(Contains(r.out, "2 bad rows skipped"));
}

TEST(EstimateCli, BadRunCsvRowsNameTheirLine) {
  ScratchDir dir;
  ASSERT_EQ(RunPmbc(dir, "run --duration 10 --out run.csv").exit_code, 0);
  std::vector<std::string> lines = SplitLines(ReadText(dir / "run.csv"));
  // Line 5: ph_mid_filt becomes 15; line 7: e_out_est negative (columns found by name).
  const std::vector<std::string> header = Cells(lines[0]);
  const auto col = [&header](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  std::vector<std::string> c5 = Cells(lines[4]);
  c5.at(col("ph_mid_filt")) = "15";
  std::vector<std::string> c7 = Cells(lines[6]);
  c7.at(col("e_out_est")) = "-0.5";
  const auto join = [](const std::vector<std::string>& c) {
    std::string s;
    for (std::size_t i = 0; i < c.size(); ++i) s += (i ? "," : "") + c[i];
    return s;
  };
  lines[4] = join(c5);
  lines[6] = join(c7);
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  WriteText(dir / "run.csv", text);
  RunResult r = RunPmbc(dir, "estimate --in run.csv --out est.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "run.csv line 5, column 'ph_mid_filt': pH 15 is outside 0-14"));
  EXPECT_FALSE(std::filesystem::exists(dir / "est.csv"));
  r = RunPmbc(dir, "estimate --in run.csv --out est.csv --skip-bad-rows");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.err, "run.csv line 7, column 'e_out_est': \"-0.5\" is negative"));
  // The thesis estimator needs one pass per fit.
  r = RunPmbc(dir, "estimate --in run.csv --out est2.csv --skip-bad-rows --estimator thesis");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "--estimator thesis fits the three readings of one pass"));
}

}  // namespace
}  // namespace pmbc::app
