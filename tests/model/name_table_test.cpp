// NameTable (common/name_table.hpp) and the name table of every choice of src/: every name
// parses to its value and prints back, aliases parse but never print, and an unknown name
// throws with the choices, in the parsers' messages as they were before the tables.
#include "common/name_table.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "control/controller.hpp"
#include "control/split.hpp"
#include "control/supervisor.hpp"
#include "estimation/estimator_ceres.hpp"
#include "estimation/estimator_study.hpp"
#include "estimation/fictitious_acid.hpp"
#include "model/ida_options.hpp"
#include "model/influent.hpp"
#include "model/plant_engine.hpp"
#include "model/random.hpp"

namespace pmbc {
namespace {

enum class Fruit { kApple, kPear, kFig };
constexpr NameTable<Fruit> kFruitNames{
    {{Fruit::kApple, "apple"}, {Fruit::kPear, "pear"}, {Fruit::kFig, "fig"}},
    {{Fruit::kApple, "pomme"}, {Fruit::kFig, "figue"}}};

// The table is usable at compile time.
static_assert(kFruitNames.Name(Fruit::kPear) == "pear");
static_assert(kFruitNames.Find("pomme") == Fruit::kApple);
static_assert(!kFruitNames.Find("kiwi").has_value());
static_assert(kFruitNames.Entries().size() == 3 && kFruitNames.Aliases().size() == 2);

// The message of `parse(text)`, or "" when it does not throw std::invalid_argument.
template <class Parse>
std::string MessageOf(Parse parse, const std::string& text) {
  try {
    parse(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Every canonical name parses to its value and prints back; every alias parses to its value
// and prints as the value's canonical name, not as itself.
template <class E>
void ExpectRoundTrip(const NameTable<E>& table) {
  for (const NamedValue<E>& e : table.Entries()) {
    EXPECT_EQ(table.Parse(e.name, "choice"), e.value) << e.name;
    EXPECT_EQ(table.Name(e.value), e.name);
    EXPECT_EQ(table.Name(table.Parse(e.name, "choice")), e.name);
  }
  for (const NamedValue<E>& alias : table.Aliases()) {
    EXPECT_EQ(table.Find(alias.name), alias.value) << alias.name;
    EXPECT_NE(table.Name(alias.value), alias.name);
  }
}

// As ExpectRoundTrip, through the ParseX and ToString(X) wrappers the callers use.
template <class E, class Parse>
void ExpectWrappersRoundTrip(const NameTable<E>& table, Parse parse) {
  ExpectRoundTrip(table);
  for (const NamedValue<E>& e : table.Entries()) {
    const std::string name(e.name);
    EXPECT_EQ(parse(name), e.value) << name;
    EXPECT_EQ(ToString(parse(name)), name);
  }
}

TEST(NameTable, NamesParseAndPrint) {
  ExpectRoundTrip(kFruitNames);
  EXPECT_EQ(kFruitNames.Name(Fruit::kFig), "fig");
  EXPECT_EQ(kFruitNames.Parse("fig", "fruit"), Fruit::kFig);
  EXPECT_EQ(kFruitNames.Names(), (std::vector<std::string>{"apple", "pear", "fig"}));
}

TEST(NameTable, AliasesParseButNeverPrint) {
  EXPECT_EQ(kFruitNames.Parse("figue", "fruit"), Fruit::kFig);
  EXPECT_EQ(kFruitNames.Name(Fruit::kFig), "fig");
  EXPECT_EQ(kFruitNames.Choices(), "apple, pear or fig");  // aliases are not offered
  EXPECT_EQ(kFruitNames.Names().size(), 3u);
}

TEST(NameTable, UnknownNameThrowsListingTheChoices) {
  EXPECT_EQ(MessageOf([](const std::string& s) { return kFruitNames.Parse(s, "fruit"); }, "kiwi"),
            "unknown fruit 'kiwi'; choose apple, pear or fig");
  // Names are exact: no case folding, no trimming.
  EXPECT_FALSE(kFruitNames.Find("Apple").has_value());
  EXPECT_FALSE(kFruitNames.Find("apple ").has_value());
  EXPECT_FALSE(kFruitNames.Find("").has_value());
}

TEST(NameTable, ChoicesJoinWithCommasAndTheLastSeparator) {
  EXPECT_EQ(kFruitNames.Choices(" and "), "apple, pear and fig");
  enum class Two { kA, kB };
  constexpr NameTable<Two> kTwo{{{Two::kA, "a"}, {Two::kB, "b"}}};
  EXPECT_EQ(kTwo.Choices(), "a or b");
  enum class One { kA };
  constexpr NameTable<One> kOne{{{One::kA, "a"}}};
  EXPECT_EQ(kOne.Choices(), "a");
}

TEST(NameTables, EveryNameOfEveryChoiceRoundTrips) {
  ExpectWrappersRoundTrip(model::kIdaFormulationNames, model::ParseIdaFormulation);
  ExpectWrappersRoundTrip(model::kIdaAlgebraNames, model::ParseIdaAlgebra);
  ExpectWrappersRoundTrip(model::kIdaRestartNames, model::ParseIdaRestart);
  ExpectWrappersRoundTrip(model::kIdaLinearSolverNames, model::ParseIdaLinearSolver);
  ExpectWrappersRoundTrip(model::kIdaInitialStepNames, model::ParseIdaInitialStep);
  ExpectWrappersRoundTrip(model::kEngineNames, model::ParseEngineKind);
  ExpectWrappersRoundTrip(model::kThesisEquilibriumNames, model::ParseThesisEquilibrium);
  ExpectWrappersRoundTrip(model::kRandomNames, model::ParseRandomKind);
  ExpectWrappersRoundTrip(model::kRampReadingNames, model::ParseRampReading);
  ExpectWrappersRoundTrip(control::kSplitModeNames, control::ParseSplitMode);
  ExpectWrappersRoundTrip(control::kEstimatorNames, control::ParseEstimatorKind);
  ExpectWrappersRoundTrip(control::kControllerNames, control::ParseControllerKind);
  ExpectWrappersRoundTrip(estimation::kResidualNames, estimation::ParseResidualKind);
  ExpectWrappersRoundTrip(estimation::kLossNames, estimation::ParseLossKind);
  ExpectWrappersRoundTrip(estimation::kCovarianceScalingNames, estimation::ParseCovarianceScaling);
  ExpectWrappersRoundTrip(estimation::kStudyFormNames, estimation::ParseStudyForm);
  ExpectWrappersRoundTrip(estimation::kNoiseNames, estimation::ParseNoiseKind);
  ExpectWrappersRoundTrip(estimation::kReadingNames, estimation::ParseReadingKind);
  ExpectRoundTrip(estimation::kEstimationStatusNames);
  ExpectRoundTrip(estimation::kSsinvDenominatorNames);
}

// The names are printed in CSVs, JSON summaries and docs: they must not change.
TEST(NameTables, PrintTheNamesOutputsHave) {
  EXPECT_EQ(model::ToString(model::EngineKind::kIda), "ida");
  EXPECT_EQ(model::ToString(model::IdaLinearSolver::kSundialsDense), "dense");
  EXPECT_EQ(model::ToString(model::IdaAlgebra::kInDae), "dae");
  EXPECT_EQ(model::ToString(model::RampReading::kTableOcr), "table-ocr");
  EXPECT_EQ(control::ToString(control::EstimatorKind::kCeres), "ceres");
  EXPECT_EQ(estimation::ToString(estimation::ResidualKind::kInvertedEquilibrium), "inverted");
  EXPECT_EQ(estimation::ToString(estimation::CovarianceScaling::kResidualVariance),
            "residual-variance");
  EXPECT_EQ(estimation::ToString(estimation::EstimationStatus::kConverged), "converged");
  EXPECT_EQ(estimation::ToString(estimation::EstimationStatus::kOnBound), "on_bound");
  EXPECT_EQ(estimation::ToString(estimation::EstimationStatus::kRankDeficient), "rank_deficient");
  EXPECT_EQ(estimation::ToString(estimation::EstimationStatus::kFailed), "failed");
  // estimator-study's form column.
  EXPECT_EQ(estimation::ToString(estimation::StudyForm::kThesis), "thesis");
  EXPECT_EQ(estimation::ToString(estimation::StudyForm::kInverted), "inverted");
  EXPECT_EQ(estimation::ToString(estimation::StudyForm::kPh), "ph");
  EXPECT_EQ(estimation::kSsinvDenominatorNames.Names(),
            (std::vector<std::string>{"listing", "correct"}));
}

// One vocabulary for the estimator: the study's forms are the estimators' and residuals' names.
TEST(NameTables, StudyFormsShareTheEstimatorAndResidualNames) {
  using estimation::StudyForm;
  EXPECT_EQ(estimation::kStudyFormNames.Name(StudyForm::kThesis),
            control::kEstimatorNames.Name(control::EstimatorKind::kThesis));
  EXPECT_EQ(estimation::kStudyFormNames.Name(StudyForm::kInverted),
            estimation::kResidualNames.Name(estimation::ResidualKind::kInvertedEquilibrium));
  EXPECT_EQ(estimation::kStudyFormNames.Name(StudyForm::kPh),
            estimation::kResidualNames.Name(estimation::ResidualKind::kPh));
}

// The parsers' messages, byte for byte (tests/app and docs/ quote some); the IDA restart and
// initial step list their names default first, as docs/scenarios.md does.
TEST(NameTables, ParsersKeepTheirMessages) {
  const std::string x = "x";
  EXPECT_EQ(MessageOf(model::ParseIdaFormulation, x),
            "unknown IDA formulation 'x'; choose ph-log-ratio, ph-charge-balance or x-delta");
  EXPECT_EQ(MessageOf(model::ParseIdaAlgebra, x),
            "unknown IDA algebra 'x'; choose dae or afterwards");
  EXPECT_EQ(MessageOf(model::ParseIdaRestart, x),
            "unknown IDA restart 'x'; choose scalar, calc-ic-slope or calc-ic");
  EXPECT_EQ(MessageOf(model::ParseIdaLinearSolver, x),
            "unknown IDA linear solver 'x'; choose triangular, eigen or dense");
  EXPECT_EQ(MessageOf(model::ParseIdaInitialStep, x),
            "unknown IDA initial step 'x'; choose curvature, last or ida");
  EXPECT_EQ(MessageOf(model::ParseEngineKind, "foo"),
            "unknown engine 'foo'; choose thesis, exact or ida");
  EXPECT_EQ(MessageOf(model::ParseThesisEquilibrium, x),
            "unknown thesis equilibrium 'x'; choose newton or robust");
  EXPECT_EQ(MessageOf(model::ParseRandomKind, x),
            "unknown random stream 'x'; choose qbasic or pcg64");
  EXPECT_EQ(MessageOf(model::ParseRampReading, x),
            "unknown ramp reading 'x'; choose table, text or table-ocr");
  EXPECT_EQ(MessageOf(control::ParseSplitMode, x),
            "unknown split mode 'x'; choose fixed or computed");
  EXPECT_EQ(MessageOf(control::ParseEstimatorKind, x),
            "unknown estimator 'x'; choose thesis or ceres");
  EXPECT_EQ(MessageOf(control::ParseControllerKind, x),
            "unknown controller 'x'; choose pmbc or pi");
  EXPECT_EQ(MessageOf(estimation::ParseResidualKind, x),
            "unknown residual 'x'; choose inverted or ph");
  EXPECT_EQ(MessageOf(estimation::ParseLossKind, x),
            "unknown loss 'x'; choose trivial, huber or cauchy");
  EXPECT_EQ(
      MessageOf(estimation::ParseCovarianceScaling, x),
      "unknown covariance scaling 'x'; choose raw, residual-variance, propagated or sandwich");
  EXPECT_EQ(MessageOf(estimation::ParseStudyForm, "newton"),
            "unknown estimator form 'newton'; choose thesis, inverted or ph");
  EXPECT_EQ(MessageOf(estimation::ParseNoiseKind, "gauss"),
            "unknown noise 'gauss'; choose rhinehart or box-muller");
  EXPECT_EQ(MessageOf(estimation::ParseReadingKind, "lagged"),
            "unknown readings 'lagged'; choose filtered or raw");
}

}  // namespace
}  // namespace pmbc
