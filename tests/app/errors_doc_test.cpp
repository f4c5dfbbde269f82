// docs/errors.md's tables (bad input, numerical failures) are what the program does: each row's
// command, run in a scratch folder holding a copy of tests/data/errors, exits with the row's
// code, prints the row's first line on standard error, and leaves no file behind. Files a
// row needs that cannot be stored (a results db holds this build's version and its study's
// hash) are made before its command runs (Fixtures); "<revision>" in a message stands for
// this build's code revision.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "io/provenance.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::app {
namespace {

namespace fs = std::filesystem;

struct Row {
  std::string command, message;
  int exit_code = -1;
};

// Cells of a Markdown table row "| a | `b` | 2 | `c` |", backticks removed.
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool in_code = false;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const char ch = line[i];
    if (ch == '`') {
      in_code = !in_code;
    } else if (ch == '|' && !in_code) {
      const auto b = cell.find_first_not_of(' ');
      const auto e = cell.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
      cell.clear();
    } else {
      cell += ch;
    }
  }
  return cells;
}

// A file a row's command may name, made in the scratch folder before it runs.
struct Fixture {
  std::string path;  //!< relative to the scratch folder
  void (*make)(const test::ScratchDir& dir, const std::string& path);
};

// A results db of tests/data/errors/study-one.toml whose row another revision computed.
void MakeMixedRevisionsDb(const test::ScratchDir& dir, const std::string& path) {
  const auto r = test::RunPmbc(
      dir, "batch tests/data/errors/study-one.toml --db " + path + " --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open((dir / path).c_str(), &h), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(h, "UPDATE results SET revision = '1234abc'", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(h);
}

const std::vector<Fixture>& Fixtures() {
  static const std::vector<Fixture> f = {
      {"tests/data/errors/mixed-revisions.sqlite", MakeMixedRevisionsDb}};
  return f;
}

std::string WithRevision(std::string message) {
  const std::string mark = "<revision>";
  for (auto at = message.find(mark); at != std::string::npos; at = message.find(mark, at))
    message.replace(at, mark.size(), io::Revision());
  return message;
}

std::vector<Row> ErrorRows() {
  const std::string doc = test::ReadText(fs::path(PMBC_SOURCE_DIR) / "docs" / "errors.md");
  std::vector<Row> rows;
  bool in_table = false;
  for (const std::string& line : test::SplitLines(doc)) {
    // The bad-input table and the numerical-failure table.
    if (line.rfind("| input | command |", 0) == 0 || line.rfind("| failure | command |", 0) == 0) {
      in_table = true;
      continue;
    }
    if (!in_table || line.rfind("|---", 0) == 0) continue;
    if (line.empty() || line[0] != '|') {
      in_table = false;
      continue;
    }
    const auto c = Cells(line);
    if (c.size() < 4 || c[1].rfind("pmbc ", 0) != 0) continue;
    rows.push_back({c[1].substr(5), c[3], std::stoi(c[2])});
  }
  return rows;
}

TEST(ErrorsDoc, EveryRowIsWhatThePmbcBinaryDoes) {
  const auto rows = ErrorRows();
  ASSERT_GE(rows.size(), 25u);
  EXPECT_GE(std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.exit_code == 1; }),
            5);
  for (const Row& row : rows) {
    SCOPED_TRACE(row.command);
    test::ScratchDir dir;
    fs::create_directories(dir / "tests" / "data");
    fs::copy(fs::path(PMBC_SOURCE_DIR) / "tests" / "data" / "errors",
             dir / "tests" / "data" / "errors");
    for (const Fixture& f : Fixtures()) {
      if (row.command.find(f.path) != std::string::npos) f.make(dir, f.path);
    }
    const auto r = test::RunPmbc(dir, row.command);
    EXPECT_EQ(r.exit_code, row.exit_code);
    const auto lines = test::SplitLines(r.err);
    ASSERT_FALSE(lines.empty());
    EXPECT_EQ(lines.front(), WithRevision(row.message));
    EXPECT_EQ(dir.WorkEntries(), std::vector<std::string>{"tests"});
  }
}

}  // namespace
}  // namespace pmbc::app
