// Scenario files: every shipped file runs; the built-ins as files give the same runs; every
// error of the reader names the file, line, column and key; the blender, the PI baseline and
// the Table 6.4 errors behave as section 6.4-6.5 and issue 4 say.
#include "scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <vector>

#include "control/closed_loop.hpp"
#include "io/input_error.hpp"
#include "model/random.hpp"
#include "test_util/test_util.hpp"

namespace pmbc::scenario {
namespace {

namespace fs = std::filesystem;
using test::Contains;

fs::path ScenarioDir() { return fs::path(PMBC_SOURCE_DIR) / "scenarios"; }

std::vector<fs::path> ShippedScenarios() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(ScenarioDir())) {
    if (e.path().extension() == ".toml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

struct Trace {
  std::vector<std::uint64_t> bits;
  std::vector<double> time, ph_out, ph_blend, ph_out_meas, bf_filt;
  control::ClosedLoopSummary summary;
};

Trace RunScenario(const Scenario& s, std::int64_t seed) {
  auto rng = model::MakeRandomStream(s.rng, seed);
  Trace t;
  t.summary = control::RunClosedLoop(s.options, *rng, [&t](const control::PassRecord& r) {
    for (double v :
         {r.ph[0], r.ph[1], r.ph[2], r.ph_measured[2], r.base_flow_lpm, r.split, r.iae}) {
      t.bits.push_back(std::bit_cast<std::uint64_t>(v));
    }
    t.time.push_back(r.time_s);
    t.ph_out.push_back(r.ph[2]);
    t.ph_blend.push_back(r.ph_blend);
    t.ph_out_meas.push_back(r.ph_measured[2]);
    t.bf_filt.push_back(r.base_flow_filt_lpm);
  });
  return t;
}

TEST(ScenarioFiles, EveryShippedFileParsesAndRunsToTheEnd) {
  const auto files = ShippedScenarios();
  ASSERT_GE(files.size(), 40u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    const Scenario s = LoadScenarioFile(f.string());
    const Trace t = RunScenario(s, s.seed);
    EXPECT_EQ(t.time.size(), 8999u);
    EXPECT_TRUE(std::isfinite(t.summary.iae));
    std::cout << f.filename().string() << ": iae " << t.summary.iae << ", iae_0_1700 "
              << t.summary.iae_0_1700 << "\n";
  }
}

TEST(ScenarioFiles, BuiltinsAsFilesGiveBitIdenticalRuns) {
  for (const std::string name : {"regulatory", "step", "ramp"}) {
    SCOPED_TRACE(name);
    const Scenario file = LoadScenarioFile((ScenarioDir() / (name + ".toml")).string());
    const Scenario builtin = BuiltinScenario(name);
    EXPECT_EQ(ScenarioSettings(file).dump(), ScenarioSettings(builtin).dump());  // NaN != NaN
    EXPECT_EQ(RunScenario(file, 747).bits, RunScenario(builtin, 747).bits);
  }
}

TEST(ScenarioKeys, DocsScenariosMdMatchesTheReadersDeclaration) {
  const std::string doc = test::ReadText(fs::path(PMBC_SOURCE_DIR) / "docs" / "scenarios.md");
  const std::string marker = "<!-- generated: pmbc scenario-keys -->\n";
  const auto at = doc.find(marker);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(doc.substr(at + marker.size()), ScenarioKeysMarkdown())
      << "regenerate the tables: build/app/pmbc scenario-keys";
}

// The message of the InputError that parsing `text` raises ("" when none).
std::string ParseError(const std::string& text) {
  try {
    (void)ParseScenario(text, "bad.toml");
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioReader, MalformedTomlNamesTheLineAndColumn) {
  const std::string e = ParseError("[plant]\nmixer_volume_l = = 3\n");
  EXPECT_TRUE(Contains(e, "bad.toml:2:"));
  EXPECT_TRUE(Contains(e, "malformed TOML"));
}

TEST(ScenarioReader, UnknownKeyIsNamedWithTheKnownOnes) {
  const std::string e = ParseError("[plant]\nmixer_volume_l = 0.02\nvolume = 3\n");
  EXPECT_TRUE(Contains(e, "bad.toml:3:1"));
  EXPECT_TRUE(Contains(e, "unknown key 'plant.volume'"));
  EXPECT_TRUE(Contains(e, "mixer_volume_l"));
}

TEST(ScenarioReader, UnknownSectionAndTopLevelKeysAreErrors) {
  EXPECT_TRUE(Contains(ParseError("[plnat]\nx = 1\n"), "unknown section [plnat]"));
  EXPECT_TRUE(Contains(ParseError("seed = 3\n"), "not a top-level key"));
}

TEST(ScenarioReader, WrongTypeNamesKeyAndTypes) {
  const std::string e = ParseError("[run]\nseed = \"747\"\n");
  EXPECT_TRUE(Contains(e, "bad.toml:2:"));
  EXPECT_TRUE(Contains(e, "key 'run.seed'"));
  EXPECT_TRUE(Contains(e, "expected an integer, found a string"));
  EXPECT_TRUE(Contains(ParseError("[plant]\nblender = 1\n"), "expected true or false"));
}

TEST(ScenarioReader, OutOfRangeValueNamesTheRangeAndUnit) {
  const std::string e = ParseError("[plant]\nmixer_volume_l = -0.02\n");
  EXPECT_TRUE(Contains(e, "bad.toml:2:"));
  EXPECT_TRUE(Contains(e, "key 'plant.mixer_volume_l'"));
  EXPECT_TRUE(Contains(e, "-0.02 L is outside"));
  EXPECT_TRUE(Contains(ParseError("[controller]\nsetpoint_ph = 15\n"), "outside 0 to 14 pH"));
}

TEST(ScenarioReader, ChoicesAndArrayLengthsAreChecked) {
  EXPECT_TRUE(
      Contains(ParseError("[split]\nmode = \"auto\"\n"), "'auto' is not one of: fixed, computed"));
  EXPECT_TRUE(
      Contains(ParseError("[estimator]\nweights = [0.5, 0.5]\n"), "expected 3 numbers, found 2"));
  const std::string e = ParseError("[influent]\nprofile = \"step\"\nweak_acid = [0.05, 0.03]\n");
  EXPECT_TRUE(Contains(e, "key 'influent.weak_acid'"));
  EXPECT_TRUE(Contains(e, "needs 3 values"));
  EXPECT_TRUE(Contains(ParseError("[trigger]\nkind = 3\n"), "3 is outside 1 to 2"));
  EXPECT_TRUE(Contains(ParseError("[run]\nengine = \"warp\"\n"), "unknown engine 'warp'"));
}

TEST(ScenarioReader, SetsNestedValuesAndKeepsDefaultsElsewhere) {
  const Scenario s = ParseScenario(
      "[influent]\nprofile = \"ramp\"\nramp_reading = \"text\"\n[controller]\nsetpoint_ph = 9\n"
      "[trigger]\nkind = 2\n[instruments]\nph_out_bias = 0.67\n",
      "ok.toml");
  EXPECT_EQ(s.options.influent.profile, model::InfluentProfile::kRamp);
  EXPECT_DOUBLE_EQ(s.options.influent.levels[1].strong_acid, 0.005 * 1.82);
  EXPECT_EQ(s.options.controller.setpoint_ph, 9.0);
  EXPECT_EQ(s.options.pi.setpoint_ph, 9.0);
  EXPECT_EQ(s.options.controller.trigger.kind, control::TriggerKind::kOncePerSteadyState);
  EXPECT_EQ(s.options.instruments.ph_bias[2], 0.67);
  EXPECT_EQ(s.options.instruments.ph_bias[1], 0.0);
  EXPECT_EQ(s.options.plant.mixer_volume_l, 0.02);
  EXPECT_EQ(s.name, "ok");
}

TEST(ScenarioReader, SetScenarioKeyChecksLikeAFile) {
  Scenario s = BuiltinScenario("step");
  SetScenarioKey(s, "controller.k2_base", "0.04", "study.toml:3:1");
  SetScenarioKey(s, "estimator.weights", "[0.1, 0.4, 0.5]", "study.toml:4:1");
  EXPECT_EQ(s.options.controller.gmc.k2_base, 0.04);
  EXPECT_EQ(s.options.controller.estimator.weights[1], 0.4);
  auto error = [&s](const std::string& key, const std::string& value) {
    try {
      SetScenarioKey(s, key, value, "study.toml:9:2");
    } catch (const io::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_TRUE(Contains(error("controller.k3", "1"),
                       "study.toml:9:2: unknown scenario key 'controller.k3'"));
  EXPECT_TRUE(Contains(error("plant.mixer_volume_l", "-1"), "is outside"));
  EXPECT_TRUE(Contains(error("split.mode", "fixed"), "not a TOML value"));
}

// Section 6.4: the blender damps the excursions after each upset.
TEST(Blender, LowersThePeakAndRaisesTheTroughAfterEachUpset) {
  const Scenario s = LoadScenarioFile((ScenarioDir() / "blender.toml").string());
  for (std::int64_t seed : {137, 747, 274, 3117}) {
    const Trace t = RunScenario(s, seed);
    double peak_out = 0, peak_blend = 0, low_out = 14, low_blend = 14;
    for (std::size_t i = 0; i < t.time.size(); ++i) {
      if (t.time[i] >= 400 && t.time[i] < 1200) {
        peak_out = std::max(peak_out, t.ph_out[i]);
        peak_blend = std::max(peak_blend, t.ph_blend[i]);
      }
      if (t.time[i] >= 1200) {
        low_out = std::min(low_out, t.ph_out[i]);
        low_blend = std::min(low_blend, t.ph_blend[i]);
      }
    }
    std::cout << "seed " << seed << ": peak effluent " << peak_out << " blender " << peak_blend
              << "; trough effluent " << low_out << " blender " << low_blend
              << "; outside +-0.5: effluent " << t.summary.time_outside_half_s << " s, blender "
              << t.summary.blend_time_outside_half_s << " s; outside +-1: effluent "
              << t.summary.time_outside_one_s << " s, blender "
              << t.summary.blend_time_outside_one_s << " s\n";
    EXPECT_LT(peak_blend, peak_out) << seed;
    EXPECT_GT(low_blend, low_out) << seed;
  }
}

// Issue 4: the PI baseline's four-seed mean step IAE is at least 1.5 times PMBC's.
TEST(PiBaseline, StepIaeIsAtLeastOneAndAHalfTimesPmbcs) {
  const Scenario pi = LoadScenarioFile((ScenarioDir() / "pi-step.toml").string());
  const Scenario pmbc = LoadScenarioFile((ScenarioDir() / "step.toml").string());
  double sum_pi = 0, sum_pmbc = 0;
  for (std::int64_t seed : {137, 747, 274, 3117}) {
    const Trace a = RunScenario(pi, seed);
    const Trace b = RunScenario(pmbc, seed);
    sum_pi += a.summary.iae;
    sum_pmbc += b.summary.iae;
    ASSERT_TRUE(a.summary.pi_tuning.has_value());
    std::cout << "seed " << seed << ": PI " << a.summary.iae << ", PMBC " << b.summary.iae << "\n";
  }
  std::cout << "mean step IAE: PI " << sum_pi / 4 << ", PMBC " << sum_pmbc / 4 << "\n";
  constexpr double kPiWorseFactor = 1.5;  // issue 4
  EXPECT_GE(sum_pi, kPiWorseFactor * sum_pmbc);
}

TEST(PiBaseline, TuningComesFromAStepTestOnTheRegulatoryPlant) {
  const Scenario pi = LoadScenarioFile((ScenarioDir() / "pi-regulatory.toml").string());
  const Trace t = RunScenario(pi, 747);
  ASSERT_TRUE(t.summary.pi_model.has_value());
  EXPECT_GT(t.summary.pi_model->gain, 0.0);  // more base, higher pH
  EXPECT_GT(t.summary.pi_model->tau_s, 0.0);
  EXPECT_GT(t.summary.pi_tuning->kc, 0.0);
  EXPECT_GT(t.summary.pi_tuning->ti_s, 0.0);
  std::cout << "FOPDT K " << t.summary.pi_model->gain << " pH/(L/min), tau "
            << t.summary.pi_model->tau_s << " s, theta " << t.summary.pi_model->theta_s
            << " s; SIMC Kc " << t.summary.pi_tuning->kc << " (L/min)/pH, Ti "
            << t.summary.pi_tuning->ti_s << " s; regulatory IAE " << t.summary.iae << "\n";
}

// Table 6.4: each calibration error reaches the measurement it names; the first pass shows it
// before any feedback can move the two runs apart (same draws, same lag states).
TEST(MismatchRows, BiasesReachTheRightMeasurement) {
  // Each row against the row before it in Table 6.4: they differ by one error only.
  const std::vector<std::tuple<std::string, std::string, double, double>> rows = {
      {"table-6-4-ph-bias-plus.toml", "table-6-4-volume.toml", 0.67, 0.0},
      {"table-6-4-ph-bias-minus.toml", "table-6-4-volume.toml", -0.67, 0.0},
      {"table-6-4-flow-bias-plus.toml", "table-6-4-ph-bias-plus.toml", 0.0, 0.095},
      {"table-6-4-flow-bias-minus.toml", "table-6-4-ph-bias-minus.toml", 0.0, -0.095}};
  for (const auto& [file, previous, ph_bias, bf_bias] : rows) {
    SCOPED_TRACE(file);
    const Scenario s = LoadScenarioFile((ScenarioDir() / file).string());
    EXPECT_EQ(s.options.plant.base_concentration, 0.1093);
    EXPECT_EQ(s.options.plant.mixer_volume_l, 0.0221);
    EXPECT_EQ(s.options.controller.base_balance.base_concentration, 0.1);
    EXPECT_EQ(s.options.controller.base_balance.mixer_volume_l, 0.02);
    const Trace t = RunScenario(s, 747);
    const Trace before = RunScenario(LoadScenarioFile((ScenarioDir() / previous).string()), 747);
    constexpr double kRounding = 1e-12;
    EXPECT_NEAR(t.ph_out_meas[0] - before.ph_out_meas[0], ph_bias, kRounding);
    // The filtered base flow takes 0.6 of the first biased reading.
    EXPECT_NEAR(t.bf_filt[0] - before.bf_filt[0], 0.6 * bf_bias, kRounding);
  }
}

}  // namespace
}  // namespace pmbc::scenario
