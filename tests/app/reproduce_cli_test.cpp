// pmbc reproduce: a reduced reproduction (two seeds, one engine) writes the page.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/provenance.hpp"
#include "io/version.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::app {
namespace {

using test::Contains;
using test::ReadText;
using test::RunPmbc;
using test::ScratchDir;

const std::string kSource = PMBC_SOURCE_DIR;

TEST(Reproduce, ReducedStudiesWriteThePage) {
  ScratchDir dir;
  const test::RunResult r =
      RunPmbc(dir,
              "reproduce --studies '" + kSource +
                  "/studies' --thesis-seeds 747,137 --seeds 2 --engines thesis "
                  "--jobs 2 --out reproduction.md");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.err, "pmbc reproduce:"));
  const std::string page = ReadText(dir / "reproduction.md");
  for (const char* heading : {"# Does the thesis hold up?",
                              "## Summary: the thesis's numbers",
                              "## Summary: the thesis's trends",
                              "## Table 6.4:",
                              "## Section 6.2:",
                              "## Section 6.4:",
                              "## Table 6.5:",
                              "## Section 6.7:",
                              "## Section 6.8:",
                              "## Table 6.6:",
                              "## Section 6.9:",
                              "## What is left out",
                              "## Appendix: the thesis's numbers as transcribed"}) {
    EXPECT_TRUE(Contains(page, heading));
  }
  EXPECT_TRUE(Contains(page, "over the thesis's seeds 747, 137 with QuickBASIC's"));
  EXPECT_TRUE(Contains(page, "the same studies over 2 PCG64 seeds"));
  // What the run carries: its engines (only the thesis engine's PCG64 column; the ida column's
  // absence said in one line), and the t quantile of its 2 thesis seeds.
  EXPECT_TRUE(
      Contains(page,
               "- **PCG64, thesis engine**: the same studies over 2 PCG64 seeds (SplitMix64 "
               "outputs of master 1, docs/batch.md), with the thesis engine (the listing's "
               "scheme). Mean"));
  EXPECT_FALSE(Contains(page, "exact engine"));
  EXPECT_TRUE(Contains(page, "Mean and 95 % Student t interval over 2 seeds (t(0.975, 1) = 12.71"));
  EXPECT_TRUE(Contains(page,
                       "- The ida engine's column: not among this run's engines (`--engines "
                       "thesis`); `--engines thesis,ida` adds it.\n"));
  EXPECT_FALSE(Contains(page, "pending its merge"));
  EXPECT_FALSE(Contains(page, "once it is merged"));
  EXPECT_TRUE(Contains(page, "(`src/reproduction/thesis_values.cpp`, printed in the appendix)"));
  EXPECT_TRUE(Contains(page, "--thesis-seeds 747,137"));
  // The page records the code revision that made it (and, its results all being this
  // run's, no other).
  EXPECT_TRUE(Contains(
      page, "(pmbc " PMBC_VERSION ", code revision " + std::string(pmbc::io::Revision()) + ")"));
  EXPECT_FALSE(Contains(page, "their results computed by code revisions"));
  // The thesis's numbers are on the page: a Table 6.4 row, a Table 6.5 cell beside pmbc's,
  // and the seeds the reduced run left out show no pmbc figure.
  EXPECT_TRUE(
      Contains(page, "| no errors | 666.3, 625.3, 563.2 / 587.8, 594.8, 479.4 | 586.1 (6) |"));
  EXPECT_TRUE(Contains(page, "| 137 | 827.9 / "));
  EXPECT_TRUE(Contains(page, "| 274 | 578.2 / - |"));
  EXPECT_TRUE(Contains(page, "| `t6.6/row9` | Table 6.6 |"));
  EXPECT_TRUE(Contains(page, "agrees") || Contains(page, "disagrees"));
  // Nothing but the page is left behind (the dbs are in memory without --db-dir).
  EXPECT_EQ(dir.WorkEntries(), std::vector<std::string>{"reproduction.md"});
}

}  // namespace
}  // namespace pmbc::app
