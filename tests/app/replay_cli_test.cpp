// `pmbc run --record-inputs` and `pmbc replay`, through the binary: the round trip, the
// states CSV's shape, and every bad input (exit 2, a message naming the place, no file).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "test_util/test_util.hpp"

namespace pmbc::app {
using namespace pmbc::test;  // the scratch folder and RunPmbc
namespace {

namespace fs = std::filesystem;

// A fresh scratch folder per test (test_util/test_util.hpp), removed at the end.
class ReplayCli : public ::testing::Test {
 protected:
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // Runs `pmbc <args>`; returns the exit code; stderr in err_.
  int Pmbc(const std::string& args) {
    const RunResult r = RunPmbc(dir_, args);
    err_ = r.err;
    return r.exit_code;
  }

  void Write(const std::string& name, const std::string& text) { WriteText(dir_ / name, text); }

  ScratchDir dir_;
  std::string err_;
};

// The largest |a - b| of a column present in both files, row by row [column's unit].
double MaxColumnDiff(const CsvText& a, const CsvText& b, const std::string& col) {
  const std::size_t ia = a.Col(col), ib = b.Col(col);
  double worst = 0.0;
  for (std::size_t r = 0; r < a.rows.size() && r < b.rows.size(); ++r) {
    worst = std::max(worst, std::abs(std::stod(a.rows[r][ia]) - std::stod(b.rows[r][ib])));
  }
  return worst;
}

// SPEC/issue 5: replay --engine exact of a closed loop run with the exact engine gives back
// its pH to 1e-12. (It is in fact bit for bit: the same engine, the same doubles.)
constexpr double kRoundTripPhTol = 1e-12;

TEST_F(ReplayCli, ExactRunReplayedThroughTheExactEngineGivesBackItsPh) {
  ASSERT_EQ(
      Pmbc("run --engine exact --out " + Path("run.csv") + " --record-inputs " + Path("in.csv")), 0)
      << err_;
  ASSERT_EQ(Pmbc("replay " + Path("in.csv") + " --engine exact --out " + Path("st.csv")), 0)
      << err_;
  const CsvText run = ReadCsvText(Path("run.csv"));
  const CsvText st = ReadCsvText(Path("st.csv"));
  ASSERT_EQ(run.rows.size(), 8999u);
  ASSERT_EQ(st.rows.size(), run.rows.size());
  for (const char* col : {"ph_in", "ph_mid", "ph_out", "t_mid_k", "t_out_k"}) {
    EXPECT_LE(MaxColumnDiff(run, st, col), kRoundTripPhTol) << col;
  }
  // The same time_s text on every row.
  for (std::size_t r = 0; r < run.rows.size(); ++r) {
    ASSERT_EQ(run.rows[r][run.Col("time_s")], st.rows[r][st.Col("time_s")]) << "row " << r;
  }
}

TEST_F(ReplayCli, ThesisRunReplayedThroughTheThesisEngineGivesBackItsPh) {
  ASSERT_EQ(Pmbc("run --scenario ramp --seed 137 --out " + Path("run.csv") + " --record-inputs " +
                 Path("in.csv")),
            0)
      << err_;
  ASSERT_EQ(Pmbc("replay " + Path("in.csv") + " --engine thesis --out " + Path("st.csv")), 0)
      << err_;
  const CsvText run = ReadCsvText(Path("run.csv"));
  const CsvText st = ReadCsvText(Path("st.csv"));
  ASSERT_EQ(st.rows.size(), run.rows.size());
  for (const char* col : {"ph_in", "ph_mid", "ph_out"}) {
    EXPECT_EQ(MaxColumnDiff(run, st, col), 0.0) << col;
  }
}

TEST_F(ReplayCli, StatesCsvHasTheRunCsvsTimeAndColumnNamesAndNoInitialRow) {
  ASSERT_EQ(Pmbc("run --duration 10 --record-inputs " + Path("in.csv")), 0) << err_;
  ASSERT_EQ(Pmbc("replay " + Path("in.csv") + " --engine exact --out " + Path("st.csv")), 0)
      << err_;
  const CsvText st = ReadCsvText(Path("st.csv"));
  const std::vector<std::string> expected = {"time_s",
                                             "ph_in",
                                             "ph_mid",
                                             "ph_out",
                                             "weak_acid_mid",
                                             "strong_acid_mid",
                                             "salt_mid",
                                             "base_mid",
                                             "t_mid_k",
                                             "weak_acid_out",
                                             "strong_acid_out",
                                             "salt_out",
                                             "base_out",
                                             "t_out_k"};
  EXPECT_EQ(st.header, expected);
  ASSERT_EQ(st.rows.size(), 49u);  // round(10 / 0.2) - 1 passes
  EXPECT_EQ(st.rows.front()[0], "0");
  EXPECT_EQ(st.rows.back()[0], "9.600000000000001");  // 48 * 0.2, as the run CSV writes it
}

TEST_F(ReplayCli, EveryScenarioRunsAndReplaysWithTheExactEngine) {
  for (const char* scenario : {"regulatory", "step", "ramp"}) {
    const std::string s = scenario;
    ASSERT_EQ(Pmbc("run --engine exact --scenario " + s + " --out " + Path(s + ".csv") +
                   " --record-inputs " + Path(s + "_in.csv")),
              0)
        << s << ": " << err_;
    ASSERT_EQ(
        Pmbc("replay " + Path(s + "_in.csv") + " --engine exact --out " + Path(s + "_st.csv")), 0)
        << s << ": " << err_;
    const CsvText run = ReadCsvText(Path(s + ".csv"));
    const CsvText st = ReadCsvText(Path(s + "_st.csv"));
    ASSERT_EQ(st.rows.size(), run.rows.size()) << s;
    EXPECT_LE(MaxColumnDiff(run, st, "ph_out"), kRoundTripPhTol) << s;
  }
}

TEST_F(ReplayCli, SubstepsBringTheThesisEngineCloserToTheExactEngine) {
  ASSERT_EQ(Pmbc("run --duration 300 --record-inputs " + Path("in.csv")), 0) << err_;
  ASSERT_EQ(Pmbc("replay " + Path("in.csv") + " --engine exact --out " + Path("ex.csv")), 0)
      << err_;
  ASSERT_EQ(Pmbc("replay " + Path("in.csv") + " --engine thesis --out " + Path("t1.csv")), 0)
      << err_;
  ASSERT_EQ(Pmbc("replay " + Path("in.csv") + " --engine thesis --substeps 100 --out " +
                 Path("t100.csv")),
            0)
      << err_;
  const CsvText ex = ReadCsvText(Path("ex.csv")), t1 = ReadCsvText(Path("t1.csv")),
                t100 = ReadCsvText(Path("t100.csv"));
  // First order: 100 substeps cut the invariants' error about 100-fold; at least 30.
  constexpr double kMinImprovement = 30.0;
  for (const char* col : {"weak_acid_out", "base_out", "base_mid"}) {
    EXPECT_GE(MaxColumnDiff(t1, ex, col), kMinImprovement * MaxColumnDiff(t100, ex, col)) << col;
  }
}

// ----------------------------------------------------------------------------------------
// Bad inputs: exit 2, one line naming the file, line and column (or the flag), no output file.

constexpr const char* kHeader =
    "time_s,af_lpm,bf1_lpm,bf2_lpm,weak_acid_in,strong_acid_in,salt_in,dg_in,t_in_k\n";
constexpr const char* kRow0 = "0,2,0.666,0.444,0.05,0.0055,0.005,5000,298\n";
constexpr const char* kRow1 = "0.2,2,0.666,0.444,0.05,0.0055,0.005,5000,298\n";

TEST_F(ReplayCli, AMinimalHandWrittenFileReplaysWithTheThesisPlant) {
  // The CSV dialect of docs/cli.md: spaces around cells, CRLF and blank lines are taken.
  Write("in.csv",
        std::string(kHeader) + kRow0 + "\n" + " 0.2, 2,0.666,0.444,0.05,0.0055,0.005,5000,298\r\n");
  ASSERT_EQ(Pmbc("replay " + Path("in.csv") + " --engine exact --out " + Path("st.csv")), 0)
      << err_;
  EXPECT_EQ(ReadCsvText(Path("st.csv")).rows.size(), 2u);
}

// `n` consecutive passes from t = 0, 0.2 s apart (the thesis's dt), one a line.
std::string LongRows(int n) {
  std::string rows;
  for (int i = 0; i < n; ++i) {
    rows += std::to_string(0.2 * i) + ",2,0.666,0.444,0.05,0.0055,0.005,5000,298\n";
  }
  return rows;
}

struct BadCase {
  const char* name;
  std::string text;
  std::string expect_in_message;
};

TEST_F(ReplayCli, EveryBadInputsFileExitsTwoNamingTheLineAndColumnAndWritesNothing) {
  const std::vector<BadCase> cases = {
      {"empty", "", "in.csv: the file is empty"},
      {"unknown column",
       "time_s,af_lmp\n",
       "in.csv line 1, column 'af_lmp': unknown column (cell 2 of the header)"},
      {"missing column",
       "time_s,af_lpm\n0,2\n",
       "in.csv line 1, column 'bf1_lpm': missing from the header"},
      {"no rows", kHeader, "in.csv line 2: no data rows"},
      {"bad number",
       std::string(kHeader) + kRow0 + "0.2,2,0.666,x,0.05,0.0055,0.005,5000,298\n",
       "in.csv line 3, column 'bf2_lpm': \"x\" is not a number"},
      {"nan",
       std::string(kHeader) + "0,2,0.666,0.444,nan,0.0055,0.005,5000,298\n",
       "in.csv line 2, column 'weak_acid_in': \"nan\" is not a finite number"},
      {"negative flow",
       std::string(kHeader) + "0,-2,0.666,0.444,0.05,0.0055,0.005,5000,298\n",
       "in.csv line 2, column 'af_lpm': -2 L/min must be >= 0"},
      {"field count",
       std::string(kHeader) + "0,2,0.666\n",
       "in.csv line 2, column 'bf2_lpm': missing cell; the row has 3 cells"},
      {"time gap",
       std::string(kHeader) + kRow0 + "0.4,2,0.666,0.444,0.05,0.0055,0.005,5000,298\n",
       "in.csv line 3, column 'time_s': 0.4 s is not the first row's time plus 1 x dt_s"},
      {"plant changes",
       "time_s,af_lpm,bf1_lpm,bf2_lpm,weak_acid_in,strong_acid_in,salt_in,dg_in,t_in_k,"
       "mixer_volume_l\n0,2,0.666,0.444,0.05,0.0055,0.005,5000,298,0.02\n"
       "0.2,2,0.666,0.444,0.05,0.0055,0.005,5000,298,0.0221\n",
       "in.csv line 3, column 'mixer_volume_l': 0.0221 differs from the first row's 0.02"},
      {"blender flag",
       std::string(kHeader).replace(std::string(kHeader).size() - 1, 1, ",blender\n") +
           "0,2,0.666,0.444,0.05,0.0055,0.005,5000,298,2\n",
       "in.csv line 2, column 'blender': 2 must be 0 (no blender) or 1"},
      {"repeated column",
       "time_s,af_lpm,time_s\n",
       "in.csv line 1, column 'time_s': the name appears twice"},
      // The rows are read twice, checked then replayed: a bad last row of a long file is
      // found before any pass, and a problem of the CSV's form is reported before one of
      // the contents, wherever each is (as when the file was read whole).
      {"bad last row",
       std::string(kHeader) + LongRows(2000) + "400,2,0.666,0.444,0.05,0.0055,0.005,5000,-1\n",
       "in.csv line 2002, column 't_in_k': -1 K must be > 0"},
      {"form before contents",
       std::string(kHeader) + "0,-2,0.666,0.444,0.05,0.0055,0.005,5000,298\n" + LongRows(50) +
           "0.2,2\n",
       "in.csv line 53, column 'bf1_lpm': missing cell"},
  };
  for (const BadCase& c : cases) {
    Write("in.csv", c.text);
    EXPECT_EQ(Pmbc("replay " + Path("in.csv") + " --engine exact --out " + Path("st.csv")), 2)
        << c.name;
    EXPECT_NE(err_.find(c.expect_in_message), std::string::npos)
        << c.name << ": got '" << err_ << "'";
    EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << c.name << ": " << err_;
    EXPECT_FALSE(fs::exists(Path("st.csv"))) << c.name;
  }
}

TEST_F(ReplayCli, BadFlagsAndPathsExitTwoAndWriteNothing) {
  Write("in.csv", std::string(kHeader) + kRow0);
  const std::map<std::string, std::string> cases = {
      {"replay " + Path("nope.csv") + " --out " + Path("st.csv"), "cannot open for reading"},
      {"replay " + Path("in.csv") + " --engine idas --out " + Path("st.csv"), "--engine"},
      {"replay " + Path("in.csv") + " --engine exact --substeps 10 --out " + Path("st.csv"),
       "--substeps"},
      {"replay " + Path("in.csv") + " --engine thesis --substeps 0 --out " + Path("st.csv"),
       "--substeps"},
      {"replay " + Path("in.csv") + " --engine thesis --substeps x --out " + Path("st.csv"),
       "--substeps"},
      {"replay " + Path("in.csv") + " --out " + Path("no/such/dir/st.csv"), "does not exist"},
      {"replay " + Path("in.csv"), "--out"},
      {"run --record-inputs " + Path("no/such/dir/in.csv"), "does not exist"},
  };
  for (const auto& [args, message] : cases) {
    EXPECT_EQ(Pmbc(args), 2) << args;
    EXPECT_NE(err_.find(message), std::string::npos) << args << ": got '" << err_ << "'";
    EXPECT_FALSE(fs::exists(Path("st.csv"))) << args;
  }
}

}  // namespace
}  // namespace pmbc::app
