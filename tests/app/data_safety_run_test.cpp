// The data-safety table of `pmbc run`, `pmbc replay` and `pmbc estimate`: every output path
// is checked before the work (a folder that does not exist, a path that is a folder, two
// outputs that are one file, an output that is an input), each refused with exit 2 and
// nothing created or changed; a signal stops a streaming run, exit 130 or 143, with no
// output and no temporary left; and the run CSV's set_point column.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "data_safety_test_util.hpp"
#include "test_util/test_util.hpp"

extern char** environ;

namespace pmbc::app {
namespace {

namespace fs = std::filesystem;
using test::ReadCsvText;
using test::RunPmbc;
using test::SafetyCase;
using test::ScratchDir;

// A recorded-inputs file (in.csv) and a run CSV (run.csv) of a short run.
void RecordedRun(const ScratchDir& dir) {
  const test::RunResult r = RunPmbc(dir, "run --duration 20 --out run.csv --record-inputs in.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

void Folder(const ScratchDir& dir) { fs::create_directory(dir / "dir"); }

std::vector<SafetyCase> RunCases() {
  return {
      {"run: the second output's folder does not exist",
       nullptr,
       "run --duration 2 --out a.csv --summary nodir/s.json",
       2,
       "pmbc: error: --summary 'nodir/s.json': the folder 'nodir' does not exist"},
      {"run: the first output's folder does not exist",
       nullptr,
       "run --duration 2 --out nodir/a.csv --summary s.json --record-inputs in.csv",
       2,
       "pmbc: error: --out 'nodir/a.csv': the folder 'nodir' does not exist"},
      {"run: --out equal to --summary",
       nullptr,
       "run --duration 2 --out x --summary x",
       2,
       "pmbc: error: --summary 'x' is the same file as --out 'x'"},
      {"run: --record-inputs equal to --out under another name",
       Folder,
       "run --duration 2 --out a.csv --record-inputs dir/../a.csv",
       2,
       "pmbc: error: --record-inputs 'dir/../a.csv' is the same file as --out 'a.csv'"},
      {"run: two outputs that are one file by a hard link",
       [](const ScratchDir& dir) {
         test::WriteText(dir / "a.csv", "keep\n");
         fs::create_hard_link(dir / "a.csv", dir / "b.csv");
       },
       "run --duration 2 --out a.csv --summary b.csv",
       2,
       "pmbc: error: --summary 'b.csv' is the same file as --out 'a.csv'"},
      {"run: an output that is a folder",
       Folder,
       "run --duration 2 --out dir",
       2,
       "pmbc: error: --out 'dir' is a folder"},
      {"run: the scenario file as the output",
       [](const ScratchDir& dir) { test::WriteText(dir / "s.toml", "[run]\nduration_s = 2.0\n"); },
       "run --scenario s.toml --summary s.toml",
       2,
       "pmbc: error: --summary 's.toml' is the same file as the input --scenario 's.toml'"},
      {"run: a folder as the scenario",
       Folder,
       "run --scenario dir --duration 2 --out a.csv",
       2,
       "pmbc: error: --scenario 'dir' is a folder"},
  };
}

// A device is written in place; one that cannot be written is the work failing, exit 1.
std::vector<SafetyCase> DeviceCases() {
  return {
      {"run: --out /dev/null is valid", nullptr, "run --duration 2 --out /dev/null", 0, ""},
      {"run: --out /dev/full fails writing",
       nullptr,
       "run --duration 2 --out /dev/full --summary s.json",
       1,
       "pmbc: failed: writing --out '/dev/full' failed"},
      {"replay: --out /dev/full fails writing",
       RecordedRun,
       "replay in.csv --out /dev/full",
       1,
       "pmbc: failed: writing --out '/dev/full' failed"},
      {"estimate: --curve /dev/full fails writing",
       RecordedRun,
       "estimate --in run.csv --out e.csv --curve /dev/full",
       1,
       "pmbc: failed: writing --curve '/dev/full' failed"},
  };
}

std::vector<SafetyCase> ReplayCases() {
  return {
      {"replay: the input as the output",
       RecordedRun,
       "replay in.csv --out in.csv",
       2,
       "pmbc: error: --out 'in.csv' is the same file as the input inputs 'in.csv'"},
      {"replay: the input as the summary, by another name",
       RecordedRun,
       "replay in.csv --out st.csv --summary ./in.csv",
       2,
       "pmbc: error: --summary './in.csv' is the same file as the input inputs 'in.csv'"},
      {"replay: the second output's folder does not exist",
       RecordedRun,
       "replay in.csv --out st.csv --summary nodir/s.json",
       2,
       "pmbc: error: --summary 'nodir/s.json': the folder 'nodir' does not exist"},
      {"replay: --out equal to --summary",
       RecordedRun,
       "replay in.csv --out x --summary x",
       2,
       "pmbc: error: --summary 'x' is the same file as --out 'x'"},
      {"replay: an output that is a folder",
       [](const ScratchDir& dir) {
         RecordedRun(dir);
         Folder(dir);
       },
       "replay in.csv --out dir",
       2,
       "pmbc: error: --out 'dir' is a folder"},
      {"replay: a folder as the input",
       Folder,
       "replay dir --out st.csv",
       2,
       "pmbc: error: inputs 'dir' is a folder"},
  };
}

std::vector<SafetyCase> EstimateCases() {
  return {
      {"estimate: --out equal to --in",
       RecordedRun,
       "estimate --in run.csv --out run.csv",
       2,
       "pmbc: error: --out 'run.csv' is the same file as the input --in 'run.csv'"},
      {"estimate: --curve equal to --in",
       RecordedRun,
       "estimate --in run.csv --out e.csv --curve run.csv",
       2,
       "pmbc: error: --curve 'run.csv' is the same file as the input --in 'run.csv'"},
      {"estimate: the second output's folder does not exist",
       RecordedRun,
       "estimate --in run.csv --out e.csv --curve nodir/c.csv",
       2,
       "pmbc: error: --curve 'nodir/c.csv': the folder 'nodir' does not exist"},
      {"estimate: --out equal to --curve",
       RecordedRun,
       "estimate --in run.csv --out e.csv --curve e.csv",
       2,
       "pmbc: error: --curve 'e.csv' is the same file as --out 'e.csv'"},
      {"estimate: an output that is a folder",
       [](const ScratchDir& dir) {
         RecordedRun(dir);
         Folder(dir);
       },
       "estimate --in run.csv --out dir",
       2,
       "pmbc: error: --out 'dir' is a folder"},
      {"estimate: a folder as the input",
       Folder,
       "estimate --in dir --out e.csv",
       2,
       "pmbc: error: --in 'dir' is a folder"},
  };
}

TEST(DataSafetyRun, EveryBadOutputPathOfRunExitsTwoAndChangesNoFile) {
  for (const SafetyCase& c : RunCases()) test::RunSafetyCase(c);
}

TEST(DataSafetyRun, EveryBadOutputPathOfReplayExitsTwoAndChangesNoFile) {
  for (const SafetyCase& c : ReplayCases()) test::RunSafetyCase(c);
}

TEST(DataSafetyRun, EveryBadOutputPathOfEstimateExitsTwoAndChangesNoFile) {
  for (const SafetyCase& c : EstimateCases()) test::RunSafetyCase(c);
}

TEST(DataSafetyRun, ADeviceIsWrittenInPlaceAndAFailedWriteExitsOne) {
  for (const SafetyCase& c : DeviceCases()) test::RunSafetyCase(c);
}

// Standard output that cannot be written (here /dev/full) is a failed run, exit 1.
TEST(DataSafetyRun, AFullStandardOutputExitsOne) {
  ScratchDir dir;
  const test::RunResult r = test::RunInWork(
      dir, "sh -c \"'" PMBC_EXE "' run --duration 2 --out /dev/stdout >/dev/full\"");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(test::Contains(r.err, "pmbc: failed: "));
  EXPECT_EQ(dir.WorkEntries(), std::vector<std::string>{});
}

// The first temporary output under `work` that holds at least one row, or an empty path.
fs::path GrowingTemporary(const fs::path& work) {
  for (const auto& e : fs::directory_iterator(work)) {
    const std::string name = e.path().filename().string();
    std::error_code ec;
    if (name.find(".tmp.") != std::string::npos && fs::file_size(e.path(), ec) > 4096) {
      return e.path();
    }
  }
  return {};
}

// A long run (1e6 s, about 5 million passes) is stopped by a signal once its CSV has begun to
// stream into the temporary: it exits 128 + signal, and leaves no output and no temporary.
TEST(DataSafetyRun, ASignalStopsAStreamingRunAndLeavesNoFile) {
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig == SIGINT ? "SIGINT" : "SIGTERM");
    ScratchDir dir;
    const std::string line = "cd '" + dir.work().string() +
                             "' && exec '" PMBC_EXE
                             "' run --duration 1e6 --out a.csv --summary s.json "
                             "--record-inputs in.csv >/dev/null 2>'" +
                             (dir.root() / "err.txt").string() + "'";
    const char* argv[] = {"/bin/sh", "-c", line.c_str(), nullptr};
    pid_t pid = 0;
    ASSERT_EQ(::posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ),
              0);
    // Rows reach the temporary while the run goes on (streamed, not held to the end).
    fs::path tmp;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (tmp.empty() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      tmp = GrowingTemporary(dir.work());
    }
    EXPECT_FALSE(tmp.empty()) << "no temporary output grew within 60 s";
    ASSERT_EQ(::kill(pid, sig), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "ended by a signal, not by its handler";
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    EXPECT_TRUE(test::Contains(test::ReadText(dir.root() / "err.txt"), "pmbc: interrupted by"));
    EXPECT_EQ(dir.WorkEntries(), std::vector<std::string>{});
  }
}

// The set point in force at every pass: the scenario's, or the flag's that overrides it.
TEST(DataSafetyRun, TheRunCsvsSetPointColumnFollowsTheScenariosSetPoint) {
  ScratchDir dir;
  const std::string scenario =
      (fs::path(PMBC_SOURCE_DIR) / "scenarios" / "setpoint-5-step.toml").string();
  const struct {
    std::string args, expected;
  } cases[] = {{"", "7"}, {"--scenario '" + scenario + "'", "5"}, {"--setpoint 6.5", "6.5"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    ASSERT_EQ(RunPmbc(dir, "run --duration 10 --out a.csv " + c.args).exit_code, 0);
    const test::CsvText t = ReadCsvText(dir / "a.csv");
    ASSERT_GE(t.header.size(), 2u);
    EXPECT_EQ(t.header[0], "time_s");
    EXPECT_EQ(t.header[1], "set_point");
    ASSERT_EQ(t.rows.size(), 49u);  // round(10 / 0.2) - 1 passes
    for (const auto& row : t.rows) ASSERT_EQ(row[t.Col("set_point")], c.expected);
  }
  // pmbc estimate reads a run CSV with the column.
  ASSERT_EQ(RunPmbc(dir, "estimate --in a.csv --out e.csv").exit_code, 0);
}

}  // namespace
}  // namespace pmbc::app
