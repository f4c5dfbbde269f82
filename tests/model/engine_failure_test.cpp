// Every engine failure takes one path (PlantEngine::Step -> EngineFailure with the sample, the
// plant time and the state): inputs outside the plant's domain, the thesis Newton's cap, the
// thesis Euler's zero flow and non-finite states, the robust speciation's refusal, and a pH
// that is not finite. Each kind is provoked here and checked for what it reports.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "model/exact_engine.hpp"
#include "model/ida_engine.hpp"
#include "model/plant_engine.hpp"
#include "model/thesis_engine.hpp"

namespace pmbc::model {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The step scenario's first inputs: 2 L/min of the first composition, 1.11 L/min of base 60/40.
MixerInputs FirstInputs() {
  MixerInputs in;
  in.influent.composition = {.weak_acid = 0.05, .strong_acid = 0.0055, .salt = 0.005, .base = 0.0};
  in.influent.dg_cal_per_mol = 5000.0;
  in.influent.temperature_k = 298.0;
  in.influent.flow_lpm = 2.0;
  in.base_flow_1_lpm = 0.6 * 1.11;
  in.base_flow_2_lpm = 0.4 * 1.11;
  return in;
}

// Runs `engine` on `in` and returns the failure it must report.
EngineFailureInfo FailureOf(PlantEngine& engine, const MixerInputs& in) {
  try {
    (void)engine.Step(in);
  } catch (const EngineFailure& e) {
    return e.info();
  }
  ADD_FAILURE() << "no EngineFailure";
  return {};
}

TEST(EngineFailure, EveryEngineRefusesInputsOutsideThePlantsDomainBeforeTheSample) {
  struct Bad {
    const char* what;
    void (*spoil)(MixerInputs&);
    const char* message_part;
  };
  const Bad cases[] = {
      {"negative wastewater flow",
       [](MixerInputs& in) { in.influent.flow_lpm = -0.01; },
       "wastewater flow AF = -0.01 L/min"},
      {"negative base flow",
       [](MixerInputs& in) { in.base_flow_2_lpm = -1e-5; },
       "base flow BF2 into mixer 2 = -1e-05 L/min"},
      {"NaN base flow",
       [](MixerInputs& in) { in.base_flow_1_lpm = kNaN; },
       "BF1 into mixer 1 = nan"},
      {"negative concentration",
       [](MixerInputs& in) { in.influent.composition.salt = -1e-9; },
       "influent salt = -1e-09 mol/L"},
      {"infinite concentration",
       [](MixerInputs& in) { in.influent.composition.weak_acid = kInf; },
       "influent weak_acid = inf mol/L"},
      {"zero temperature",
       [](MixerInputs& in) { in.influent.temperature_k = 0.0; },
       "influent temperature = 0 K"},
      {"NaN dG", [](MixerInputs& in) { in.influent.dg_cal_per_mol = kNaN; }, "influent dG = nan"},
  };
  for (EngineKind kind : {EngineKind::kThesis, EngineKind::kExact, EngineKind::kIda}) {
    for (const Bad& b : cases) {
      SCOPED_TRACE(ToString(kind) + ": " + b.what);
      const std::unique_ptr<PlantEngine> engine = MakeEngine(kind, PlantParams{});
      // Two good samples, then the bad one: it is sample 2, refused at its start (t = 0.4 s).
      (void)engine->Step(FirstInputs());
      (void)engine->Step(FirstInputs());
      const PlantState before = engine->state();
      MixerInputs in = FirstInputs();
      b.spoil(in);
      const EngineFailureInfo f = FailureOf(*engine, in);
      EXPECT_EQ(f.engine, ToString(kind));
      EXPECT_EQ(f.flag_name, kFailInputOutOfDomain);
      EXPECT_EQ(f.call, "Step");
      EXPECT_EQ(f.sample, 2);
      EXPECT_DOUBLE_EQ(f.time_s, 0.4);
      EXPECT_NE(f.message.find(b.message_part), std::string::npos) << f.message;
      EXPECT_EQ(f.state.mixers[1].composition.base, before.mixers[1].composition.base);
      EXPECT_EQ(engine->samples(), 2);
    }
  }
}

TEST(EngineFailure, TheThesisNewtonsCapEndsTheSampleWithItsPointAndState) {
  ThesisNewtonOptions newton;
  newton.max_passes = 3;  // the first pass's influent needs more from x = 1e-5, delta = 0
  ThesisEngine engine(PlantParams{}, ListingInitialState(), 1, ThesisEquilibrium::kNewton, newton);
  const EngineFailureInfo f = FailureOf(engine, FirstInputs());
  EXPECT_EQ(f.engine, "thesis");
  EXPECT_EQ(f.call, "ThesisSpeciation");
  EXPECT_EQ(f.flag_name, kFailNewtonCap);
  EXPECT_EQ(f.sample, 0);
  EXPECT_DOUBLE_EQ(f.time_s, 0.2);  // the end of the failing sample
  EXPECT_NE(f.message.find("at the influent reached its cap of 3 passes without dx or ddelta"),
            std::string::npos)
      << f.message;
  EXPECT_TRUE(std::isnan(f.ph[0]));  // no pH solved before it
  EXPECT_TRUE(std::isfinite(f.state.mixers[0].composition.weak_acid));
  EXPECT_EQ(engine.stats().not_converged, 1);
  EXPECT_EQ(engine.samples(), 0);
  // The default cap is never reached on the same sample.
  ThesisEngine plain(PlantParams{});
  const PointValues v = plain.Step(FirstInputs());
  EXPECT_TRUE(std::isfinite(v.ph[2]));
  EXPECT_EQ(plain.stats().not_converged, 0);
}

TEST(EngineFailure, TheThesisEulerFailsWhereDataGenDividesByAZeroFlow) {
  MixerInputs in = FirstInputs();
  in.influent.flow_lpm = 0.0;
  in.base_flow_1_lpm = 0.0;  // AF + BF1 = 0: tau = 60 V / 0
  ThesisEngine engine(PlantParams{});
  const EngineFailureInfo f = FailureOf(engine, in);
  EXPECT_EQ(f.flag_name, kFailZeroFlow);
  EXPECT_EQ(f.call, "ThesisEulerStep");
  EXPECT_NE(f.message.find("AF + BF1 = 0 + 0 L/min, is 0"), std::string::npos) << f.message;
  // The exact and ida engines hold the mixers there.
  for (EngineKind kind : {EngineKind::kExact, EngineKind::kIda}) {
    const std::unique_ptr<PlantEngine> e = MakeEngine(kind, PlantParams{});
    const PointValues v = e->Step(in);
    EXPECT_TRUE(std::isfinite(v.ph[1])) << ToString(kind);
  }
}

TEST(EngineFailure, ANonFiniteStateIsReportedBeforeAnyEquilibriumIsSolved) {
  PlantState s = ListingInitialState();
  s.mixers[1].temperature_k = kInf;
  for (EngineKind kind : {EngineKind::kThesis, EngineKind::kExact}) {
    SCOPED_TRACE(ToString(kind));
    const std::unique_ptr<PlantEngine> engine = MakeEngine(kind, PlantParams{}, s);
    const EngineFailureInfo f = FailureOf(*engine, FirstInputs());
    EXPECT_EQ(f.flag_name, kFailNonFiniteState);
    EXPECT_EQ(f.call, kind == EngineKind::kThesis ? "ThesisEulerStep" : "ExactMixerStep");
    EXPECT_NE(f.message.find("mixer 2 (effluent)'s state is not finite"), std::string::npos)
        << f.message;
    EXPECT_FALSE(std::isfinite(f.state.mixers[1].temperature_k));
  }
}

TEST(EngineFailure, TheRobustSpeciationsRefusalOfANegativeConcentrationEndsTheRun) {
  // A negative concentration in a vessel (here the initial state; in a run, an unstable Euler
  // step) is refused by the robust speciation: the thesis engine with it, and the exact engine.
  PlantState s = ListingInitialState();
  s.mixers[0].composition.salt = -0.01;  // decays by e^(-0.2 / 0.45) only: still < 0 after 0.2 s
  {
    ThesisEngine engine(PlantParams{}, s, 1, ThesisEquilibrium::kRobust);
    const EngineFailureInfo f = FailureOf(engine, FirstInputs());
    EXPECT_EQ(f.flag_name, kFailSpeciationRefused);
    EXPECT_EQ(f.call, "SolveSpeciation");
    EXPECT_NE(f.message.find("at the midpoint: SolveSpeciation: salt [mol/L] = "),
              std::string::npos)
        << f.message;
    EXPECT_TRUE(std::isfinite(f.ph[0]));  // the influent was solved before it
    EXPECT_TRUE(std::isnan(f.ph[1]));
  }
  {
    ExactEngine engine(PlantParams{}, s);
    const EngineFailureInfo f = FailureOf(engine, FirstInputs());
    EXPECT_EQ(f.flag_name, kFailSpeciationRefused);
    EXPECT_LT(f.state.mixers[0].composition.salt, 0.0);
  }
}

TEST(EngineFailure, TheThesisEngineWithTheRobustEquilibriumMatchesTheNewtonOnTheListingsInputs) {
  // Both solve the same equations after the same Euler step: the pH agree to the Newton's
  // stopping rule (|dx| <= 1e-14 mol/L) and the states are identical.
  ThesisEngine newton(PlantParams{});
  ThesisEngine robust(PlantParams{}, ListingInitialState(), 1, ThesisEquilibrium::kRobust);
  EXPECT_EQ(robust.equilibrium(), ThesisEquilibrium::kRobust);
  for (int i = 0; i < 200; ++i) {
    const PointValues a = newton.Step(FirstInputs());
    const PointValues b = robust.Step(FirstInputs());
    constexpr double kPhTol = 1e-9;  // the Newton stops at |dx| <= 1e-14 near [H+] ~ 1e-5..1e-11
    for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(a.ph[j], b.ph[j], kPhTol) << "pass " << i;
    ASSERT_EQ(newton.state().mixers[1].composition.base, robust.state().mixers[1].composition.base);
  }
  EXPECT_EQ(robust.stats().newton_iterations, 0);
  EXPECT_GT(robust.stats().speciation_iterations, 0);
}

// An engine whose mixers return a pH that is not finite: the common check catches it.
class NanPhEngine final : public PlantEngine {
 public:
  NanPhEngine() : PlantEngine(PlantParams{}) {}
  const PlantState& state() const override { return state_; }
  const EngineStats& stats() const override { return stats_; }
  std::string name() const override { return "nan-ph"; }

