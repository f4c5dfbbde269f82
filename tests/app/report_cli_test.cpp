// pmbc report: the statistics of a small hand-computed set written straight into a
// results db: mean, sample sd, 95 % t interval
// and paired differences, in CSV and Markdown, and one row per case.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "batch/report.hpp"
#include "batch/results_db.hpp"
#include "batch/stats.hpp"
#include "io/csv.hpp"
#include "io/version.hpp"
#include "scenario/measures.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::app {
namespace {

using test::Contains;
using test::RunPmbc;
using test::ScratchDir;

// A db with axis "split" (a, b), seeds 1-4 and iae a: 1 2 3 4, b: 2 4 6 9 (one b case
// failed in a second variant), written with the db API.
void WriteKnownDb(const std::string& path, bool with_failure) {
  batch::ResultsDb db(path);
  db.WriteStudy(
      {.name = "known",
       .hash = "0000000000000000",
       .pmbc_version = PMBC_VERSION,
       .case_count = 8,
       .design =
           R"({"name":"known","base":"step","cases":[],"axes":[{"name":"split","key":"split",)"
           R"("values":["a","b"]}],"seeds":[11,12,13,14],"seeds_rule":[11,12,13,14],)"
           R"("rng":"qbasic","measures":["iae","passes"],"case_count":8})",
       .study_file = "known.toml",
       .study_text = ""});
  const std::vector<std::pair<std::string, std::vector<double>>> values = {{"a", {1, 2, 3, 4}},
                                                                           {"b", {2, 4, 6, 9}}};
  int index = 0;
  for (const auto& [label, iae] : values) {
    for (int s = 0; s < 4; ++s, ++index) {
      batch::ResultRow r;
      r.case_id = "case" + std::to_string(index);
      r.case_index = index;
      r.coordinates = "{\"split\":\"" + label + "\"}";
      r.seed_index = s;
      r.seed = 11 + s;
      r.rng = "qbasic";
      r.pmbc_version = PMBC_VERSION;
      r.measures.assign(scenario::Measures().size(), std::nullopt);
      r.measures[0] = iae[static_cast<std::size_t>(s)];  // iae is the first measure
      r.settings = "{}";
      r.summary = "{}";
      if (with_failure && index == 7) {
        r.ok = false;
        r.error = "diverged, badly";
        r.measures.assign(scenario::Measures().size(), std::nullopt);
      }
      db.Insert(r, batch::TimingRow{.case_id = r.case_id});
    }
  }
}

TEST(Report, CsvGivesTheHandComputedStatisticsAndPairedDifferences) {
  ScratchDir dir;
  WriteKnownDb((dir / "known.sqlite").string(), false);
  const auto r = RunPmbc(dir, "report known.sqlite --csv --measures iae --baseline split=a");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::CsvTable t = io::ParseCsv(r.out, "out");
  EXPECT_EQ(t.header,
            (std::vector<std::string>{"split",
                                      "measure",
                                      "n",
                                      "mean",
                                      "sd",
                                      "ci95_low",
                                      "ci95_high",
                                      "pairs",
                                      "diff_mean",
                                      "diff_sd",
                                      "diff_ci95_low",
                                      "diff_ci95_high"}));
  ASSERT_EQ(t.rows.size(), 2u);
  auto num = [&t](std::size_t row, const char* col) {
    return t.Number(t.rows[row], t.ColumnIndex(col));
  };
  constexpr double kTol = 1e-12;
  EXPECT_EQ(t.rows[0].cells[0], "a");
  EXPECT_EQ(num(0, "n"), 4);
  EXPECT_DOUBLE_EQ(num(0, "mean"), 2.5);
  EXPECT_NEAR(num(0, "sd"), 1.2909944487358056, kTol);
  EXPECT_NEAR(num(0, "ci95_low"), 0.4457397432394776, kTol);
  EXPECT_NEAR(num(0, "ci95_high"), 4.554260256760522, kTol);
  EXPECT_DOUBLE_EQ(num(0, "diff_mean"), 0.0);  // the baseline against itself
  EXPECT_EQ(t.rows[1].cells[0], "b");
  EXPECT_DOUBLE_EQ(num(1, "mean"), 5.25);
  EXPECT_NEAR(num(1, "sd"), 2.9860788111948193, kTol);
  EXPECT_NEAR(num(1, "ci95_low"), 0.498482260013537, kTol);
  EXPECT_NEAR(num(1, "ci95_high"), 10.001517739986463, kTol);
  // b - a by seed: 1 2 3 5.
  EXPECT_EQ(num(1, "pairs"), 4);
  EXPECT_DOUBLE_EQ(num(1, "diff_mean"), 2.75);
  EXPECT_NEAR(num(1, "diff_sd"), 1.707825127659933, kTol);
  EXPECT_NEAR(num(1, "diff_ci95_low"), 0.03246911620398274, kTol);
  EXPECT_NEAR(num(1, "diff_ci95_high"), 5.467530883796018, kTol);
}

TEST(Report, MarkdownTablesAndFailedCasesLeftOut) {
  ScratchDir dir;
  WriteKnownDb((dir / "known.sqlite").string(), true);
  const auto r = RunPmbc(dir, "report known.sqlite --baseline split=a --measures iae");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "8 of 8 cases stored (7 ok, 1 failed)"));
  EXPECT_TRUE(Contains(r.out, "## iae [pH s]"));
  EXPECT_TRUE(Contains(r.out, "| a | 4 | 2.5 | 1.291 | 0.44574 to 4.5543 | 4 | baseline | | |"));
  // b without its failed seed: 2 4 6, differences 1 2 3.
  EXPECT_TRUE(
      Contains(r.out, "| b | 3 | 4 | 2 | -0.96828 to 8.9683 | 3 | +2 | 1 | -0.48414 to +4.4841 |"));
  const auto one = RunPmbc(dir, "report known.sqlite --by none --measures iae --csv");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_TRUE(Contains(one.out, "measure,n,mean,sd,ci95_low,ci95_high\niae,7,"));
}

