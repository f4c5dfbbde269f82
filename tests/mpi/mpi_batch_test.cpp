// pmbc-mpi end to end under mpirun (ctest label "mpi"; built with -DPMBC_MPI=ON, make
// test-mpi): the Table 6.5 study gives the results table of `pmbc batch --jobs 1` bit for bit
// with 2 and 3 ranks; one rank alone runs every case and passes the golden comparison; a run
// whose rank 0 is killed with SIGKILL, then its resumed run killed whole (mpirun and every
// rank), leave only whole rows and resume with only the missing cases to the rows of an
// uninterrupted threaded run; an input error is reported once, by rank 0, with exit code 2
// from mpirun; a rank that reads another study stops the run with exit code 2 and says which.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "batch_test_util.hpp"
#include "scenario/measures.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::app {
namespace {

namespace fs = std::filesystem;
using batch_test::CountRows;
using batch_test::Dump;
using batch_test::ExpectWholeRows;
using batch_test::kLargeCases;
using batch_test::kLargeStudy;
using batch_test::QueryInt;
using test::Contains;
using test::ReadText;
using test::RunInWork;
using test::RunPmbc;
using test::RunResult;
using test::ScratchDir;
using test::WriteText;

const std::string kSource = PMBC_SOURCE_DIR;

// mpirun refuses root without --allow-run-as-root (CI runs as root), and --oversubscribe
// lets 3 ranks share a 2-core machine.
std::vector<std::string> MpirunFlags() {
  std::vector<std::string> flags = {"--oversubscribe"};
  if (::geteuid() == 0) flags.push_back("--allow-run-as-root");
  return flags;
}

// "'mpirun' FLAGS", quoted for the shell.
std::string Mpirun() {
  std::string cmd = "'" PMBC_MPIEXEC "'";
  for (const std::string& f : MpirunFlags()) cmd += " " + f;
  return cmd;
}

std::string MpirunCommand(int ranks) {
  return Mpirun() + " -np " + std::to_string(ranks) + " '" PMBC_MPI_EXE "'";
}

// Runs `mpirun -np RANKS pmbc-mpi ARGS` in dir.work() (ARGS pasted as they are).
RunResult RunMpi(const ScratchDir& dir, int ranks, const std::string& args) {
  return RunInWork(dir, MpirunCommand(ranks) + " " + args + " </dev/null");
}

// Starts `mpirun -np RANKS pmbc-mpi ARGS...` in dir.work() in the background, output thrown
// away.
pid_t SpawnMpi(const ScratchDir& dir, int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> all = MpirunFlags();
  for (const std::string& a :
       {std::string("-np"), std::to_string(ranks), std::string(PMBC_MPI_EXE)}) {
    all.push_back(a);
  }
  for (const std::string& a : args) all.push_back(a);
  return batch_test::Spawn(dir, PMBC_MPIEXEC, all);
}

// The ranks mpirun `launcher` started on this machine: its children (from /proc), with
// their OMPI_COMM_WORLD_RANK (-1 when a child has none).
std::vector<std::pair<pid_t, int>> Ranks(pid_t launcher) {
  std::vector<std::pair<pid_t, int>> ranks;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/proc", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    // /proc/PID/stat: "PID (COMM) STATE PPID ..."; COMM may hold spaces and parentheses.
    const std::string stat = ReadText(entry.path() / "stat");
    const std::size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 1));
    std::string state;
    pid_t ppid = 0;
    if (!(rest >> state >> ppid) || ppid != launcher) continue;
    int rank = -1;
    std::istringstream env(ReadText(entry.path() / "environ"));
    const std::string key = "OMPI_COMM_WORLD_RANK=";
    for (std::string var; std::getline(env, var, '\0');) {
      if (var.compare(0, key.size(), key) == 0) rank = std::atoi(var.c_str() + key.size());
    }
    ranks.emplace_back(static_cast<pid_t>(std::stol(name)), rank);
  }
  return ranks;
}

// True once `pid` is gone (or a zombie: it runs no more).
bool Gone(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;
  const std::size_t close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z';
}

