// The inputs CSV of `pmbc run --record-inputs` read row by row (RecordedInputsReader), whole
// (ParseInputsCsv) and checked (CheckInputsCsv): the same rows, plant and messages.
#include "scenario/recorded_inputs.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "io/input_error.hpp"

namespace pmbc::scenario {
namespace {

constexpr const char* kHeader =
    "time_s,af_lpm,bf1_lpm,bf2_lpm,weak_acid_in,strong_acid_in,salt_in,dg_in,t_in_k\n";

// `n` consecutive passes, 0.2 s apart, with a different influent flow each.
std::string Rows(int n) {
  std::string text;
  for (int i = 0; i < n; ++i) {
    text += std::to_string(0.2 * i) + "," + std::to_string(2.0 + 0.01 * i) +
            ",0.666,0.444,0.05,0.0055,0.005,5000,298\n";
  }
  return text;
}

// The message of the InputError `f` throws, or "<no InputError>".
std::string InputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

std::string ParseError(const std::string& text) {
  return InputErrorOf([&] { (void)ParseInputsCsv(text, "in.csv"); });
}

std::string CheckError(const std::string& text) {
  std::istringstream in(text);
  return InputErrorOf([&] { CheckInputsCsv(in, "in.csv"); });
}

// The message of reading `text` to its end with a RecordedInputsReader alone.
std::string ReaderError(const std::string& text) {
  std::istringstream in(text);
  return InputErrorOf([&] {
    RecordedInputsReader reader(in, "in.csv");
    double t = 0.0;
    model::MixerInputs u;
    while (reader.Next(t, u)) {
    }
  });
}

TEST(RecordedInputsReader, GivesTheRowsAndThePlantParseInputsCsvGives) {
  const model::PlantParams plant{.mixer_volume_l = 0.03, .dt_s = 0.2, .blender = true};
  control::PassRecord r;
  std::string text = InputsCsvHeader();
  for (int i = 0; i < 50; ++i) {
    r.time_s = 0.2 * i;
    r.influent.flow_lpm = 2.0 + 0.001 * i;
    r.influent.composition = {.weak_acid = 0.05, .strong_acid = 0.0055, .salt = 0.005};
    r.influent.dg_cal_per_mol = 5000.0;
    r.influent.temperature_k = 298.0 + 0.01 * i;
    r.base_flow_1_lpm = 0.6 + 0.002 * i;
    r.base_flow_2_lpm = 0.4 - 0.003 * i;
    text += InputsCsvRow(r, plant);
  }
  const RecordedInputs whole = ParseInputsCsv(text, "in.csv");
  std::istringstream in(text);
  RecordedInputsReader reader(in, "in.csv");
  EXPECT_EQ(reader.plant().mixer_volume_l, 0.03);
  EXPECT_TRUE(reader.plant().blender);
  EXPECT_EQ(whole.plant.mixer_volume_l, 0.03);
  std::size_t n = 0;
  double t = 0.0;
  model::MixerInputs u;
  while (reader.Next(t, u)) {
    ASSERT_LT(n, whole.inputs.size());
    EXPECT_EQ(t, whole.time_s[n]);
    EXPECT_EQ(t, 0.2 * static_cast<double>(n));  // shortest round-trip text reads back exactly
    EXPECT_EQ(u.influent.flow_lpm, whole.inputs[n].influent.flow_lpm);
    EXPECT_EQ(u.influent.temperature_k, 298.0 + 0.01 * static_cast<double>(n));
    EXPECT_EQ(u.base_flow_1_lpm, whole.inputs[n].base_flow_1_lpm);
    EXPECT_EQ(u.base_flow_2_lpm, whole.inputs[n].base_flow_2_lpm);
    ++n;
  }
  EXPECT_EQ(n, 50u);
  EXPECT_FALSE(reader.Next(t, u));  // stays at the end
}

TEST(RecordedInputsReader, ReportsTheFirstProblemOnlyWhenItsRowIsRead) {
  std::istringstream in(std::string(kHeader) + Rows(3) +
                        "0.6,-1,0.666,0.444,0.05,0.0055,0.005,5000,298\n");
  RecordedInputsReader reader(in, "in.csv");
  double t = 0.0;
  model::MixerInputs u;
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(reader.Next(t, u));
  EXPECT_EQ(InputErrorOf([&] { (void)reader.Next(t, u); }),
            "in.csv line 5, column 'af_lpm': -1 L/min must be >= 0");
}

TEST(CheckInputsCsv, ThrowsWhatParseInputsCsvThrowsForEveryBadFile) {
  const std::string h = kHeader;
  const std::vector<std::string> bad = {
      "",
      "time_s,af_lmp\n",
      "time_s,af_lpm\n0,2\n",
      h,
      h + Rows(1) + "0.2,2,0.666,x,0.05,0.0055,0.005,5000,298\n",
      h + "0,2,0.666,0.444,nan,0.0055,0.005,5000,298\n",
      h + "0,2,0.666,0.444,0.05,0.0055,0.005,5000,0\n",
      h + "0,2,0.666\n",
      h + Rows(2) + "0,2,0.666,0.444,0.05,0.0055,0.005,5000,298,7\n",
      h + Rows(1) + "0.4,2,0.666,0.444,0.05,0.0055,0.005,5000,298\n",
      "time_s,af_lpm,time_s\n",
      "time_s,,af_lpm\n",
      // Two problems: ParseInputsCsv reports the CSV's form (line 4) before the contents
      // (line 3); so does CheckInputsCsv, whereas the reader alone stops at line 3.
      h + Rows(1) + "0.2,-2,0.666,0.444,0.05,0.0055,0.005,5000,298\n0.4,2\n",
      "time_s,af_lmp\n0,2,3\n",
  };
  for (const std::string& text : bad) {
    const std::string expected = ParseError(text);
    EXPECT_NE(expected, "<no InputError>") << text;
    EXPECT_EQ(CheckError(text), expected) << text;
  }
  const std::string two = h + Rows(1) + "0.2,-2,0.666,0.444,0.05,0.0055,0.005,5000,298\n0.4,2\n";
  EXPECT_EQ(ParseError(two).rfind("in.csv line 4, column 'bf1_lpm': missing cell", 0), 0u)
      << ParseError(two);
  EXPECT_EQ(ReaderError(two), "in.csv line 3, column 'af_lpm': -2 L/min must be >= 0");
}

TEST(CheckInputsCsv, AcceptsAGoodFileAndLeavesNothingToReadButTheStream) {
  const std::string text = std::string(kHeader) + "\r\n" + Rows(20);
  EXPECT_EQ(CheckError(text), "<no InputError>");
  EXPECT_EQ(ParseInputsCsv(text, "in.csv").inputs.size(), 20u);
}

}  // namespace
}  // namespace pmbc::scenario
