// pmbc batch end to end: the shipped Table 6.5 study gives the same results table with
// --jobs 1 and --jobs 2; a batch killed with SIGKILL resumes, runs only the missing cases
// and ends with the rows of an uninterrupted run; failed cases are stored and the batch
// goes on; a db of another study is refused; the golden comparison passes on the test
// suite's golden set and catches a deliberately moved number (exit 3 and the listing).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>

#include "batch_test_util.hpp"
#include "scenario/measures.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::app {
namespace {

using batch_test::CountRows;
using batch_test::Dump;
using batch_test::ExpectWholeRows;
using batch_test::kLargeCases;
using batch_test::kLargeStudy;
using batch_test::QueryInt;
using test::Contains;
using test::ReadText;
using test::RunPmbc;
using test::ScratchDir;
using test::WriteText;

const std::string kSource = PMBC_SOURCE_DIR;

TEST(Batch, Table65GivesTheSameResultsTableWithOneAndTwoJobs) {
  ScratchDir dir;
  const std::string study = kSource + "/studies/table-6-5.toml";
  const auto one = RunPmbc(dir, "batch '" + study + "' --db j1.sqlite --jobs 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto two = RunPmbc(dir, "batch '" + study + "' --db j2.sqlite --jobs 2 --progress none");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_TRUE(Contains(
      one.out, "study table-6-5: 20 cases (5 settings x seeds 137, 747, 274, 3117, qbasic)"));
  EXPECT_TRUE(Contains(two.out, "j2.sqlite holds 20 of 20 cases: 20 ok, 0 failed"));
  const std::string d1 = Dump(dir / "j1.sqlite");
  // 10 columns before the measures, the measures, settings, summary and revision, and a
  // separator per row
  EXPECT_EQ(std::count(d1.begin(), d1.end(), '\n'),
            static_cast<std::ptrdiff_t>(20 * (10 + scenario::Measures().size() + 3 + 1)));
  EXPECT_EQ(d1, Dump(dir / "j2.sqlite"));
  EXPECT_EQ(QueryInt(dir / "j2.sqlite", "SELECT count(DISTINCT worker) FROM timings"), 2);
  // Progress goes to standard error only: lines, as stderr is not a terminal here.
  EXPECT_TRUE(Contains(one.err, "pmbc batch: 20/20 cases"));
  EXPECT_FALSE(Contains(one.out, "left"));
  EXPECT_EQ(two.err, "");
  // Rerunning runs nothing.
  const auto again = RunPmbc(dir, "batch '" + study + "' --db j1.sqlite");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(Contains(again.out, "20 already in j1.sqlite, 0 to run"));
  EXPECT_EQ(d1, Dump(dir / "j1.sqlite"));
}

TEST(Batch, ResumesAfterKill9WithOnlyTheMissingCasesAndTheSameRows) {
  ScratchDir dir;
  WriteText(dir / "large.toml", kLargeStudy);
  const pid_t pid = batch_test::Spawn(
      dir, PMBC_EXE, {"batch", "large.toml", "--db", "killed.sqlite", "--jobs", "1"});
  ASSERT_GT(pid, 0);
  int seen = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    seen = CountRows(dir / "killed.sqlite");
    if (seen >= 10) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the batch ended before it was killed";
  const int stored = CountRows(dir / "killed.sqlite");
  ASSERT_GE(stored, 10);
  ASSERT_LT(stored, kLargeCases) << "the batch finished before it was killed; nothing to resume";
  ExpectWholeRows(dir / "killed.sqlite", stored);

  const auto resumed = RunPmbc(dir, "batch large.toml --db killed.sqlite --jobs 2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_TRUE(Contains(resumed.out,
                       std::to_string(stored) + " already in killed.sqlite, " +
                           std::to_string(kLargeCases - stored) + " to run with 2 jobs"));
  EXPECT_TRUE(Contains(resumed.out, "holds 300 of 300 cases: 300 ok, 0 failed"));
  EXPECT_EQ(QueryInt(dir / "killed.sqlite", "SELECT count(*) FROM timings WHERE jobs = 1"), stored);
  EXPECT_EQ(QueryInt(dir / "killed.sqlite", "SELECT count(*) FROM timings WHERE jobs = 2"),
            kLargeCases - stored);

  const auto whole = RunPmbc(dir, "batch large.toml --db whole.sqlite --jobs 2 --progress none");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_EQ(Dump(dir / "killed.sqlite"), Dump(dir / "whole.sqlite"));
}

TEST(Batch, StoresFailedCasesWithTheirErrorAndGoesOn) {
  ScratchDir dir;
  // dG = 100000 cal/mol (Ka ~ 1e-74) sends the thesis Newton to its cap: those cases fail.
  WriteText(dir / "fail.toml", R"(
[study]
name = "fail"
base = "regulatory"
seeds = [747, 137]
[set]
run.duration_s = 300.0
influent.profile = "constant"
[[axis]]
key = "influent.dg_cal_per_mol"
name = "dg"
values = [[5000.0], [100000.0]]
)");
  auto r = RunPmbc(dir, "batch fail.toml --db f.sqlite --jobs 2");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(Contains(r.out, "f.sqlite holds 4 of 4 cases: 2 ok, 2 failed"));
  EXPECT_TRUE(Contains(r.err,
                       "(dg=100000 seed=747) failed: engine thesis: ThesisSpeciation failed "
                       "at t = 28.6"));
  EXPECT_TRUE(Contains(r.err, "NEWTON_MAX_PASSES"));
  EXPECT_EQ(QueryInt(dir / "f.sqlite",
                     "SELECT count(*) FROM results WHERE status = 'failed' AND error IS NOT NULL "
                     "AND json_extract(coordinates, '$.dg') = '100000'"),
            2);
  r = RunPmbc(dir, "batch fail.toml --db f.sqlite");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Contains(r.out, "4 already in f.sqlite, 0 to run"));
  r = RunPmbc(dir, "batch fail.toml --db f.sqlite --retry-failed --progress none");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Contains(r.out, "2 already in f.sqlite (2 failed cases dropped to retry), 2 to run"));
}

