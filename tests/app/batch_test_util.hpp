// Helpers of the batch tests (`pmbc batch` in tests/app, `pmbc-mpi` in tests/mpi): read a
// results db beside the batch that writes it, start a batch in the background to kill it,
// and the study those tests kill and resume.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "batch/results_db.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::app::batch_test {

//! The results table of `db` as text (ResultsDb::DumpResults): equal dumps, equal tables.
inline std::string Dump(const std::filesystem::path& db) {
  return batch::ResultsDb::OpenExisting(db.string())->DumpResults();
}

//! The first column of the first row of `sql` on `db`, or -1 when there is none (e.g. while
//! the table does not exist yet). Read-only, so it can look beside the writer.
inline int QueryInt(const std::filesystem::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  int n = -1;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW) {
      n = sqlite3_column_int(s, 0);
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(h);
  return n;
}

//! Rows of the results table, or -1 while it does not exist yet.
inline int CountRows(const std::filesystem::path& db) {
  return QueryInt(db, "SELECT count(*) FROM results");
}

//! Expects only whole rows in `db`, `stored` of them: each with its timing, its summary and
//! its measures, none half-written.
inline void ExpectWholeRows(const std::filesystem::path& db, int stored) {
  EXPECT_EQ(QueryInt(db, "SELECT count(*) FROM timings"), stored);
  EXPECT_EQ(QueryInt(db,
                     "SELECT count(*) FROM results WHERE status = 'ok' AND summary IS NOT NULL "
                     "AND iae IS NOT NULL"),
            stored);
}

//! Starts `exe args...` in dir.work() in the background, with standard input, output and
//! error on /dev/null. Returns its pid (a child of this process).
inline pid_t Spawn(const test::ScratchDir& dir,
                   const std::string& exe,
                   const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir.work().c_str()) != 0) ::_exit(127);
    const int null_fd = ::open("/dev/null", O_RDWR);
    ::dup2(null_fd, STDIN_FILENO);
    ::dup2(null_fd, STDOUT_FILENO);
    ::dup2(null_fd, STDERR_FILENO);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

//! 300 cases (5 K2 values x 60 PCG64 seeds), 1800 s each: about 1.2 s of one core, long
//! enough to kill a batch mid-way.
constexpr const char* kLargeStudy = R"(
[study]
name = "large"
base = "step"
seeds = {count = 60, master = 3}
measures = ["iae", "iae_true"]
[[axis]]
key = "k2"
values = [0.01, 0.014, 0.02, 0.03, 0.04]
)";
constexpr int kLargeCases = 300;

}  // namespace pmbc::app::batch_test
