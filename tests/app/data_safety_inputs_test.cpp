// The data-safety table, inputs (issue 19, item 3): every numeric key and flag has a finite
// range and a message naming the flag or file:line:column and key; CLI11's own parse errors,
// an unknown subcommand and none at all are "pmbc: error: ..." with exit code 2; a folder or
// a FIFO given as a scenario or a study is refused; a bad golden file of batch --compare is
// refused before any case runs, with no results db created. Each row: exit code 2, the first
// words of the message, and no file created, changed or left behind.
#include <sys/stat.h>

#include <string>
#include <vector>

#include "data_safety_test_util.hpp"

namespace pmbc::test {
namespace {

std::function<void(const ScratchDir&)> File(const std::string& name, const std::string& text) {
  return [name, text](const ScratchDir& dir) { WriteText(dir / name, text); };
}

std::function<void(const ScratchDir&)> Fifo(const std::string& name) {
  return [name](const ScratchDir& dir) {
    ASSERT_EQ(::mkfifo((dir / name).c_str(), 0600), 0) << "mkfifo " << name;
  };
}

// A two-case study (k2 0.014 and 0.04, seed 747) of 2 s runs.
constexpr const char* kStudy = R"([study]
name = "tiny"
base = "regulatory"
seeds = [747]
[set]
run.duration_s = 2.0
[[axis]]
key = "controller.k2_base"
name = "k2"
values = [0.014, 0.04]
)";

constexpr const char* kGoldenHeader =
    "case_id,case_index,k2,seed_index,seed,rng,status,iae,error\n";

// The study file and a golden file `golden` beside it.
std::function<void(const ScratchDir&)> StudyAndGolden(const std::string& golden) {
  return [golden](const ScratchDir& dir) {
    WriteText(dir / "tiny.toml", kStudy);
    WriteText(dir / "golden.csv", golden);
  };
}

const std::vector<SafetyCase>& Cases() {
  static const std::vector<SafetyCase> cases = {
      // Ranges: no infinity anywhere, every message naming the flag or file:line:column and key.
      {"--k2 inf",
       {},
       "run --k2 inf --out run.csv --summary s.json",
       2,
       "pmbc: error: --k2: key 'controller.k2_base': inf 1/s is outside 0 to 10 1/s"},
      {"--k2 -inf",
       {},
       "run --k2 -inf --out run.csv",
       2,
       "pmbc: error: --k2: key 'controller.k2_base': -inf 1/s is outside 0 to 10 1/s"},
      {"--k2 nan",
       {},
       "run --k2 nan --out run.csv",
       2,
       "pmbc: error: --k2: key 'controller.k2_base': nan 1/s is outside"},
      {"--weights with an inf",
       {},
       "run --weights 1,inf,1 --out run.csv",
       2,
       "pmbc: error: --weights: key 'estimator.weights': inf is outside 0 to 1e+06"},
      {"--ida-max-step inf",
       {},
       "run --engine ida --ida-max-step inf --out run.csv",
       2,
       "pmbc: error: --ida-max-step: key 'ida.max_step_s': inf s is outside 1e-12 to 1e+06 s"},
      {"scenario file: k2_base = inf",
       File("s.toml", "[controller]\nk2_base = inf\n"),
       "run --scenario s.toml --out run.csv",
       2,
       "pmbc: error: s.toml:2:11: key 'controller.k2_base': inf 1/s is outside 0 to 10 1/s"},
      {"scenario file: k1_slope = -inf",
       File("s.toml", "[controller]\nk1_slope = -inf\n"),
       "run --scenario s.toml --out run.csv",
       2,
       "pmbc: error: s.toml:2:12: key 'controller.k1_slope': -inf 1/pH is outside -10 to 10"},
      {"scenario file: b2_flow = inf",
       File("s.toml", "[disturbances]\nb2_flow = inf\n"),
       "run --scenario s.toml --out run.csv",
       2,
       "pmbc: error: s.toml:2:11: key 'disturbances.b2_flow': inf L/min is outside 0 to 100 "
       "L/min"},
      {"scenario file: b2_temperature = inf",
       File("s.toml", "[disturbances]\nb2_temperature = inf\n"),
       "run --scenario s.toml --out run.csv",
       2,
       "pmbc: error: s.toml:2:18: key 'disturbances.b2_temperature': inf K is outside 0 to 200 K"},
      {"scenario file: initial_dgf far below the range (NON_FINITE_SETPOINT before)",
       File("s.toml", "[controller]\ninitial_dgf = -1e6\n"),
       "run --scenario s.toml --out run.csv --summary s.json",
       2,
       "pmbc: error: s.toml:2:15: key 'controller.initial_dgf': -1e+06 cal/mol is outside 0 "
       "to 1e+05 cal/mol"},
      {"scenario file: pi.ti_s = inf",
       File("s.toml", "[pi]\nti_s = inf\n"),
       "run --scenario s.toml --controller pi --out run.csv",
       2,
       "pmbc: error: s.toml:2:8: key 'pi.ti_s': inf s is outside 1e-09 to 1e+06 s"},
      {"study file: an axis value inf",
       File("s.toml",
            "[study]\nname = \"x\"\nbase = \"step\"\nseeds = [747]\n[[axis]]\nkey = "
            "\"disturbances.b2_salt\"\nvalues = [inf]\n"),
       "batch s.toml --db r.db",
       2,
       "pmbc: error: s.toml:7:11: key 'disturbances.b2_salt': inf mol/L is outside 0 to 10"},
      {"titrate --weak-acid above the levels' range",
       {},
       "titrate --weak-acid 20 --out t.csv",
       2,
       "pmbc: error: --weak-acid: 20 mol/L is outside 0 to 10 mol/L"},
      {"titrate --dg beyond pKa 73",
       {},
       "titrate --dg 1e6 --out t.csv",
       2,
       "pmbc: error: --dg: 1e+06 cal/mol is outside -1e+05 to 1e+05 cal/mol"},
      {"titrate --temperature far off even with --allow-extrapolation",
       {},
       "titrate --temperature 5000 --allow-extrapolation --out t.csv",
       2,
       "pmbc: error: --temperature: 5000 K is outside 200 to 400 K"},
      {"estimator-study --wastewater-flow above 100 L/min",
       {},
       "estimator-study --mode identifiability --wastewater-flow 1e9 --out e.csv",
       2,
       "pmbc: error: --wastewater-flow: 1e+09 L/min is above 100 L/min"},
      {"estimate --ph-sd inf",
       File("in.csv", "time_s\n0\n"),
       "estimate --in in.csv --out e.csv --ph-sd inf",
       2,
       "pmbc: error: --ph-sd: \"inf\" is not a finite number"},
      // CLI11's own errors: pmbc's prefix, exit code 2.
      {"unknown flag",
       {},
       "run --bogus --out run.csv",
       2,
       "pmbc: error: The following argument was not expected: --bogus"},
      {"too many values",
       {},
       "run --seed 1 2 --out run.csv",
       2,
       "pmbc: error: The following argument was not expected: 2"},
      {"missing value", {}, "run --out run.csv --k2", 2, "pmbc: error: --k2: 1 required"},
      {"a number CLI11 converts",
       File("tiny.toml", kStudy),
       "batch tiny.toml --db r.db --jobs many",
       2,
       "pmbc: error: Could not convert: --jobs = many"},
      {"a choice CLI11 checks",
       File("in.csv", "time_s\n0\n"),
       "estimate --in in.csv --out e.csv --estimator newton",
       2,
       "pmbc: error: --estimator: newton not in"},
      {"a required argument missing", {}, "batch --db r.db", 2, "pmbc: error: study is required"},
      {"unknown subcommand",
       {},
       "frobnicate --out x.csv",
       2,
       "pmbc: error: unknown subcommand 'frobnicate'; the subcommands are: speciate, titrate, "
       "run, "},
      {"no subcommand", {}, "", 2, "pmbc: error: no subcommand given; the subcommands are: "},
      // Inputs that are not regular files.
      {"--scenario a folder",
       [](const ScratchDir& dir) { std::filesystem::create_directory(dir / "scen"); },
       "run --scenario scen --out run.csv --summary s.json",
       2,
       "pmbc: error: --scenario 'scen' is a folder; give a file"},
      {"--scenario the working folder",
       {},
       "run --scenario . --out run.csv",
       2,
       "pmbc: error: --scenario '.' is a folder; give a file"},
      {"--scenario a FIFO",
       Fifo("f.toml"),
       "run --scenario f.toml --out run.csv",
       2,
       "pmbc: error: --scenario 'f.toml' is not a regular file"},
      {"a FIFO as the study",
       Fifo("s.toml"),
       "batch s.toml --db r.db",
       2,
       "pmbc: error: study 's.toml' is not a regular file"},
      // The golden file of --compare: checked before the db is opened or a case runs.
      {"--compare: a malformed measure cell",
       StudyAndGolden(std::string(kGoldenHeader) + "a,0,0.014,0,747,qbasic,ok,abc,\n"),
       "batch tiny.toml --db r.db --compare golden.csv",
       2,
       "pmbc: error: golden.csv line 2, column 'iae': \"abc\" is not a number"},
      {"--compare: no measure columns",
       StudyAndGolden("case_id,k2,seed\na,0.014,747\n"),
       "batch tiny.toml --db r.db --compare golden.csv",
       2,
       "pmbc: error: golden.csv line 1: no measure columns"},
      {"--compare: the axis column missing",
       StudyAndGolden("case_id,seed,iae\na,747,0.5\n"),
       "batch tiny.toml --db r.db --compare golden.csv",
       2,
       "pmbc: error: golden.csv line 1, column 'k2': missing from the header"},
      {"--compare: a bad status",
       StudyAndGolden(std::string(kGoldenHeader) + "a,0,0.014,0,747,qbasic,fine,0.5,\n"),
       "batch tiny.toml --db r.db --compare golden.csv",
       2,
       "pmbc: error: golden.csv line 2, column 'status': \"fine\" is neither ok nor failed"},
      {"--compare: a case twice",
       StudyAndGolden(std::string(kGoldenHeader) + "a,0,0.014,0,747,qbasic,ok,0.5,\n" +
                      "a,0,0.014,0,747,qbasic,ok,0.5,\n"),
       "batch tiny.toml --db r.db --compare golden.csv",
       2,
       "pmbc: error: golden.csv line 3: the case k2=0.014 seed=747 appears twice"},
      {"--compare: another study's golden file",
       StudyAndGolden(std::string(kGoldenHeader) + "a,0,0.07,0,3117,qbasic,ok,0.5,\n"),
       "batch tiny.toml --db r.db --compare golden.csv",
       2,
       "pmbc: error: golden.csv: none of its 1 cases is a case of study 'tiny'"},
      {"--compare: a bad golden file beside an existing db, which is left as it was",
       [](const ScratchDir& dir) {
         WriteText(dir / "tiny.toml", kStudy);
         ASSERT_EQ(RunPmbc(dir, "batch tiny.toml --db r.db").exit_code, 0);
         WriteText(dir / "golden.csv",
                   std::string(kGoldenHeader) + "a,0,0.014,0,747,qbasic,ok,x,\n");
       },
       "batch tiny.toml --db r.db --compare golden.csv",
       2,
       "pmbc: error: golden.csv line 2, column 'iae': \"x\" is not a number"},
      {"--compare: a folder",
       [](const ScratchDir& dir) {
         WriteText(dir / "tiny.toml", kStudy);
         std::filesystem::create_directory(dir / "golden");
       },
       "batch tiny.toml --db r.db --compare golden",
       2,
       "pmbc: error: --compare 'golden' is a folder; give a file"},
  };
  return cases;
}

class DataSafetyInputs : public ::testing::TestWithParam<SafetyCase> {};

TEST_P(DataSafetyInputs, RefusedWithExitTwoAndNoFileTouched) { RunSafetyCase(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Table,
                         DataSafetyInputs,
                         ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<SafetyCase>& info) {
                           return "Case" + std::to_string(info.index);
                         });

}  // namespace
}  // namespace pmbc::test
