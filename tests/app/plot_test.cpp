// pmbc plot: every figure kind drawn from real outputs of pmbc run and pmbc batch, then opened
// and checked: the PNG's size from its header, PDF and SVG by their format, and what was drawn
// from the --stats JSON (lines with points, labels with units, the run's set point, the paired
// differences against pmbc report's per-case values). Bad input exits 2 with a `pmbc: error:`
// line, no traceback, and writes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_util/test_util.hpp"

namespace pmbc::app {
namespace {

using nlohmann::json;
using test::Contains;
using test::RunPmbc;
using test::ScratchDir;

struct PngSize {
  std::uint32_t width = 0, height = 0;
};

// Width and height from the IHDR chunk; zeros when the file is not a PNG.
PngSize ReadPngSize(const std::string& bytes) {
  static const std::string kSignature = "\x89PNG\r\n\x1a\n";
  if (bytes.size() < 24 || bytes.compare(0, 8, kSignature) != 0 ||
      bytes.compare(12, 4, "IHDR") != 0) {
    return {};
  }
  auto be32 = [&bytes](std::size_t at) {
    return (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at])) << 24) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 1])) << 16) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 2])) << 8) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 3]));
  };
  return {be32(16), be32(20)};
}

// Every axis of a --stats JSON holds a labelled y axis and at least one line or marker set
// with a finite point; returns the number of finite points drawn.
int CheckAxesDrawn(const json& stats) {
  int total = 0;
  EXPECT_FALSE(stats.at("axes").empty());
  for (const json& ax : stats.at("axes")) {
    int points = 0;
    for (const json& line : ax.at("lines")) points += line.at("finite_points").get<int>();
    for (const json& n : ax.at("collection_points")) points += n.get<int>();
    EXPECT_GT(points, 0) << ax.dump();
    EXPECT_FALSE(ax.at("ylabel").get<std::string>().empty()) << ax.dump();
    total += points;
  }
  return total;
}

// The line labelled `label` in axis `axis`, or an empty object.
json Line(const json& stats, std::size_t axis, const std::string& label) {
  for (const json& line : stats.at("axes").at(axis).at("lines")) {
    if (line.at("label") == label) return line;
  }
  ADD_FAILURE() << "no line '" << label << "' in " << stats.at("axes").at(axis).dump();
  return json::object();
}

class PlotKinds : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir;
    const std::string src = PMBC_SOURCE_DIR;
    const std::vector<std::string> commands = {
        "run --duration 60 --out a.csv",
        "run --duration 60 --scenario '" + src + "/scenarios/setpoint-5-step.toml' --out sp5.csv",
        "run --duration 60 --seed 137 --split computed --out b.csv",
        "run --duration 60 --scenario '" + src + "/scenarios/blender.toml' --out c.csv",
        "batch '" + src + "/tests/data/study-small.toml' --db small.sqlite --progress none",
        "report small.sqlite --per-case --csv --out per-case.csv"};
    for (const std::string& c : commands) {
      const auto r = RunPmbc(*dir_, c);
      ASSERT_EQ(r.exit_code, 0) << c << "\n" << r.err;
    }
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  // Runs `pmbc plot ARGS --out OUT --stats OUT.json`; the figure's stats.
  static json Plot(const std::string& args, const std::string& out) {
    const std::string stats = out + ".json";
    const auto r = RunPmbc(*dir_, "plot " + args + " --out " + out + " --stats " + stats);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    EXPECT_EQ(r.err, "");
    return json::parse(test::ReadText(*dir_ / stats), nullptr, false);
  }
  static ScratchDir* dir_;
};
ScratchDir* PlotKinds::dir_ = nullptr;

