// The help of every subcommand reads alike (docs/cli.md, "Help and flag conventions"): the
// CLI is built as main builds it (AddCommands) and every option of every subcommand is
// walked: each one that takes a value shows its type and a default; every --help ends with
// the exit codes; the flags of pmbc run that set scenario keys show the key's unit.

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>

#include "cli.hpp"
#include "run_config.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::app {
using namespace pmbc::test;  // the scratch folder and RunPmbc
namespace {

// The subcommands' names (the option groups are nameless subcommands).
std::vector<CLI::App*> Subcommands(CLI::App& app) {
  return app.get_subcommands([](const CLI::App* a) { return !a->get_name().empty(); });
}

// `pmbc plot` hands every argument, --help too, to scripts/pmbc_plot.py: its help is the
// script's, not CLI11's, and it has no flag table here.
const std::set<std::string> kNotWalked = {"plot"};

// The options that take a value but show no default, and why: the inputs (each command's
// one input file, as the argument or --in) and the required outputs.
const std::set<std::pair<std::string, std::string>> kNoDefault = {
    {"speciate", "input"},
    {"speciate", "--in"},
    {"speciate", "--out"},
    {"replay", "inputs"},
    {"replay", "--in"},
    {"replay", "--out"},
    {"batch", "study"},
    {"batch", "--in"},
    {"report", "db"},
    {"report", "--in"},
    {"estimate", "input"},
    {"estimate", "--in"},
    {"estimate", "--out"},
    {"estimator-study", "--out"},
};

const std::set<std::string> kGenericTypes = {"", "TEXT", "INT", "UINT", "FLOAT"};

TEST(Help, EveryOptionWithAValueShowsItsTypeAndDefault) {
  CLI::App app;
  CommandAction action;
  AddCommands(app, action);
  std::set<std::pair<std::string, std::string>> excepted_seen;
  int walked = 0;
  for (CLI::App* sub : Subcommands(app)) {
    if (kNotWalked.count(sub->get_name()) > 0) continue;
    for (const CLI::Option* o : sub->get_options()) {
      if (o->get_expected_max() == 0) continue;  // a flag without a value (--help, --timing)
      const std::string name = o->get_name();
      const std::pair<std::string, std::string> key{sub->get_name(), name};
      if (kNoDefault.count(key) > 0) {
        excepted_seen.insert(key);
        EXPECT_TRUE(o->get_default_str().empty())
            << sub->get_name() << " " << name << " shows a default: drop it from kNoDefault";
        continue;
      }
      ++walked;
      EXPECT_FALSE(o->get_default_str().empty())
          << "pmbc " << sub->get_name() << " " << name << " shows no default in its help";
      // CLI11's own names say only how the value is stored; a check may append ":{...}".
      const std::string type = o->get_type_name();
      EXPECT_EQ(kGenericTypes.count(type.substr(0, type.find(':'))), 0u)
          << "pmbc " << sub->get_name() << " " << name << " shows the type '" << type
          << "'; name what it takes (NUMBER, INTEGER, NAME, FILE, LIST, ...)";
    }
  }
  EXPECT_GT(walked, 100);  // every subcommand's flags were walked
  // Every exception still names an option that exists.
  EXPECT_EQ(excepted_seen, kNoDefault);
}

TEST(Help, ScenarioKeyFlagsShowTheKeysUnit) {
  CLI::App app;
  CommandAction action;
  AddCommands(app, action);
  CLI::App* run = app.get_subcommand("run");
  // The k2 intercept is in 1/s, the set point in pH, the duration in s (docs/scenarios.md).
  for (const auto& [flag, unit] : {std::pair{"--k2", "[1/s]"},
                                   std::pair{"--duration", "[s]"},
                                   std::pair{"--ida-atol-conc", "[mol/L]"}}) {
    const CLI::Option* o = run->get_option(flag);
    EXPECT_TRUE(Contains(o->get_description(), unit)) << flag;
  }
  EXPECT_EQ(run->get_option("--k2")->get_default_str(), "0.014");
  EXPECT_EQ(run->get_option("--seed")->get_default_str(), "747");
  EXPECT_EQ(run->get_option("--engine")->get_default_str(), "thesis");
  EXPECT_EQ(run->get_option("--weights")->get_default_str(), "0.333333,0.333333,0.333333");
  EXPECT_EQ(run->get_option("--ida-ph-error-test")->get_default_str(), "on");
}

TEST(Help, EveryHelpEndsWithTheExitCodes) {
  ScratchDir dir;
  CLI::App app;
  CommandAction action;
  AddCommands(app, action);
  std::vector<std::string> commands = {""};  // pmbc --help itself
  for (CLI::App* sub : Subcommands(app)) {
    if (kNotWalked.count(sub->get_name()) == 0) commands.push_back(sub->get_name());
  }
  for (const std::string& c : commands) {
    const RunResult r = RunPmbc(dir, c + " --help");
    EXPECT_EQ(r.exit_code, 0) << c << ": " << r.err;
    EXPECT_TRUE(Contains(r.out, "Exit codes: 0 ok, 1 the work failed")) << "pmbc " << c;
    EXPECT_TRUE(Contains(r.out, "2 usage or input error")) << "pmbc " << c;
    EXPECT_TRUE(Contains(r.out, "129/130/143 stopped by SIGHUP/SIGINT/SIGTERM")) << "pmbc " << c;
    EXPECT_EQ(Contains(r.out, "3 --compare found a moved number"), c.empty() || c == "batch")
        << "pmbc " << c;
  }
}

}  // namespace
}  // namespace pmbc::app