TEST(Batch, RefusesToResumeIntoTheDbOfAnotherStudy) {
  ScratchDir dir;
  const std::string small = kSource + "/tests/data/study-small.toml";
  ASSERT_EQ(RunPmbc(dir, "batch '" + small + "' --db s.sqlite --progress none").exit_code, 0);
  std::string changed = ReadText(small) + "\n[set]\nvalve.kc = 21.0\n";
  WriteText(dir / "changed.toml", changed);
  const auto r = RunPmbc(dir, "batch changed.toml --db s.sqlite");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "pmbc: error: s.sqlite holds the results of study 'small' (4 cases"));
  EXPECT_TRUE(Contains(r.err, "give a new --db to start afresh"));
  EXPECT_EQ(CountRows(dir / "s.sqlite"), 4);
  const auto list = RunPmbc(dir, "batch changed.toml --list");
  ASSERT_EQ(list.exit_code, 0);
  EXPECT_TRUE(Contains(list.out, "case_id,case_index,split.fixed,seed_index,seed,rng\n"));
}

TEST(Batch, GoldenComparisonPassesOnTheGoldenSetAndCatchesAMovedNumber) {
  ScratchDir dir;
  const std::string small = kSource + "/tests/data/study-small.toml";
  const std::string golden = kSource + "/tests/data/golden-small.csv";
  auto r = RunPmbc(dir, "batch '" + small + "' --compare '" + golden + "' --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(
      Contains(r.out, "compared 4 golden cases (92 values)"));  // status and 22 measures each
  EXPECT_TRUE(Contains(r.out, "within default=rel:1e-09: 0 moved"));

  // A golden number moved by 0.01: caught, listed with the case, golden and new values.
  std::string text = ReadText(golden);
  const std::string iae = "499.3507605655497";
  ASSERT_NE(text.find(iae), std::string::npos)
      << "regenerate tests/data/golden-small.csv (see the study file)";
  text.replace(text.find(iae), iae.size(), "499.3607605655497");
  WriteText(dir / "moved.csv", text);
  r = RunPmbc(
      dir, "batch '" + small + "' --compare moved.csv --tolerance iae=abs:1e-3,default=rel:1e-9");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_TRUE(Contains(r.out, "1 moved"));
  EXPECT_TRUE(Contains(r.out, "| case | coordinates | measure | golden | new | tolerance |"));
  EXPECT_TRUE(Contains(r.out,
                       "| split.fixed=0.6 seed=137 | iae | 499.3607605655497 | "
                       "499.3507605655497 | abs:0.001 |"));
  r = RunPmbc(dir, "batch '" + small + "' --compare moved.csv --tolerance iae=abs:0.1");
  EXPECT_EQ(r.exit_code, 0) << r.out;

  // A deliberate change of the runs (the valve gain): the numbers move.
  WriteText(dir / "changed.toml", ReadText(small) + "\n[set]\nvalve.kc = 21.0\n");
  r = RunPmbc(dir, "batch changed.toml --compare '" + golden + "' --db changed.sqlite");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_TRUE(Contains(r.out, "| split.fixed=0.75 seed=747 | iae | 607.6525958340588 |"));

  // Input errors: exit 2.
  r = RunPmbc(dir, "batch '" + small + "' --compare '" + golden + "' --tolerance iae=abs");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "--tolerance 'iae=abs': expected MEASURE=abs:VALUE"));
  r = RunPmbc(dir, "batch '" + small + "' --tolerance iae=abs:1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "--tolerance applies only with --compare"));
  WriteText(dir / "nocol.csv", "case_id,seed,iae\nx,747,1\n");
  r = RunPmbc(dir, "batch '" + small + "' --compare nocol.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "nocol.csv line 1, column 'split.fixed': missing from the header"));
}

TEST(Batch, InputErrorsExitWithCode2) {
  ScratchDir dir;
  auto r = RunPmbc(dir, "batch nope.toml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "study 'nope.toml': cannot open for reading"));
  WriteText(dir / "bad.toml", "[study]\nseeds = [1]\n[[axis]]\nkey = \"k2\"\nvalues = [\"x\"]\n");
  r = RunPmbc(dir, "batch bad.toml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(
      r.err, "bad.toml:5:11: key 'controller.k2_base': expected a number, found a string"));
  r = RunPmbc(dir, "batch '" + kSource + "/tests/data/study-small.toml' --jobs 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "--jobs 0: choose 1 to 256"));
  r = RunPmbc(dir,
              "batch '" + kSource + "/tests/data/study-small.toml' --db no/such/folder/x.sqlite");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(
      r.err, "--db 'no/such/folder/x.sqlite': the folder 'no/such/folder' does not exist"));
}

}  // namespace
}  // namespace pmbc::app
