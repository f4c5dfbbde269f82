// `pmbc estimator-study` through the binary: each mode writes its CSV and a Markdown
// summary, the same seed gives the same bytes, replay on a thesis run refits the run's own
// model at every instant, and bad flags exit 2 with no file written.

#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

#include "test_util/test_util.hpp"

namespace pmbc::app {
using namespace pmbc::test;  // the scratch folder and RunPmbc
namespace {

TEST(EstimatorStudyCli, MonteCarloIsSeededAndReproducible) {
  ScratchDir dir;
  const std::string args = "estimator-study --mode monte-carlo --replicates 40 --out ";
  const RunResult a = RunPmbc(dir, args + "a.csv --fits-out fa.csv --seed 5");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const RunResult b = RunPmbc(dir, args + "b.csv --fits-out fb.csv --seed 5");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const RunResult c = RunPmbc(dir, args + "c.csv --seed 6");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(ReadText(dir / "a.csv"), ReadText(dir / "b.csv"));
  EXPECT_EQ(ReadText(dir / "fa.csv"), ReadText(dir / "fb.csv"));
  EXPECT_NE(ReadText(dir / "a.csv"), ReadText(dir / "c.csv"));
  // The summaries differ only in the last line, which names the files.
  const std::vector<std::string> la = SplitLines(a.out), lb = SplitLines(b.out);
  ASSERT_EQ(la.size(), lb.size());
  for (std::size_t i = 0; i + 1 < la.size(); ++i) EXPECT_EQ(la[i], lb[i]);
  // 3 forms x 3 weight sets x (Af, dGf, BF_sp, joint) + header; 40 x 9 fits + header.
  EXPECT_EQ(SplitLines(ReadText(dir / "a.csv")).size(), 37u);
  EXPECT_EQ(SplitLines(ReadText(dir / "fa.csv")).size(), 361u);
  EXPECT_TRUE(Contains(a.out, "### dGf [cal/mol]"));
  EXPECT_TRUE(Contains(a.out, "| ph | 0.1/0.4/0.5 | 40 |"));
  EXPECT_TRUE(Contains(SplitLines(ReadText(dir / "a.csv"))[0],
                       "form,weights,quantity,reference,reference_status,n,fits"));
}

TEST(EstimatorStudyCli, IdentifiabilityMapsTheGrid) {
  ScratchDir dir;
  const RunResult r = RunPmbc(dir,
                              "estimator-study --mode identifiability --mid-ph 2.5,4 "
                              "--out-ph 3:7:4 --weight-sets 1/1/1 --out id.csv --summary id.md");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = SplitLines(ReadText(dir / "id.csv"));
  ASSERT_EQ(lines.size(), 5u);  // 2 x 2 cells
  EXPECT_TRUE(Contains(r.out, "identifiable at 2 of 3 reachable positions"));
  EXPECT_TRUE(Contains(r.out, "| 3 | open | - |"));
  EXPECT_EQ(ReadText(dir / "id.md"), r.out);
}

TEST(EstimatorStudyCli, ReplayOfAThesisRunRefitsItsModelAtEveryInstant) {
  ScratchDir dir;
  ASSERT_EQ(RunPmbc(dir, "run --duration 100 --out run.csv").exit_code, 0);
  const RunResult r = RunPmbc(dir,
                              "estimator-study --mode replay --run run.csv --out rp.csv "
                              "--forms thesis,ph --weight-sets 0.333333/0.333333/0.333333");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The thesis row says N of N: the refit is bit for bit the run's af_fict and dg_fict.
  const std::vector<std::string> lines = SplitLines(r.out);
  bool found = false;
  for (const std::string& l : lines) {
    if (l.rfind("| thesis |", 0) != 0) continue;
    found = true;
    const std::size_t of = l.rfind(" of ");
    ASSERT_NE(of, std::string::npos);
    const std::size_t start = l.rfind("| ", of) + 2;
    const std::string n = l.substr(start, of - start);
    const std::string m = l.substr(of + 4, l.find(' ', of + 4) - of - 4);
    EXPECT_EQ(n, m) << l;
    EXPECT_NE(n, "0") << l;
  }
  EXPECT_TRUE(found) << r.out;
  EXPECT_TRUE(Contains(ReadText(dir / "rp.csv"), "time_s,form,weights,out_of_step_ph"));
}

struct BadFlags {
  std::string name;
  std::string args;
  std::string message;
};

void PrintTo(const BadFlags& c, std::ostream* os) { *os << c.name; }

class EstimatorStudyBadFlags : public ::testing::TestWithParam<BadFlags> {};

TEST_P(EstimatorStudyBadFlags, ExitTwoAndWriteNothing) {
  const BadFlags& c = GetParam();
  ScratchDir dir;
  WriteText(dir / "notrun.csv", "a,b\n1,2\n");
  const RunResult r = RunPmbc(dir, "estimator-study --out s.csv " + c.args);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(Contains(r.err, c.message));
  EXPECT_FALSE(std::filesystem::exists(dir / "s.csv"));
}

INSTANTIATE_TEST_SUITE_P(
    Flags,
    EstimatorStudyBadFlags,
    ::testing::Values(
        BadFlags{"UnknownMode", "--mode bootstrap", "--mode"},
        BadFlags{
            "OneReplicate", "--replicates 1", "--replicates: \"1\" is not a whole number from 2"},
        BadFlags{"NegativeSeed", "--seed -3", "--seed: \"-3\" is not a whole number"},
        BadFlags{"UnknownNoise",
                 "--noise gauss",
                 "unknown noise 'gauss'; choose rhinehart or box-muller"},
        BadFlags{"UnknownReadings", "--readings lagged", "unknown readings 'lagged'"},
        BadFlags{"UnknownForm", "--forms ph,newton", "--forms: unknown estimator form 'newton'"},
        BadFlags{"TwoWeights",
                 "--weight-sets 0.5/0.5",
                 "--weight-sets: \"0.5/0.5\" is not three weights"},
        BadFlags{"ZeroWeights", "--weight-sets 0/0/0", "at least one weight must be > 0"},
        BadFlags{"SplitAboveOne", "--split 1.2", "split 1.2 must lie in [0, 1]"},
        BadFlags{"NegativeSalt", "--salt -0.001", "--salt: -0.001 is negative"},
        BadFlags{"NanDg", "--dg nan", "--dg: \"nan\" is not a finite number"},
        BadFlags{"NoNoiseNoSd", "--meter-sd 0", "with no noise give the fits' sd with --fit-sd"},
        BadFlags{"SeedInIdentifiability",
                 "--mode identifiability --seed 3",
                 "--seed applies to --mode monte-carlo only"},
        BadFlags{"FormsInIdentifiability",
                 "--mode identifiability --forms ph",
                 "--forms does not apply to --mode identifiability"},
        BadFlags{"MapFlagInMonteCarlo",
                 "--mid-ph 3,4",
                 "--mid-ph applies to --mode identifiability only"},
        BadFlags{"PhSdInMonteCarlo",
                 "--ph-sd 0.1",
                 "--ph-sd applies to --mode identifiability and replay"},
        BadFlags{"BadRange",
                 "--mode identifiability --out-ph 7:3:1",
                 "needs STEP > 0 and LAST >= FIRST"},
        BadFlags{
            "PhOutside", "--mode identifiability --mid-ph 15", "--mid-ph: pH 15 is outside 0-14"},
        BadFlags{"ReplayWithoutRun", "--mode replay", "--mode replay needs --run FILE"},
        BadFlags{"ReplayMissingFile",
                 "--mode replay --run nothere.csv",
                 "--run 'nothere.csv': cannot open for reading"},
        BadFlags{"ReplayNotARun",
                 "--mode replay --run notrun.csv",
                 "column 'time_s': missing from the header"},
        BadFlags{"ReplayWithComposition",
                 "--mode replay --run notrun.csv --weak-acid 0.1",
                 "--weak-acid applies to --mode monte-carlo and identifiability only"},
        BadFlags{"RunInMonteCarlo", "--run notrun.csv", "--run applies to --mode replay only"}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace pmbc::app
