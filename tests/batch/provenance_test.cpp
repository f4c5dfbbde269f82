// The code revision of the results: each row records the revision that computed it, a db of
// schema version 1 (before the column) is read and given the column when a result is stored,
// resuming a db that holds another revision's results is refused unless allowed, the report
// names the revisions, and the golden comparison reads the golden file's provenance columns
// without comparing them.
#include "io/provenance.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "batch/golden.hpp"
#include "batch/report.hpp"
#include "batch/results_db.hpp"
#include "batch/resume.hpp"
#include "batch/runner.hpp"
#include "batch/study.hpp"
#include "io/csv.hpp"
#include "io/input_error.hpp"
#include "io/version.hpp"

namespace pmbc::batch {
namespace {

namespace fs = std::filesystem;
const std::string kSource = PMBC_SOURCE_DIR;
constexpr char kOther[] = "1234abc";  // a revision this build is not

// A scratch db file, removed with its -wal and -shm at the end.
struct TempDb {
  TempDb() {
    std::string pattern = (fs::temp_directory_path() / "pmbc_prov_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    dir = pattern;
    path = (dir / "r.sqlite").string();
  }
  ~TempDb() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  fs::path dir;
  std::string path;
};

void ExecSql(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &err);
  EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "") << " in " << sql;
  sqlite3_free(err);
  sqlite3_close(h);
}

Study SmallStudy() { return LoadStudyFile(kSource + "/tests/data/study-small.toml"); }

// Stores the first `n` cases of `st` in the db at `path`, as pmbc batch does.
void StoreCases(const std::string& path, const Study& st, std::size_t n) {
  ResultsDb db(path);
  const ResumePlan plan = ResumeStudy(db, st, path, "study-small.toml", ResumeOptions{});
  for (std::size_t k = 0; k < n && k < plan.todo.size(); ++k) {
    const CaseOutcome o = RunCase(st, *plan.todo[k], 0, 1);
    db.Insert(o.row, o.timing);
  }
}

TEST(ResultsDb, EveryRowRecordsTheRevisionThatComputedIt) {
  const Study st = SmallStudy();
  TempDb t;
  StoreCases(t.path, st, 2);
  ResultsDb db(t.path);
  const auto rows = db.ReadResults();
  ASSERT_EQ(rows.size(), 2u);
  for (const ResultRow& r : rows) EXPECT_EQ(r.revision, io::Revision());
  EXPECT_EQ(db.RevisionCounts(),
            (std::map<std::string, std::int64_t>{{std::string(io::Revision()), 2}}));
  EXPECT_NE(db.DumpResults().find("revision=t"), std::string::npos);
}

TEST(ResumeStudy, RefusesAnotherRevisionsResultsUnlessAllowed) {
  const Study st = SmallStudy();
  TempDb t;
  StoreCases(t.path, st, 2);
  ExecSql(t.path, "UPDATE results SET revision = '" + std::string(kOther) + "'");
  {
    ResultsDb db(t.path);
    try {
      (void)ResumeStudy(db, st, "r.sqlite", "s.toml", ResumeOptions{});
      ADD_FAILURE() << "a db of another revision was resumed";
    } catch (const io::InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                "r.sqlite holds results computed by code revision 1234abc (2 cases), this pmbc "
                "is revision " +
                    std::string(io::Revision()) +
                    "; results of two revisions are not mixed unless you give "
                    "--allow-mixed-revisions (the rows keep their revisions); or give a new "
                    "--db to start afresh");
    }
  }
  ResultsDb db(t.path);
  const ResumePlan plan =
      ResumeStudy(db, st, "r.sqlite", "s.toml", ResumeOptions{.allow_mixed_revisions = true});
  EXPECT_EQ(plan.todo.size(), st.cases.size() - 2);
  EXPECT_EQ(plan.revisions, (std::map<std::string, std::int64_t>{{kOther, 2}}));
  const CaseOutcome o = RunCase(st, *plan.todo[0], 0, 1);
  db.Insert(o.row, o.timing);
  EXPECT_EQ(db.RevisionCounts(),
            (std::map<std::string, std::int64_t>{{kOther, 2}, {std::string(io::Revision()), 1}}));
  // Now mixed: refused again without the flag, even by the revision it holds.
  EXPECT_THROW((void)ResumeStudy(db, st, "r.sqlite", "s.toml", ResumeOptions{}), io::InputError);
}