// Starts the large study under mpirun with 3 ranks, waits until the db holds at least
// `rows` rows, calls `kill` with mpirun's pid and its ranks, and waits until mpirun and the
// ranks are gone. Returns the rows stored then.
template <typename Kill>
int StartAndKill(const ScratchDir& dir, const std::string& db, int rows, Kill kill) {
  const pid_t launcher =
      SpawnMpi(dir, 3, {"batch", "large.toml", "--db", db, "--progress", "none"});
  EXPECT_GT(launcher, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline && CountRows(dir / db) < rows) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const std::vector<std::pair<pid_t, int>> ranks = Ranks(launcher);
  EXPECT_EQ(ranks.size(), 3u);
  kill(launcher, ranks);
  int status = 0;
  EXPECT_EQ(::waitpid(launcher, &status, 0), launcher);
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "the batch ended before it was killed";
  // No rank may still write when the next run starts.
  for (const auto& [pid, rank] : ranks) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!Gone(pid) && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_TRUE(Gone(pid)) << "rank " << rank << " (pid " << pid << ") outlived its job";
  }
  return CountRows(dir / db);
}

TEST(MpiBatch, Table65GivesTheResultsTableOfOneJobWithTwoAndThreeRanks) {
  ScratchDir dir;
  const std::string study = kSource + "/studies/table-6-5.toml";
  const auto one = RunPmbc(dir, "batch '" + study + "' --db j1.sqlite --jobs 1 --progress none");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto two = RunMpi(dir, 2, "batch '" + study + "' --db m2.sqlite --progress none");
  ASSERT_EQ(two.exit_code, 0) << two.out << two.err;
  EXPECT_TRUE(
      Contains(two.out,
               "study table-6-5: 20 cases (5 settings x seeds 137, 747, 274, 3117, qbasic); "
               "0 already in m2.sqlite, 20 to run with 2 MPI ranks (1 runs cases, rank 0 stores)"));
  EXPECT_TRUE(Contains(two.out, "m2.sqlite holds 20 of 20 cases: 20 ok, 0 failed"));
  EXPECT_EQ(two.err, "");
  const auto three = RunMpi(dir, 3, "batch '" + study + "' --db m3.sqlite");
  ASSERT_EQ(three.exit_code, 0) << three.out << three.err;
  EXPECT_TRUE(Contains(three.out, "20 to run with 3 MPI ranks (2 run cases, rank 0 stores)"));
  EXPECT_TRUE(
      Contains(three.err, "pmbc batch: 20/20 cases"));  // rank 0's progress, on standard error

  const std::string d1 = Dump(dir / "j1.sqlite");
  // 10 columns before the measures, the measures, settings, summary and revision, and a
  // separator per row
  EXPECT_EQ(std::count(d1.begin(), d1.end(), '\n'),
            static_cast<std::ptrdiff_t>(20 * (10 + scenario::Measures().size() + 3 + 1)));
  EXPECT_EQ(d1, Dump(dir / "m2.sqlite"));
  EXPECT_EQ(d1, Dump(dir / "m3.sqlite"));
  // The timings say which rank ran each case, and how many ranks ran cases.
  EXPECT_EQ(
      QueryInt(dir / "m2.sqlite", "SELECT count(*) FROM timings WHERE worker = 1 AND jobs = 1"),
      20);
  EXPECT_EQ(QueryInt(dir / "m3.sqlite",
                     "SELECT count(DISTINCT worker) FROM timings WHERE worker IN (1, 2)"),
            2);
  EXPECT_EQ(QueryInt(dir / "m3.sqlite", "SELECT count(*) FROM timings WHERE jobs = 2"), 20);

  // Rerunning runs nothing; the threaded batch resumes an MPI db (and the other way round).
  const auto again = RunMpi(dir, 2, "batch '" + study + "' --db m2.sqlite");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(Contains(again.out, "20 already in m2.sqlite, 0 to run"));
  const auto threads = RunPmbc(dir, "batch '" + study + "' --db m3.sqlite --jobs 2");
  ASSERT_EQ(threads.exit_code, 0) << threads.err;
  EXPECT_TRUE(Contains(threads.out, "20 already in m3.sqlite, 0 to run"));
  EXPECT_EQ(d1, Dump(dir / "m2.sqlite"));
}