 private:
  PointValues Advance(const MixerInputs&) override {
    PointValues v;
    v.ph = {3.0, calls_++ == 0 ? 5.0 : kNaN, 7.0};
    return v;
  }
  int calls_ = 0;
  PlantState state_ = ListingInitialState();
  EngineStats stats_;
};

TEST(EngineFailure, APhThatIsNotFiniteIsAFailureOfEveryEngine) {
  NanPhEngine engine;
  (void)engine.Step(FirstInputs());
  const EngineFailureInfo f = FailureOf(engine, FirstInputs());
  EXPECT_EQ(f.flag_name, kFailNonFinitePh);
  EXPECT_EQ(f.message, "the midpoint pH is nan");
  EXPECT_EQ(f.sample, 1);
  EXPECT_DOUBLE_EQ(f.time_s, 0.4);
  EXPECT_EQ(f.ph[0], 3.0);
  EXPECT_EQ(engine.samples(), 1);
}

TEST(EngineOptions, ThesisOptionsApplyToTheThesisEngineOnly) {
  EngineOptions robust;
  robust.thesis_equilibrium = ThesisEquilibrium::kRobust;
  EXPECT_EQ(Validate(EngineKind::kThesis, robust), std::nullopt);
  EXPECT_NE(Validate(EngineKind::kExact, robust), std::nullopt);
  EXPECT_NE(Validate(EngineKind::kIda, robust), std::nullopt);
  EngineOptions cap;
  cap.thesis_newton.max_passes = 50;
  EXPECT_EQ(Validate(EngineKind::kThesis, cap), std::nullopt);
  EXPECT_NE(Validate(EngineKind::kExact, cap), std::nullopt);
  cap.thesis_equilibrium = ThesisEquilibrium::kRobust;  // a Newton cap without the Newton
  EXPECT_NE(Validate(EngineKind::kThesis, cap), std::nullopt);
  EngineOptions zero;
  zero.thesis_newton.max_passes = 0;
  EXPECT_NE(Validate(EngineKind::kThesis, zero), std::nullopt);
  EXPECT_EQ(ParseThesisEquilibrium("robust"), ThesisEquilibrium::kRobust);
  EXPECT_EQ(ToString(ThesisEquilibrium::kNewton), "newton");
  EXPECT_THROW(ParseThesisEquilibrium("bisection"), std::invalid_argument);
  EXPECT_EQ(MakeEngine(EngineKind::kThesis, PlantParams{}, ListingInitialState(), robust)->name(),
            "thesis");
}

}  // namespace
}  // namespace pmbc::model