TEST(ResultsDb, ReadsASchemaVersion1DbAndAddsTheRevisionColumnWhenResumed) {
  const Study st = SmallStudy();
  TempDb t;
  StoreCases(t.path, st, 2);
  // The db as pmbc wrote it before the revision column.
  ExecSql(t.path, "ALTER TABLE results DROP COLUMN revision; PRAGMA user_version = 1");
  {
    const auto db = ResultsDb::OpenExisting(t.path);  // pmbc report: read as it is
    const auto rows = db->ReadResults();
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].revision, "");
    EXPECT_EQ(db->RevisionCounts(), (std::map<std::string, std::int64_t>{{"", 2}}));
  }
  ResultsDb db(t.path);
  try {
    (void)ResumeStudy(db, st, "r.sqlite", "s.toml", ResumeOptions{});
    ADD_FAILURE() << "a db without revisions was resumed";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("code revision not recorded (2 cases)"), std::string::npos)
        << e.what();
  }
  const ResumePlan plan =
      ResumeStudy(db, st, "r.sqlite", "s.toml", ResumeOptions{.allow_mixed_revisions = true});
  const CaseOutcome o = RunCase(st, *plan.todo[0], 0, 1);
  db.Insert(o.row, o.timing);
  EXPECT_EQ(db.RevisionCounts(),
            (std::map<std::string, std::int64_t>{{"", 2}, {std::string(io::Revision()), 1}}));
}

TEST(Report, HeaderListsTheRevisionsItSummarises) {
  const Study st = SmallStudy();
  TempDb t;
  StoreCases(t.path, st, 4);
  ExecSql(t.path,
          "UPDATE results SET revision = '" + std::string(kOther) + "' WHERE case_index < 1");
  const auto db = ResultsDb::OpenExisting(t.path);
  const ReportDesign design = ParseDesign(*db->ReadStudy());
  ReportOptions o;
  o.measures = {"iae"};
  const std::string md = Report(design, db->ReadResults(), o);
  const std::string mine(io::Revision());
  const std::string listed = mine < kOther ? mine + " (3 cases), 1234abc (1 case)"
                                           : "1234abc (1 case), " + mine + " (3 cases)";
  EXPECT_NE(md.find("; pmbc " + std::string(io::kVersion) + ", code revisions " + listed + ".\n"),
            std::string::npos)
      << md;
  ExecSql(t.path, "UPDATE results SET revision = '" + mine + "'");
  const std::string one = Report(design, ResultsDb::OpenExisting(t.path)->ReadResults(), o);
  EXPECT_NE(one.find(", code revision " + mine + " (4 cases).\n"), std::string::npos) << one;
}

TEST(CompareGolden, ReadsTheGoldenRevisionsAndNeverComparesThem) {
  const Study st = SmallStudy();
  TempDb t;
  StoreCases(t.path, st, 4);
  const auto db = ResultsDb::OpenExisting(t.path);
  const ReportDesign design = ParseDesign(*db->ReadStudy());
  const auto rows = db->ReadResults();
  std::string csv = PerCaseCsv(design, rows, design.measures);
  const io::CsvTable same = io::ParseCsv(csv, "golden.csv");
  EXPECT_EQ(same.header.back(), "revision");
  EXPECT_EQ(same.header[same.header.size() - 2], "pmbc_version");
  // Another version and revision made the golden file: nothing moved, the revision is read.
  const std::string mine = "," + std::string(io::kVersion) + "," + std::string(io::Revision());
  int replaced = 0;
  for (std::size_t at = csv.find(mine); at != std::string::npos; at = csv.find(mine, at)) {
    csv.replace(at, mine.size(), ",9.9.9,1234abc");
    ++replaced;
  }
  EXPECT_EQ(replaced, 4);
  const io::CsvTable other = io::ParseCsv(csv, "golden.csv");
  const Comparison cmp = CompareGolden(design, rows, other, ParseTolerances("default=rel:0"));
  EXPECT_EQ(cmp.golden_cases, 4);
  EXPECT_TRUE(cmp.moved.empty()) << MovedTable(cmp);
  EXPECT_EQ(cmp.golden_revisions, (std::map<std::string, std::int64_t>{{kOther, 4}}));
  EXPECT_EQ(std::find(cmp.measures.begin(), cmp.measures.end(), "revision"), cmp.measures.end());
}

}  // namespace
}  // namespace pmbc::batch