TEST_F(PlotKinds, EachKindDrawsAnEightHundredByFiveHundredPngWithUnitsInItsLegend) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"effluent", "a.csv"},
      {"titration", "a.csv --times 10,50"},
      {"drifts", "a.csv"},
      {"split", "b.csv"},
      {"blender", "c.csv"},
      {"overlay", "a.csv b.csv --labels fixed,computed"},
      {"box", "small.sqlite --measure iae --by split.fixed"},
      {"paired", "small.sqlite --measure iae --by split.fixed --baseline 0.6"}};
  for (const auto& [kind, inputs] : cases) {
    SCOPED_TRACE(kind);
    const std::string out = kind + ".png";
    const json stats = Plot(inputs + " --kind " + kind, out);
    ASSERT_FALSE(stats.is_discarded());
    EXPECT_EQ(stats.at("kind"), kind);
    EXPECT_GT(CheckAxesDrawn(stats), 0);
    for (const json& ax : stats.at("axes")) {
      for (const json& entry : ax.at("legend")) {
        EXPECT_TRUE(Contains(entry.get<std::string>(), "[")) << "a legend entry without a unit";
      }
    }
    if (kind == "effluent" || kind == "blender") {  // the run's set point, 7
      EXPECT_EQ(Line(stats, 0, "set point [pH]").at("y_min"), 7.0);
      EXPECT_EQ(Line(stats, 0, "set point [pH]").at("y_max"), 7.0);
    }
    const std::string bytes = test::ReadText(*dir_ / out);
    EXPECT_GT(bytes.size(), 5000u);
    const PngSize size = ReadPngSize(bytes);
    EXPECT_EQ(size.width, 800u);
    EXPECT_EQ(size.height, 500u);
  }
}

TEST_F(PlotKinds, TheSetPointIsTheRunsStepLine) {
  // Section 6.9's set point 5 (controller.setpoint_ph), not a fixed line at 7.
  const json one = Plot("sp5.csv", "sp5.png");
  const json line = Line(one, 0, "set point [pH]");
  EXPECT_EQ(line.at("y_min").get<double>(), 5.0);
  EXPECT_EQ(line.at("y_max").get<double>(), 5.0);
  // One point per row of the run: drawn from the data, not a constant line.
  EXPECT_EQ(line.at("points").get<std::size_t>(), test::ReadCsvText(*dir_ / "sp5.csv").rows.size());
  // Two runs with different set points: one line each, at their own values.
  const json two = Plot("a.csv sp5.csv --kind overlay --labels seven,five", "ov.png");
  EXPECT_EQ(Line(two, 0, "set point of seven [pH]").at("y_max").get<double>(), 7.0);
  EXPECT_EQ(Line(two, 0, "set point of five [pH]").at("y_max").get<double>(), 5.0);
}

TEST_F(PlotKinds, TheBaseFlowPanelShowsTheValveAndItsSetPointInLitresPerMinute) {
  const json stats = Plot("a.csv --base-flow", "bf.png");
  ASSERT_EQ(stats.at("axes").size(), 2u);
  EXPECT_EQ(stats["axes"][1]["ylabel"], "base flow [L/min]");
  const json valve = Line(stats, 1, "base flow (valve) [L/min]");
  EXPECT_GT(valve.at("y_min").get<double>(), 0.0);
  EXPECT_LE(valve.at("y_max").get<double>(), 1.5);  // controller.base_flow_max_lpm
  Line(stats, 1, "base flow set point [L/min]");
}

TEST_F(PlotKinds, BoxGroupsByTheStudyAxisWithUnits) {
  const json stats = Plot("small.sqlite --kind box --by split.fixed --measure iae", "box.png");
  const json& ax = stats.at("axes").at(0);
  EXPECT_EQ(ax.at("xlabel"), "split.fixed [-]");  // the key registry's unit
  EXPECT_EQ(ax.at("ylabel"), "iae [pH s]");       // the measure's unit
  EXPECT_EQ(ax.at("xticklabels"), json::parse(R"(["0.6", "0.75"])"));
  // Two seeds per setting: one marker per case.
  EXPECT_EQ(ax.at("lines").back().at("points").get<int>() +
                ax.at("lines")[ax.at("lines").size() - 2].at("points").get<int>(),
            4);
}

TEST_F(PlotKinds, AShortcutAxisIsLabelledWithTheUnitOfTheKeyItSets) {
  // `setpoint` sets controller.setpoint_ph [pH] (docs/batch.md's shortcuts).
  {
    std::ofstream(dir_->work() / "sp.toml")
        << "[study]\nname = \"sp\"\nbase = \"step\"\nseeds = [747, 137]\n[set]\nduration = 60\n"
           "[[axis]]\nkey = \"setpoint\"\nvalues = [6.5, 7.5]\n";
  }
  const auto r = RunPmbc(*dir_, "batch sp.toml --db sp.sqlite --progress none");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json stats = Plot("sp.sqlite --kind box --by setpoint --measure base_used_l", "sp.png");
  EXPECT_EQ(stats.at("axes").at(0).at("xlabel"), "setpoint [pH]");
  EXPECT_EQ(stats.at("axes").at(0).at("ylabel"), "base_used_l [L]");
  EXPECT_EQ(stats.at("axes").at(0).at("xticklabels"), json::parse(R"(["6.5", "7.5"])"));
}

