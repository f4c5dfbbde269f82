// The conventions every command follows (docs/cli.md, "Help and flag conventions"): the one
// input file as the argument or --in (the same output either way; both or neither is a
// usage error), weight sets as A,B,C per value with the old a/b/c,a/b/c form still
// accepted, progress on standard error only (the outputs byte-identical with and without
// it, nothing in a log by default), and pmbc estimate on a PI run's CSV.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "test_util/test_util.hpp"

namespace pmbc::app {
using namespace pmbc::test;  // the scratch folder and RunPmbc
namespace {

// Runs `args` and expects exit code 0.
RunResult Ok(const ScratchDir& dir, const std::string& args) {
  const RunResult r = RunPmbc(dir, args);
  EXPECT_EQ(r.exit_code, 0) << "pmbc " << args << "\n" << r.err;
  return r;
}

TEST(InputFile, ArgumentAndInGiveTheSameOutput) {
  ScratchDir dir;
  Ok(dir, "run --duration 60 --out run.csv --record-inputs inputs.csv");
  // estimate, replay and speciate, each given its input both ways.
  Ok(dir, "estimate run.csv --out e1.csv");
  Ok(dir, "estimate --in run.csv --out e2.csv");
  EXPECT_EQ(ReadText(dir / "e1.csv"), ReadText(dir / "e2.csv"));
  EXPECT_FALSE(ReadText(dir / "e1.csv").empty());
  Ok(dir, "replay inputs.csv --out s1.csv");
  Ok(dir, "replay --in inputs.csv --out s2.csv");
  EXPECT_EQ(ReadText(dir / "s1.csv"), ReadText(dir / "s2.csv"));
  WriteText(dir / "comps.csv",
            "weak_acid,strong_acid,salt,base,dg,temperature\n0.05,0.0055,0.005,0.02,7000,298\n");
  Ok(dir, "speciate comps.csv --out p1.csv");
  Ok(dir, "speciate --in comps.csv --out p2.csv");
  EXPECT_EQ(ReadText(dir / "p1.csv"), ReadText(dir / "p2.csv"));
  // batch (the study) and report (the db).
  const std::string study = std::string(PMBC_SOURCE_DIR) + "/studies/table-6-5.toml";
  const RunResult l1 = Ok(dir, "batch " + study + " --list");
  const RunResult l2 = Ok(dir, "batch --in " + study + " --list");
  EXPECT_EQ(l1.out, l2.out);
  EXPECT_TRUE(Contains(l1.out, "case_id"));
}

TEST(InputFile, BothFormsOrNeitherIsAUsageError) {
  ScratchDir dir;
  Ok(dir, "run --duration 60 --out run.csv");
  const RunResult both = RunPmbc(dir, "estimate run.csv --in run.csv --out e.csv");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_TRUE(Contains(both.err,
                       "pmbc: error: input is given twice, as the argument 'run.csv' and with "
                       "--in 'run.csv'; give it once"));
  const RunResult none = RunPmbc(dir, "estimate --out e.csv");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(Contains(none.err,
                       "pmbc: error: input is required (as the argument input or "
                       "with --in input)"));
  EXPECT_FALSE(std::filesystem::exists(dir / "e.csv"));
  // A bad input given with --in is named so.
  const RunResult missing = RunPmbc(dir, "replay --in nothing.csv --out s.csv");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(Contains(missing.err, "--in")) << missing.err;
}

TEST(WeightSets, OldAndNewFormsGiveTheSameOutput) {
  ScratchDir dir;
  const std::string common =
      "estimator-study --mode monte-carlo --replicates 20 --forms ph --out mc.csv "
      "--weight-sets ";
  const RunResult old_form = Ok(dir, common + "0.25/0.25/0.5,0.1/0.4/0.5");
  const std::string old_csv = ReadText(dir / "mc.csv");
  const RunResult repeated = Ok(dir, common + "0.25,0.25,0.5 --weight-sets 0.1,0.4,0.5");
  EXPECT_EQ(ReadText(dir / "mc.csv"), old_csv);
  EXPECT_EQ(repeated.out, old_form.out);
  const RunResult spaced = Ok(dir, common + "0.25,0.25,0.5 0.1,0.4,0.5");
  EXPECT_EQ(ReadText(dir / "mc.csv"), old_csv);
  EXPECT_EQ(spaced.out, old_form.out);
  EXPECT_TRUE(Contains(old_csv, "0.1")) << old_csv;
  // A bad set is named in either form.
  const RunResult bad = RunPmbc(dir, common + "0.25,0.25");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(Contains(bad.err, "pmbc: error: --weight-sets: \"0.25,0.25\" is not three weights"))
      << bad.err;
}

TEST(Progress, OnStandardErrorOnlyAndNothingInALogByDefault) {
  ScratchDir dir;
  Ok(dir, "run --duration 100 --out run.csv");
  // Standard error is a file here, not a terminal: auto shows nothing.
  const RunResult quiet = Ok(dir, "estimate run.csv --by-time --out e1.csv");
  EXPECT_EQ(quiet.err, "");
  const RunResult lines = Ok(dir, "estimate run.csv --by-time --out e2.csv --progress lines");
  EXPECT_EQ(ReadText(dir / "e1.csv"), ReadText(dir / "e2.csv"));
  EXPECT_TRUE(Contains(lines.err, "pmbc estimate: 499/499 fits")) << lines.err;
  EXPECT_EQ(SplitLines(lines.err).size(), 10u) << lines.err;  // one per tenth
  const RunResult bar = Ok(dir, "estimate run.csv --by-time --out e3.csv --progress bar");
  EXPECT_EQ(ReadText(dir / "e1.csv"), ReadText(dir / "e3.csv"));
  EXPECT_TRUE(Contains(bar.err, "\rpmbc estimate: [##############################] 499/499 fits"))
      << bar.err;

  const std::string mc = "estimator-study --replicates 30 --forms ph --out mc1.csv";
  const RunResult mc_quiet = Ok(dir, mc);
  EXPECT_EQ(mc_quiet.err, "");
  const std::string csv = ReadText(dir / "mc1.csv");
  const RunResult mc_lines = Ok(dir, mc + " --progress lines");
  EXPECT_EQ(ReadText(dir / "mc1.csv"), csv);
  EXPECT_TRUE(Contains(mc_lines.err, "pmbc estimator-study: 30/30 replicates")) << mc_lines.err;
  const RunResult bad = RunPmbc(dir, mc + " --progress loud");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(Contains(bad.err, "pmbc: error: --progress 'loud': choose auto, bar, lines or none"));
}

TEST(EstimateCli, FitsAPiRunsReadings) {
  ScratchDir dir;
  Ok(dir, "run --controller pi --duration 100 --out pi.csv");
  // The PI baseline has no fictitious-acid model: its af_fict and dg_fict are nan.
  EXPECT_TRUE(Contains(ReadText(dir / "pi.csv"), ",nan,"));
  const RunResult one = Ok(dir, "estimate pi.csv --out e.csv");
  EXPECT_TRUE(Contains(one.out, "(pmbc run CSV)")) << one.out;
  const CsvText e = ReadCsvText(dir / "e.csv");
  ASSERT_EQ(e.rows.size(), 1u);
  const auto col = [&e](const std::string& name) {
    return static_cast<std::size_t>(std::find(e.header.begin(), e.header.end(), name) -
                                    e.header.begin());
  };
  ASSERT_LT(col("af_mol_per_l"), e.header.size());
  EXPECT_NE(e.rows[0][col("result")], "");
  // A fit per pass, from the readings alone; the controller's model columns stay empty.
  const RunResult by_time = Ok(dir, "estimate pi.csv --by-time --out t.csv --estimator thesis");
  const CsvText t = ReadCsvText(dir / "t.csv");
  EXPECT_EQ(t.rows.size(), 499u);
  int estimates = 0;
  for (const auto& row : t.rows) {
    estimates += row[col("result")] == "estimate";
    EXPECT_EQ(row[col("af_controller")], "");
  }
  EXPECT_GT(estimates, 400) << by_time.out;
  // The PI run has no adapted pass.
  const RunResult adapted = RunPmbc(dir, "estimate pi.csv --adapted-only --out a.csv");
  EXPECT_EQ(adapted.exit_code, 2);
  EXPECT_TRUE(Contains(adapted.err, "no readings to fit")) << adapted.err;
}

}  // namespace
}  // namespace pmbc::app