TEST(MpiBatch, OneRankRunsEveryCaseItselfAndPassesTheGoldenComparison) {
  ScratchDir dir;
  const auto r = RunMpi(dir,
                        1,
                        "batch '" + kSource + "/tests/data/study-small.toml' --compare '" +
                            kSource + "/tests/data/golden-small.csv' --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(Contains(r.out, "4 to run with 1 MPI rank (rank 0 runs the cases)"));
  EXPECT_TRUE(Contains(r.out, "compared 4 golden cases (92 values)"));
  EXPECT_TRUE(Contains(r.out, "within default=rel:1e-09: 0 moved"));
}

TEST(MpiBatch, ResumesAfterRank0IsKilledAndAfterEveryProcessIsKilledWithTheSameRows) {
  ScratchDir dir;
  WriteText(dir / "large.toml", kLargeStudy);
  const std::string db = "killed.sqlite";
  // SIGKILL to rank 0 (the one that writes): mpirun then ends the other ranks.
  const int first =
      StartAndKill(dir, db, 10, [](pid_t, const std::vector<std::pair<pid_t, int>>& ranks) {
        for (const auto& [pid, rank] : ranks) {
          if (rank == 0) {
            EXPECT_EQ(::kill(pid, SIGKILL), 0);
          }
        }
      });
  ASSERT_GE(first, 10);
  ASSERT_LT(first, kLargeCases - 20) << "the batch (nearly) finished before it was killed";
  ExpectWholeRows(dir / db, first);
  // The resumed run is killed too, mpirun and every rank at once (as a scheduler's scancel
  // or a lost node would end them).
  const int second = StartAndKill(
      dir, db, first + 10, [](pid_t launcher, const std::vector<std::pair<pid_t, int>>& ranks) {
        EXPECT_EQ(::kill(launcher, SIGKILL), 0);
        for (const auto& [pid, rank] : ranks) ::kill(pid, SIGKILL);
      });
  ASSERT_GE(second, first + 10);
  ASSERT_LT(second, kLargeCases) << "the resumed batch finished before it was killed";
  ExpectWholeRows(dir / db, second);

  const auto resumed = RunMpi(dir, 3, "batch large.toml --db " + db + " --progress none");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  EXPECT_TRUE(Contains(resumed.out,
                       std::to_string(second) + " already in " + db + ", " +
                           std::to_string(kLargeCases - second) + " to run with 3 MPI ranks"));
  EXPECT_TRUE(Contains(resumed.out, "holds 300 of 300 cases: 300 ok, 0 failed"));
  ExpectWholeRows(dir / db, kLargeCases);
  const auto whole = RunPmbc(dir, "batch large.toml --db whole.sqlite --jobs 2 --progress none");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_EQ(Dump(dir / db), Dump(dir / "whole.sqlite"));
}

TEST(MpiBatch, AnInputErrorIsReportedOnceWithExitCode2) {
  ScratchDir dir;
  const std::string small = kSource + "/tests/data/study-small.toml";
  ASSERT_EQ(RunPmbc(dir, "batch '" + small + "' --db s.sqlite --progress none").exit_code, 0);
  WriteText(dir / "changed.toml", ReadText(small) + "\n[set]\nvalve.kc = 21.0\n");
  auto r = RunMpi(dir, 2, "batch changed.toml --db s.sqlite");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  const std::string message =
      "pmbc-mpi: error: s.sqlite holds the results of study 'small' (4 cases";
  ASSERT_TRUE(Contains(r.err, message));
  EXPECT_EQ(r.err.find(message), r.err.rfind(message)) << "reported by more than one rank";
  EXPECT_EQ(CountRows(dir / "s.sqlite"), 4);
  r = RunMpi(dir, 2, "batch changed.toml --jobs 2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "--jobs"));
}

TEST(MpiBatch, ARankThatReadsAnotherStudyStopsTheRunWithExitCode2) {
  ScratchDir dir;
  // Two working folders with different files of the same name, as two nodes that do not
  // share a filesystem might have: rank 1 reads a study with another valve gain.
  const std::string small = ReadText(kSource + "/tests/data/study-small.toml");
  fs::create_directory(dir / "a");
  fs::create_directory(dir / "b");
  WriteText(dir / "a" / "s.toml", small);
  WriteText(dir / "b" / "s.toml", small + "\n[set]\nvalve.kc = 21.0\n");
  // mpirun's MPMD form: rank 0 in folder a, rank 1 in folder b.
  const std::string args =
      " batch s.toml --db '" + (dir / "r.sqlite").string() + "' --progress none";
  const std::string cmd = Mpirun() + " -np 1 --wdir a '" PMBC_MPI_EXE "'" + args +
                          " : -np 1 --wdir b '" PMBC_MPI_EXE "'" + args;
  const RunResult r = RunInWork(dir, cmd + " </dev/null");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(Contains(r.err, "pmbc-mpi: error: rank 1 on "));
  EXPECT_TRUE(Contains(r.err, "the study file or its scenario files differ between nodes"));
  EXPECT_TRUE(Contains(r.out, "stopped after 0 of 4 cases"));
  EXPECT_EQ(CountRows(dir / "r.sqlite"), 0);
}

}  // namespace
}  // namespace pmbc::app