TEST_F(PlotKinds, PairedDifferencesAreSeedBySeedWithAStudentTInterval) {
  const json stats = Plot("small.sqlite --kind paired --by split.fixed --baseline 0.6", "pd.png");
  // The expected differences from pmbc report's per-case table.
  const test::CsvText cases = test::ReadCsvText(*dir_ / "per-case.csv");
  std::map<std::string, std::map<std::string, double>> iae;  // setting -> seed -> iae
  for (const auto& row : cases.rows) {
    iae[row[cases.Col("split.fixed")]][row[cases.Col("seed")]] = std::stod(row[cases.Col("iae")]);
  }
  ASSERT_EQ(iae.size(), 2u);
  std::vector<double> d;
  for (const auto& [seed, value] : iae["0.75"]) d.push_back(value - iae["0.6"].at(seed));
  ASSERT_EQ(d.size(), 2u);
  const double mean = 0.5 * (d[0] + d[1]);
  const double sd = std::abs(d[0] - d[1]) / std::sqrt(2.0);
  const double t = 12.706204736174707;  // t(0.975, 1 degree of freedom)
  const json& s = stats.at("paired").at("settings").at(0);
  EXPECT_EQ(s.at("setting"), "0.75");
  EXPECT_EQ(s.at("n"), 2);
  EXPECT_NEAR(s.at("mean").get<double>(), mean, 1e-9 * std::abs(mean));
  EXPECT_NEAR(s.at("t").get<double>(), t, 1e-9);
  EXPECT_NEAR(s.at("half_width").get<double>(), t * sd / std::sqrt(2.0), 1e-6);
  const json& ax = stats.at("axes").at(0);
  EXPECT_EQ(ax.at("xlabel"), "split.fixed [-]");
  EXPECT_EQ(ax.at("ylabel"), "iae - iae at split.fixed = 0.6 [pH s]");
  EXPECT_EQ(Line(stats, 0, "one seed [pH s]").at("points"), 2);
}

TEST_F(PlotKinds, PngPdfSvgInTheSizeAtTheDpiSameInputsSameBytes) {
  for (const std::string name : {"s1.png", "s2.png", "s1.pdf", "s2.pdf", "s1.svg", "s2.svg"}) {
    const auto r = RunPmbc(*dir_, "plot sp5.csv --size 6x4 --dpi 50 --out " + name);
    ASSERT_EQ(r.exit_code, 0) << name << "\n" << r.err;
  }
  const PngSize size = ReadPngSize(test::ReadText(*dir_ / "s1.png"));
  EXPECT_EQ(size.width, 300u);
  EXPECT_EQ(size.height, 200u);
  EXPECT_EQ(test::ReadText(*dir_ / "s1.pdf").substr(0, 5), "%PDF-");
  const std::string svg = (dir_->work() / "s1.svg").string();
  const std::string parse =
      "/usr/bin/python3 -c \"import sys, xml.etree.ElementTree as E; "
      "r = E.parse(sys.argv[1]).getroot(); sys.exit(0 if r.tag.endswith('svg') else 1)\" '" +
      svg + "'";
  EXPECT_EQ(std::system(parse.c_str()), 0) << "s1.svg is not an SVG document";
  for (const std::string ext : {"png", "pdf", "svg"}) {
    EXPECT_EQ(test::ReadText(*dir_ / ("s1." + ext)), test::ReadText(*dir_ / ("s2." + ext))) << ext;
  }
}