TEST(Report, PerCaseCsvHasOneRowPerCase) {
  ScratchDir dir;
  WriteKnownDb((dir / "known.sqlite").string(), true);
  const auto r = RunPmbc(dir, "report known.sqlite --per-case --csv --out cases.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::CsvTable t = io::ReadCsvFile((dir / "cases.csv").string());
  EXPECT_EQ(t.header,
            (std::vector<std::string>{"case_id",
                                      "case_index",
                                      "split",
                                      "seed_index",
                                      "seed",
                                      "rng",
                                      "status",
                                      "iae",
                                      "passes",
                                      "error",
                                      "pmbc_version",
                                      "revision"}));
  ASSERT_EQ(t.rows.size(), 8u);
  EXPECT_EQ(t.rows[7].cells,
            (std::vector<std::string>{"case7",
                                      "7",
                                      "b",
                                      "3",
                                      "14",
                                      "qbasic",
                                      "failed",
                                      "",
                                      "",
                                      "diverged; badly",
                                      PMBC_VERSION,
                                      ""}));  // revision: none written, stored NULL
  EXPECT_EQ(t.rows[1].cells[7], "2");
}

TEST(Report, ErrorsNameTheFlag) {
  ScratchDir dir;
  WriteKnownDb((dir / "known.sqlite").string(), false);
  auto r = RunPmbc(dir, "report known.sqlite --by splitt");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "--by 'splitt': not an axis of study 'known'; its axes are: split"));
  r = RunPmbc(dir, "report known.sqlite --baseline split=c");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "no such value; the values of split are: a, b"));
  r = RunPmbc(dir, "report known.sqlite --measures iea");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "--measures 'iea': not a measure"));
  r = RunPmbc(dir, "report missing.sqlite");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "cannot open results db 'missing.sqlite': no such file"));
  test::WriteText(dir / "junk.sqlite",
                  "this is not a database, just some text that is long enough to matter");
  r = RunPmbc(dir, "report junk.sqlite");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "not an SQLite db")) << r.err;
}

}  // namespace
}  // namespace pmbc::app
