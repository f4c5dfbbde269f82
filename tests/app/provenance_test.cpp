// Which build made an output (issue 19, item 5): `pmbc --version` prints the revision, build
// type and compiler; every summary JSON records them; the results db records each row's
// revision and a resume into a db of another revision is refused (exit 2, nothing changed)
// unless --allow-mixed-revisions; `pmbc report` names the revisions; a golden file records
// its revision and `batch --compare` reads it without comparing it.
#include "io/provenance.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data_safety_test_util.hpp"
#include "io/version.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::app {
namespace {

using test::Contains;
using test::RunPmbc;
using test::SafetyCase;
using test::ScratchDir;

const std::string kStudy = std::string(PMBC_SOURCE_DIR) + "/tests/data/study-small.toml";
constexpr char kOther[] = "1234abc";  // a revision this build is not

void ExecSql(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &err);
  EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "") << " in " << sql;
  sqlite3_free(err);
  sqlite3_close(h);
}

std::string BatchArgs(const std::string& extra = "") {
  return "batch '" + kStudy + "' --db db.sqlite --progress none" + extra;
}

// db.sqlite: the small study's first two cases, stored by this pmbc and then given `sql`.
void MakeDb(const ScratchDir& dir, const std::string& sql) {
  const test::RunResult r = RunPmbc(dir, BatchArgs());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExecSql(dir / "db.sqlite",
          "DELETE FROM timings WHERE case_id IN (SELECT case_id FROM results "
          "WHERE case_index >= 2); DELETE FROM results WHERE case_index >= 2; " +
              sql);
}

void OtherRevisionDb(const ScratchDir& dir) {
  MakeDb(dir, "UPDATE results SET revision = '" + std::string(kOther) + "'");
}

// The db as a pmbc before the revision column wrote it (schema version 1).
void Version1Db(const ScratchDir& dir) {
  MakeDb(dir, "ALTER TABLE results DROP COLUMN revision; PRAGMA user_version = 1");
}

TEST(ProvenanceCli, VersionPrintsTheRevisionBuildTypeAndCompiler) {
  ScratchDir dir;
  const test::RunResult r = RunPmbc(dir, "--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, io::VersionText("pmbc") + "\n");
  EXPECT_TRUE(Contains(r.out, "\nrevision: " + std::string(io::Revision()) + "\n"));
  EXPECT_TRUE(Contains(r.out, "\nbuild_type: "));
  EXPECT_TRUE(Contains(r.out, "\ncompiler: "));
}

TEST(ProvenanceCli, EverySummaryJsonRecordsTheProvenance) {
  ScratchDir dir;
  ASSERT_EQ(
      RunPmbc(dir, "run --duration 60 --out run.csv --summary run.json --record-inputs in.csv")
          .exit_code,
      0);
  ASSERT_EQ(RunPmbc(dir, "replay in.csv --out replay.csv --summary replay.json").exit_code, 0);
  for (const char* file : {"run.json", "replay.json"}) {
    SCOPED_TRACE(file);
    const auto j = nlohmann::ordered_json::parse(test::ReadText(dir / file));
    auto it = j.begin();
    for (std::string_view key : io::kProvenanceKeys) {
      ASSERT_NE(it, j.end());
      EXPECT_EQ(it.key(), key);
      EXPECT_EQ(it.value().get<std::string>(), io::ProvenanceValue(key));
      ++it;
    }
    EXPECT_EQ(j.at("revision"), std::string(io::Revision()));
  }
}

// The refusals of the data-safety table: exit 2, the message, no file created or changed.
TEST(ProvenanceCli, MixedRevisionResumesAreRefusedAndChangeNothing) {
  const std::string mine(io::Revision());
  const std::vector<SafetyCase> cases = {
      {"resume a db of another revision",
       OtherRevisionDb,
       BatchArgs(),
       2,
       "pmbc: error: db.sqlite holds results computed by code revision 1234abc (2 cases), "
       "this pmbc is revision " +
           mine +
           "; results of two revisions are not mixed unless you give --allow-mixed-revisions"},
      {"resume a db of another revision, retrying its failed cases",
       OtherRevisionDb,
       BatchArgs(" --retry-failed"),
       2,
       "pmbc: error: db.sqlite holds results computed by code revision 1234abc"},
      {"resume a db of schema version 1 (no revisions recorded)",
       Version1Db,
       BatchArgs(),
       2,
       "pmbc: error: db.sqlite holds results computed by code revision not recorded (2 cases)"},
      {"report a db of schema version 1: read as it is, not migrated",
       Version1Db,
       "report db.sqlite",
       0,
       ""},
  };
  for (const SafetyCase& c : cases) test::RunSafetyCase(c);
}

TEST(ProvenanceCli, AllowMixedRevisionsResumesAndTheReportListsBoth) {
  ScratchDir dir;
  OtherRevisionDb(dir);
  const test::RunResult r = RunPmbc(dir, BatchArgs(" --allow-mixed-revisions"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "2 already in db.sqlite, 2 to run"));
  const test::RunResult report = RunPmbc(dir, "report db.sqlite");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const std::string mine(io::Revision());
  const std::string listed = mine < kOther ? mine + " (2 cases), 1234abc (2 cases)"
                                           : "1234abc (2 cases), " + mine + " (2 cases)";
  EXPECT_TRUE(Contains(report.out, ", code revisions " + listed + ".\n"));
  // A version 1 db: resumed with the flag, its old rows keep no revision.
  ScratchDir old;
  Version1Db(old);
  ASSERT_EQ(RunPmbc(old, BatchArgs(" --allow-mixed-revisions")).exit_code, 0);
  const test::RunResult old_report = RunPmbc(old, "report db.sqlite");
  EXPECT_TRUE(Contains(old_report.out, "not recorded (2 cases)")) << old_report.out;
}

TEST(ProvenanceCli, GoldenFileRecordsItsRevisionAndCompareIgnoresIt) {
  ScratchDir dir;
  ASSERT_EQ(RunPmbc(dir, BatchArgs()).exit_code, 0);
  ASSERT_EQ(RunPmbc(dir, "report db.sqlite --per-case --csv --out golden.csv").exit_code, 0);
  test::CsvText g = test::ReadCsvText(dir / "golden.csv");
  ASSERT_EQ(g.rows.size(), 4u);
  const std::size_t rev = g.Col("revision");
  const std::size_t ver = g.Col("pmbc_version");
  for (auto& row : g.rows) {
    EXPECT_EQ(row[rev], io::Revision());
    EXPECT_EQ(row[ver], io::kVersion);
    row[rev] = kOther;  // as if another build had made it
    row[ver] = "9.9.9";
  }
  std::string csv;
  auto join = [](const std::vector<std::string>& cells) {
    std::string line;
    for (std::size_t k = 0; k < cells.size(); ++k) line += (k ? "," : "") + cells[k];
    return line + "\n";
  };
  csv += join(g.header);
  for (const auto& row : g.rows) csv += join(row);
  test::WriteText(dir / "golden.csv", csv);
  const test::RunResult r =
      RunPmbc(dir, "batch '" + kStudy + "' --progress none --compare golden.csv");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(Contains(r.out, "from golden.csv (made by code revision 1234abc (4 cases)) within"));
  EXPECT_TRUE(Contains(r.out, ": 0 moved"));
}

}  // namespace
}  // namespace pmbc::app