TEST(PlotErrors, BadInputExitsTwoWithOneLineAndWritesNothing) {
  ScratchDir dir;
  const std::string src = PMBC_SOURCE_DIR;
  ASSERT_EQ(RunPmbc(dir, "run --duration 10 --out a.csv").exit_code, 0);
  ASSERT_EQ(
      RunPmbc(dir, "batch '" + src + "/tests/data/study-small.toml' --db r.sqlite --progress none")
          .exit_code,
      0);
  // A binary file, an empty CSV, a header only, a CSV of other columns, a db without results.
  ASSERT_EQ(std::system(("head -c 4096 '" PMBC_EXE "' > '" + (dir.work() / "bin.csv").string() +
                         "' && : > '" + (dir.work() / "empty.csv").string() + "' && head -1 '" +
                         (dir.work() / "a.csv").string() + "' > '" +
                         (dir.work() / "header.csv").string() + "' && printf 'x,y\\n1,2\\n' > '" +
                         (dir.work() / "xy.csv").string() + "'")
                            .c_str()),
            0);
  ASSERT_EQ(std::system(("/usr/bin/python3 -c \"import sqlite3; c = sqlite3.connect('" +
                         (dir.work() / "none.sqlite").string() +
                         "'); c.execute('CREATE TABLE t (a)'); c.commit()\"")
                            .c_str()),
            0);
  const std::vector<std::string> before = dir.WorkEntries();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"plot missing.csv --out x.png", "'missing.csv': cannot open for reading"},
      {"plot bin.csv --out x.png", "bin.csv: not a text file"},
      {"plot empty.csv --out x.png", "empty.csv: empty file; expected a run CSV (pmbc run --out)"},
      {"plot header.csv --out x.png", "header.csv: a header and no rows"},
      {"plot xy.csv --out x.png", "xy.csv: missing column(s) time_s, ph_out, ph_out_meas"},
      {"plot a.csv --kind blender --out x.png", "missing column(s) ph_blend"},
      {"plot a.csv --kind overlay --out x.png", "needs two or more"},
      {"plot a.csv --kind bogus --out x.png", "invalid choice"},
      {"plot a.csv --out x.jpg", "the extension must be one of .png, .pdf, .svg"},
      {"plot a.csv --out x.png --size 8x0.5", "--size: '8x0.5': each side must be 1-50 in"},
      {"plot a.csv --out x.png --size 8", "--size: '8' is not WxH in inches"},
      {"plot a.csv --out x.png --dpi 5", "--dpi: 5 is outside 10-1200 dots per inch"},
      {"plot a.csv --out x.png --dpi inf", "--dpi: inf is outside 10-1200"},
      {"plot a.csv --out x.png --size 50x50 --dpi 1000", "more than 20000 pixels a side"},
      {"plot a.csv", "the following arguments are required: --out"},
      {"plot a.csv --kind box --by split.fixed --out x.png", "a.csv: not an SQLite store"},
      {"plot none.sqlite --kind box --by split.fixed --out x.png", "none.sqlite: no results table"},
      {"plot r.sqlite --out x.png", "r.sqlite is an SQLite store, not a run CSV"},
      {"plot r.sqlite --kind box --by split --out x.png",
       "--by: 'split' is not an axis of r.sqlite; its axes: split.fixed"},
      {"plot r.sqlite --kind box --out x.png", "--kind box needs --by AXIS; its axes: split.fixed"},
      {"plot r.sqlite --kind box --by split.fixed --measure seed --out x.png",
       "--measure: 'seed' is not a measure of r.sqlite; its measures: iae, iae_0_1700"},
      {"plot r.sqlite --kind paired --by split.fixed --out x.png",
       "needs --baseline VALUE, one of the settings of split.fixed: 0.6, 0.75"},
      {"plot r.sqlite --kind paired --by split.fixed --baseline 0.7 --out x.png",
       "--baseline: '0.7' is not a setting of split.fixed; its settings: 0.6, 0.75"},
      {"plot a.csv --out nowhere/x.png", "the folder 'nowhere' does not exist"},
      {"plot a.csv --out x.png --stats x.png", "--stats 'x.png': give a .json file"}};
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const auto r = RunPmbc(dir, args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err.rfind("pmbc: error: ", 0), 0u) << r.err;
    EXPECT_TRUE(Contains(r.err, message));
    EXPECT_EQ(test::SplitLines(r.err).size(), 1u) << r.err;  // one line, no traceback
  }
  EXPECT_EQ(dir.WorkEntries(), before);
}

TEST(PlotErrors, AnUnexpectedFailureIsOneLineAndExitOne) {
  ScratchDir dir;
  // A run CSV whose influent temperature is 0 K: Ka = exp(-dG / (R T)) divides by zero inside
  // the titration figure, a failure the script does not foresee.
  std::string csv = "time_s,weak_acid_in,strong_acid_in,salt_in,dg_in,t_in_k,af_fict,dg_fict\n";
  csv += "0,0.01,0.001,0,9000,0,0.01,9000\n";
  { std::ofstream(dir.work() / "zero.csv") << csv; }
  const auto r = RunPmbc(dir, "plot zero.csv --kind titration --out x.png");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Contains(r.err, "pmbc: error: the plot failed unexpectedly (ZeroDivisionError"));
  EXPECT_FALSE(Contains(r.err, "Traceback"));
  EXPECT_EQ(dir.WorkEntries(), std::vector<std::string>{"zero.csv"});
}

}  // namespace
}  // namespace pmbc::app
