// pmbc plot: every figure kind writes an 800 x 500 PNG from a small run; bad arguments exit 2
// and write nothing.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "test_util/test_util.hpp"

namespace pmbc::app {
namespace {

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

class PlotKinds : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir;
    const std::string scenarios = std::string(PMBC_SOURCE_DIR) + "/scenarios/";
    ASSERT_EQ(RunPmbc(*dir_, "run --duration 60 --out a.csv").exit_code, 0);
    ASSERT_EQ(RunPmbc(*dir_, "run --duration 60 --seed 137 --split computed --out b.csv").exit_code,
              0);
    ASSERT_EQ(
        RunPmbc(*dir_, "run --duration 60 --scenario '" + scenarios + "blender.toml' --out c.csv")
            .exit_code,
        0);
    // A tiny batch store with the results table that --kind box reads.
    const std::string db = (*dir_ / "r.sqlite").string();
    const std::string py =
        "/usr/bin/python3 -c \"import sqlite3; c = sqlite3.connect('" + db +
        "'); c.execute('CREATE TABLE results (case_id TEXT, status TEXT, \\\"split.fixed\\\" REAL, "
        "iae "
        "REAL)'); c.executemany('INSERT INTO results VALUES (?,?,?,?)', [('a','ok',0.6,500.0),"
        "('b','ok',0.6,520.0),('c','ok',0.75,480.0),('d','ok',0.75,470.0)]); c.commit()\"";
    ASSERT_EQ(std::system(py.c_str()), 0);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static ScratchDir* dir_;
};
ScratchDir* PlotKinds::dir_ = nullptr;

TEST_F(PlotKinds, EachKindWritesAnEightHundredByFiveHundredPng) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"effluent", "a.csv"},
      {"titration", "a.csv --times 10,50"},
      {"drifts", "a.csv"},
      {"split", "b.csv"},
      {"blender", "c.csv"},
      {"overlay", "a.csv b.csv --labels fixed,computed"},
      {"box", "r.sqlite --measure iae --by split.fixed"}};
  for (const auto& [kind, inputs] : cases) {
    SCOPED_TRACE(kind);
    const std::string out = kind + ".png";
    const auto r = RunPmbc(*dir_, "plot " + inputs + " --kind " + kind + " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string bytes = test::ReadText(*dir_ / out);
    EXPECT_GT(bytes.size(), 5000u);
    const PngSize size = ReadPngSize(bytes);
    EXPECT_EQ(size.width, 800u);
    EXPECT_EQ(size.height, 500u);
  }
}

TEST_F(PlotKinds, DefaultKindIsTheEffluent) {
  const auto r = RunPmbc(*dir_, "plot a.csv --out default.png");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadPngSize(test::ReadText(*dir_ / "default.png")).width, 800u);
}

TEST(PlotErrors, BadArgumentsExitTwoAndWriteNothing) {
  ScratchDir dir;
  ASSERT_EQ(RunPmbc(dir, "run --duration 10 --out a.csv").exit_code, 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"plot missing.csv --out x.png", "'missing.csv': cannot open for reading"},
      {"plot a.csv --kind bogus --out x.png", "invalid choice"},
      {"plot a.csv --kind blender --out x.png", "missing column(s) ph_blend"},
      {"plot a.csv --kind overlay --out x.png", "needs two or more"},
      {"plot a.csv --out x.jpg", "must name a .png"},
      {"plot a.csv", "--out"},
      {"plot a.csv --kind box --out x.png", "not an SQLite store"},
      {"plot a.csv --out nowhere/x.png", "the folder 'nowhere' does not exist"}};
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    const auto r = RunPmbc(dir, args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(Contains(r.err, message));
  }
  EXPECT_EQ(dir.WorkEntries(), std::vector<std::string>{"a.csv"});
}

}  // namespace
}  // namespace pmbc::app
