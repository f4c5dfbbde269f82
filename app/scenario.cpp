#include "scenario.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <toml++/toml.h>

#include "cli_error.hpp"
#include "model/influent.hpp"
#include "model/plant_engine.hpp"

// Keys are declared with designated initializers that leave the other members at their
// defaults, which is what -Wmissing-field-initializers warns about.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace pmbc::app {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

enum class ValueType { kNumber, kInteger, kBool, kString, kNumbers };

const char* TypeName(ValueType t) {
  switch (t) {
    case ValueType::kNumber: return "number";
    case ValueType::kInteger: return "integer";
    case ValueType::kBool: return "boolean";
    case ValueType::kString: return "string";
    case ValueType::kNumbers: return "array of numbers";
  }
  return "?";
}

struct Value {
  double number = 0.0;
  std::int64_t integer = 0;
  bool boolean = false;
  std::string text;
  std::vector<double> numbers;
};

// One key of a scenario file: where it goes, what it takes, and where its default comes from.
struct Key {
  std::string section;
  std::string name;
  ValueType type = ValueType::kNumber;
  std::string unit;
  std::string source;
  std::string doc;
  double min = -kInf;
  double max = kInf;
  std::vector<std::string> choices;
  std::size_t length = 0;  // kNumbers: required length (0: checked by the setter)
  std::function<void(Scenario&, const Value&)> set;
  std::function<nlohmann::ordered_json(const Scenario&)> get;
};

using DoubleRef = std::function<double&(Scenario&)>;
using BoolRef = std::function<bool&(Scenario&)>;

Key Num(std::string section, std::string name, std::string unit, std::string source,
        std::string doc, double min, double max, DoubleRef ref) {
  Key k{.section = std::move(section), .name = std::move(name), .type = ValueType::kNumber,
        .unit = std::move(unit), .source = std::move(source), .doc = std::move(doc),
        .min = min, .max = max};
  k.set = [ref](Scenario& s, const Value& v) { ref(s) = v.number; };
  k.get = [ref](const Scenario& s) {
    Scenario copy = s;
    return nlohmann::ordered_json(ref(copy));
  };
  return k;
}

Key Bool(std::string section, std::string name, std::string source, std::string doc, BoolRef ref) {
  Key k{.section = std::move(section), .name = std::move(name), .type = ValueType::kBool,
        .source = std::move(source), .doc = std::move(doc)};
  k.set = [ref](Scenario& s, const Value& v) { ref(s) = v.boolean; };
  k.get = [ref](const Scenario& s) {
    Scenario copy = s;
    return nlohmann::ordered_json(ref(copy));
  };
  return k;
}

Key Str(std::string section, std::string name, std::string source, std::string doc,
        std::vector<std::string> choices, std::function<void(Scenario&, const std::string&)> set,
        std::function<std::string(const Scenario&)> get) {
  Key k{.section = std::move(section), .name = std::move(name), .type = ValueType::kString,
        .source = std::move(source), .doc = std::move(doc), .choices = std::move(choices)};
  k.set = [set](Scenario& s, const Value& v) { set(s, v.text); };
  k.get = [get](const Scenario& s) { return nlohmann::ordered_json(get(s)); };
  return k;
}

// The nominal level field `f` of the influent schedule, as an array over its levels.
using LevelField = double model::InfluentLevel::*;

std::size_t LevelCount(model::InfluentProfile p) {
  switch (p) {
    case model::InfluentProfile::kConstant: return 1;
    case model::InfluentProfile::kRamp: return 2;
    case model::InfluentProfile::kStep: return 3;
  }
  return 1;
}

Key Levels(std::string name, std::string unit, std::string doc, double max, LevelField f) {
  Key k{.section = "influent", .name = std::move(name), .type = ValueType::kNumbers,
        .unit = std::move(unit),
        .source = "W89 Tables 6.1-6.3; PMBC.BAS main program (step)",
        .doc = std::move(doc), .min = 0.0, .max = max};
  k.set = [f](Scenario& s, const Value& v) {
    const std::size_t n = LevelCount(s.options.influent.profile);
    if (v.numbers.size() != n) {
      throw InputError("needs " + std::to_string(n) +
                       " values for this profile (constant 1, ramp 2: start and end, step 3: "
                       "before, between and after the step times)");
    }
    for (std::size_t i = 0; i < n; ++i) s.options.influent.levels[i].*f = v.numbers[i];
    if (s.options.influent.profile == model::InfluentProfile::kRamp) {
      s.options.influent.levels[2] = s.options.influent.levels[1];
    }
  };
  k.get = [f](const Scenario& s) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    const std::size_t n = LevelCount(s.options.influent.profile);
    for (std::size_t i = 0; i < n; ++i) a.push_back(s.options.influent.levels[i].*f);
    return a;
  };
  return k;
}

std::string ProfileName(model::InfluentProfile p) {
  switch (p) {
    case model::InfluentProfile::kConstant: return "constant";
    case model::InfluentProfile::kStep: return "step";
    case model::InfluentProfile::kRamp: return "ramp";
  }
  return "constant";
}

template <typename Fn>
void Rethrowing(Fn fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
}

std::vector<Key> MakeKeys() {
  using control::ClosedLoopOptions;
  std::vector<Key> k;
  auto opt = [](Scenario& s) -> ClosedLoopOptions& { return s.options; };
  // [run]
  k.push_back(Str("run", "name", "-", "scenario name, echoed in the summary", {},
                  [](Scenario& s, const std::string& v) { s.name = v; },
                  [](const Scenario& s) { return s.name; }));
  k.push_back(Num("run", "duration_s", "s", "W89 ch. 6: every run 1800 s",
                  "simulated time D: round(D / dt) - 1 passes", 0.4, 1e6,
                  [opt](Scenario& s) -> double& { return opt(s).duration_s; }));
  {
    Key seed{.section = "run", .name = "seed", .type = ValueType::kInteger,
             .source = "PMBC.BAS RANDOMIZE (747); thesis seeds 747 137 274 3117",
             .doc = "random seed", .min = 0, .max = 9007199254740992.0};
    seed.set = [](Scenario& s, const Value& v) { s.seed = v.integer; };
    seed.get = [](const Scenario& s) { return nlohmann::ordered_json(s.seed); };
    k.push_back(seed);
  }
  k.push_back(Str("run", "rng", "SPEC 1.6", "random stream", {"qbasic", "pcg64"},
                  [](Scenario& s, const std::string& v) { s.rng = model::ParseRandomKind(v); },
                  [](const Scenario& s) { return model::ToString(s.rng); }));
  k.push_back(Str("run", "engine", "SPEC 1.2", "plant engine: thesis (explicit Euler, the listing), exact or ida (docs/engines.md)", {},
                  [](Scenario& s, const std::string& v) {
                    Rethrowing([&] { s.options.engine = model::ParseEngineKind(v); });
                  },
                  [](const Scenario& s) { return model::ToString(s.options.engine); }));
  k.push_back(Num("run", "iae_start_s", "s", "PMBC.BAS Sprvsr: IF (time>200)",
                  "IAE counts control instants with time above this", 0.0, 1e6,
                  [opt](Scenario& s) -> double& { return opt(s).iae_start_s; }));
  k.push_back(Num("run", "iae_alt_end_s", "s", "W89 6.5: 0 through 1700 s",
                  "iae_0_1700 counts control instants with time up to this", 0.0, 1e6,
                  [opt](Scenario& s) -> double& { return opt(s).iae_alt_end_s; }));
  k.push_back(Num("run", "initial_base_flow_lpm", "L/min", "PMBC.BAS: bfsp=1.11D0",
                  "base flow (valve output) at t = 0", 0.0, 100.0,
                  [opt](Scenario& s) -> double& { return opt(s).initial_base_flow_lpm; }));
  // [influent]
  k.push_back(Str("influent", "profile", "W89 6.1-6.3",
                  "how the nominal composition moves; setting it loads the thesis's levels",
                  {"constant", "step", "ramp"},
                  [](Scenario& s, const std::string& v) {
                    if (v == "constant") s.options.influent = model::RegulatorySchedule();
                    if (v == "step") s.options.influent = model::StepSchedule();
                    if (v == "ramp") {
                      s.options.influent = model::RampSchedule(model::ParseRampReading(s.ramp_reading));
                    }
                  },
                  [](const Scenario& s) { return ProfileName(s.options.influent.profile); }));
  k.push_back(Str("influent", "ramp_reading", "W89 Table 6.3 and 6.3's text; docs/thesis-decisions.md",
                  "ramp end values: table (weak acid 0.041), text (percentages), table-ocr",
                  {"table", "text", "table-ocr"},
                  [](Scenario& s, const std::string& v) { SetRampReading(s, v); },
                  [](const Scenario& s) { return s.ramp_reading; }));
  k.push_back(Levels("weak_acid", "mol/L", "weak acid at each level", 10.0, &model::InfluentLevel::weak_acid));
  k.push_back(Levels("strong_acid", "mol/L", "strong acid at each level", 10.0,
                     &model::InfluentLevel::strong_acid));
  k.push_back(Levels("salt", "mol/L", "common-ion salt at each level", 10.0, &model::InfluentLevel::salt));
  k.push_back(Levels("dg_cal_per_mol", "cal/mol", "weak acid's Gibbs energy of dissociation", 1e5,
                     &model::InfluentLevel::dg_cal_per_mol));
  {
    Key st{.section = "influent", .name = "step_times_s", .type = ValueType::kNumbers, .unit = "s",
           .source = "PMBC.BAS: IF (time < 400) ... ELSEIF (time < 1200)",
           .doc = "times of the two steps (profile step)", .min = 0.0, .max = 1e6, .length = 2};
    st.set = [](Scenario& s, const Value& v) {
      if (!(v.numbers[0] < v.numbers[1])) throw InputError("the first step must come before the second");
      s.options.influent.step_times_s = {v.numbers[0], v.numbers[1]};
    };
    st.get = [](const Scenario& s) {
      return nlohmann::ordered_json(s.options.influent.step_times_s);
    };
    k.push_back(st);
  }
  k.push_back(Num("influent", "ramp_start_s", "s", "W89 6.3: from 30 to 1500 s", "ramp start", 0.0, 1e6,
                  [opt](Scenario& s) -> double& { return opt(s).influent.ramp_start_s; }));
  k.push_back(Num("influent", "ramp_end_s", "s", "W89 6.3", "ramp end", 0.0, 1e6,
                  [opt](Scenario& s) -> double& { return opt(s).influent.ramp_end_s; }));
  k.push_back(Num("influent", "flow_lpm", "L/min", "PMBC.BAS: afc=2.0D0", "nominal wastewater flow AF",
                  1e-6, 100.0, [opt](Scenario& s) -> double& { return opt(s).influent.flow_lpm; }));
  k.push_back(Num("influent", "temperature_k", "K", "PMBC.BAS: tinc=298D0", "nominal influent temperature",
                  200.0, 400.0, [opt](Scenario& s) -> double& { return opt(s).influent.temperature_k; }));
  // [disturbances]
  k.push_back(Num("disturbances", "b3", "-", "W89 App. D; PMBC.BAS DFT", "AR coefficient of every drift",
                  0.0, 1.0, [opt](Scenario& s) -> double& { return opt(s).disturbances.b3; }));
  const std::vector<std::tuple<std::string, std::string, double model::DisturbanceOptions::*>> b2 = {
      {"b2_weak_acid", "mol/L", &model::DisturbanceOptions::b2_weak_acid},
      {"b2_strong_acid", "mol/L", &model::DisturbanceOptions::b2_strong_acid},
      {"b2_salt", "mol/L", &model::DisturbanceOptions::b2_salt},
      {"b2_dg", "cal/mol", &model::DisturbanceOptions::b2_dg},
      {"b2_flow", "L/min", &model::DisturbanceOptions::b2_flow},
      {"b2_temperature", "K", &model::DisturbanceOptions::b2_temperature}};
  for (const auto& [name, unit, field] : b2) {
    k.push_back(Num("disturbances", name, unit, "PMBC.BAS: CALL DFT (..., b3, b2, ...)",
                    "drift gain: dist += b2 drift (0 switches the drift off)", 0.0, kInf,
                    [field = field](Scenario& s) -> double& { return s.options.disturbances.*field; }));
  }
  // [plant]
  k.push_back(Num("plant", "mixer_volume_l", "L", "PMBC.BAS: vol=0.02D0; W89 6.5: 0.0221 (mismatch)",
                  "real volume of each mixer", 1e-9, 1e3,
                  [opt](Scenario& s) -> double& { return opt(s).plant.mixer_volume_l; }));
  k.push_back(Num("plant", "base_concentration", "mol/L", "PMBC.BAS: bc=0.1D0; W89 6.5: 0.1093 (mismatch)",
                  "real titrant concentration", 1e-9, 100.0,
                  [opt](Scenario& s) -> double& { return opt(s).plant.base_concentration; }));
  k.push_back(Num("plant", "base_temperature_k", "K", "PMBC.BAS: tb=298D0", "titrant temperature",
                  200.0, 400.0, [opt](Scenario& s) -> double& { return opt(s).plant.base_temperature_k; }));
  k.push_back(Bool("plant", "blender", "W89 6.4", "a finishing blender (third CSTR) after mixer 2",
                   [opt](Scenario& s) -> bool& { return opt(s).plant.blender; }));
  k.push_back(Num("plant", "blender_volume_l", "L", "SPEC 1.5: 100 s at 3.11 L/min", "blender volume",
                  1e-9, 1e6, [opt](Scenario& s) -> double& { return opt(s).plant.blender_volume_l; }));
  // [thesis]: the thesis engine's settings (run.engine = "thesis" only; docs/engines.md)
  k.push_back(Str("thesis", "equilibrium", "PMBC.BAS DataGen (newton); docs/engines.md (robust)",
                  "newton: the thesis's 2x2 Newton with its restarts; robust: the bracketed speciation "
                  "of the exact engine, after the same Euler step",
                  {"newton", "robust"},
                  [](Scenario& s, const std::string& v) {
                    Rethrowing([&] { s.options.engine_options.thesis_equilibrium = model::ParseThesisEquilibrium(v); });
                  },
                  [](const Scenario& s) { return model::ToString(s.options.engine_options.thesis_equilibrium); }));
  {
    Key cap{.section = "thesis", .name = "newton_max_passes", .type = ValueType::kInteger,
            .source = "DEVIATION: the listing has no cap (docs/thesis-decisions.md 9)",
            .doc = "passes through the Newton's label 200 before the run fails (never reached in the thesis's scenarios)",
            .min = 1, .max = 1e9};
    cap.set = [](Scenario& s, const Value& v) {
      s.options.engine_options.thesis_newton.max_passes = static_cast<int>(v.integer);
    };
    cap.get = [](const Scenario& s) {
      return nlohmann::ordered_json(s.options.engine_options.thesis_newton.max_passes);
    };
    k.push_back(cap);
  }
  // [ida]: the ida engine's settings (run.engine = "ida" only; docs/engines.md section 5)
  auto ida = [](Scenario& s) -> model::IdaOptions& { return s.options.engine_options.ida; };
  const std::string ida_src = "docs/engines.md 5";
  k.push_back(Num("ida", "rtol", "-", ida_src + ": 1e-7 replays the step inputs within 1e-3 pH",
                  "relative tolerance of every component", 1e-15, 1e-2,
                  [ida](Scenario& s) -> double& { return ida(s).rtol; }));
  k.push_back(Num("ida", "atol_concentration", "mol/L", ida_src,
                  "absolute tolerance of the invariants (and x, delta)", 0.0, 1.0,
                  [ida](Scenario& s) -> double& { return ida(s).atol_concentration; }));
  k.push_back(Num("ida", "atol_temperature", "K", ida_src, "absolute tolerance of the temperatures",
                  0.0, 100.0, [ida](Scenario& s) -> double& { return ida(s).atol_temperature; }));
  k.push_back(Num("ida", "atol_ph", "pH", ida_src + " (>= 1e-8: see the pH error test at tight rtol)",
                  "absolute tolerance of the pH components", 0.0, 14.0,
                  [ida](Scenario& s) -> double& { return ida(s).atol_ph; }));
  {
    Key order{.section = "ida", .name = "max_order", .type = ValueType::kInteger, .source = "IDA (BDF)",
              .doc = "maximum BDF order (IDASetMaxOrd)", .min = 1, .max = 5};
    order.set = [](Scenario& s, const Value& v) {
      s.options.engine_options.ida.max_order = static_cast<int>(v.integer);
    };
    order.get = [](const Scenario& s) { return nlohmann::ordered_json(s.options.engine_options.ida.max_order); };
    k.push_back(order);
  }
  k.push_back(Num("ida", "max_step_s", "s", "IDA (IDASetMaxStep)", "step cap; inf: none but the sample",
                  1e-12, kInf, [ida](Scenario& s) -> double& { return ida(s).max_step_s; }));
  {
    Key steps{.section = "ida", .name = "max_steps", .type = ValueType::kInteger, .source = "docs/engines.md 5.4 (IDA's default 500 is too few at tight rtol)",
              .doc = "steps per sample before IDA_TOO_MUCH_WORK (IDASetMaxNumSteps)", .min = 1, .max = 1e9};
    steps.set = [](Scenario& s, const Value& v) { s.options.engine_options.ida.max_steps = static_cast<long>(v.integer); };
    steps.get = [](const Scenario& s) { return nlohmann::ordered_json(s.options.engine_options.ida.max_steps); };
    k.push_back(steps);
  }
  k.push_back(Bool("ida", "ph_error_test", ida_src, "the pH components in IDA's local error test (false: IDASetSuppressAlg)",
                   [ida](Scenario& s) -> bool& { return ida(s).ph_in_error_test; }));
  k.push_back(Str("ida", "formulation", ida_src, "algebraic unknowns per point",
                  {"ph-log-ratio", "ph-charge-balance", "x-delta"},
                  [](Scenario& s, const std::string& v) {
                    s.options.engine_options.ida.formulation = model::ParseIdaFormulation(v);
                  },
                  [](const Scenario& s) { return model::ToString(s.options.engine_options.ida.formulation); }));
  k.push_back(Str("ida", "algebra", ida_src, "dae: pH inside the DAE; afterwards: ablation, the ODE in IDA and pH solved after",
                  {"dae", "afterwards"},
                  [](Scenario& s, const std::string& v) {
                    s.options.engine_options.ida.algebra = model::ParseIdaAlgebra(v);
                  },
                  [](const Scenario& s) { return model::ToString(s.options.engine_options.ida.algebra); }));
  k.push_back(Str("ida", "restart", ida_src, "how each sample's restart is made consistent",
                  {"scalar", "calc-ic-slope", "calc-ic"},
                  [](Scenario& s, const std::string& v) {
                    s.options.engine_options.ida.restart = model::ParseIdaRestart(v);
                  },
                  [](const Scenario& s) { return model::ToString(s.options.engine_options.ida.restart); }));
  k.push_back(Str("ida", "initial_step", ida_src, "the first step after a restart",
                  {"curvature", "last", "ida"},
                  [](Scenario& s, const std::string& v) {
                    s.options.engine_options.ida.initial_step = model::ParseIdaInitialStep(v);
                  },
                  [](const Scenario& s) { return model::ToString(s.options.engine_options.ida.initial_step); }));
  k.push_back(Num("ida", "initial_step_safety", "-", ida_src, "initial_step curvature: h0 = this sqrt(2 / norm(y''))",
                  1e-6, 1e6, [ida](Scenario& s) -> double& { return ida(s).initial_step_safety; }));
  k.push_back(Num("ida", "nonlinear_convergence_coefficient", "-", "IDA default 0.33 (IDASetNonlinConvCoef)",
                  "safety factor of the Newton convergence test", 1e-6, 1.0,
                  [ida](Scenario& s) -> double& { return ida(s).nonlinear_convergence_coefficient; }));
  // [instruments]
  k.push_back(Num("instruments", "ph_lag", "-", "PMBC.BAS PrcsLag: alpha = 0.08 (text: 7 s)",
                  "pH probe lag coefficient per 0.2 s", 1e-12, 1.0,
                  [opt](Scenario& s) -> double& { return opt(s).instruments.ph_lag; }));
  k.push_back(Num("instruments", "flow_lag", "-", "PMBC.BAS PrcsLag: beta = 0.0285 (text: 2.5 s)",
                  "flow meter lag coefficient per 0.2 s", 1e-12, 1.0,
                  [opt](Scenario& s) -> double& { return opt(s).instruments.flow_lag; }));
  k.push_back(Num("instruments", "ph_noise_sd", "pH", "PMBC.BAS: sd=0.12D0", "pH noise sd", 0.0, 14.0,
                  [opt](Scenario& s) -> double& { return opt(s).instruments.ph_noise_sd; }));
  k.push_back(Num("instruments", "af_noise_sd", "L/min", "PMBC.BAS Noise: 0.0005D0", "wastewater flow noise sd",
                  0.0, 10.0, [opt](Scenario& s) -> double& { return opt(s).instruments.af_noise_sd; }));
  k.push_back(Num("instruments", "bf_noise_sd", "L/min", "PMBC.BAS Noise: 0.00025D0", "base flow noise sd",
                  0.0, 10.0, [opt](Scenario& s) -> double& { return opt(s).instruments.bf_noise_sd; }));
  const std::vector<std::pair<std::string, int>> biases = {
      {"ph_in_bias", 0}, {"ph_mid_bias", 1}, {"ph_out_bias", 2}};
  for (const auto& [name, i] : biases) {
    k.push_back(Num("instruments", name, "pH", "W89 6.5: effluent bias +-0.67",
                    "calibration error added to the reading", -14.0, 14.0,
                    [i = i](Scenario& s) -> double& {
                      return s.options.instruments.ph_bias[static_cast<std::size_t>(i)];
                    }));
  }
  k.push_back(Str("instruments", "ph_bias_scope", "W89 6.5 (the bias's reach is not stated); docs/reproduction.md",
                  "readings: the bias is in every use of the reading; control-law: only in the unfiltered "
                  "reading of the GMC law, trigger and IAE, not in the filtered readings AdaptPar fits",
                  {"readings", "control-law"},
                  [](Scenario& s, const std::string& v) {
                    s.options.instruments.ph_bias_scope =
                        v == "readings" ? model::PhBiasScope::kReadings : model::PhBiasScope::kControlLaw;
                  },
                  [](const Scenario& s) {
                    return s.options.instruments.ph_bias_scope == model::PhBiasScope::kReadings
                               ? std::string("readings") : std::string("control-law");
                  }));
  k.push_back(Num("instruments", "af_bias_lpm", "L/min", "W89 6.5 (text): wastewater flow +-0.095",
                  "wastewater flow meter calibration error", -10.0, 10.0,
                  [opt](Scenario& s) -> double& { return opt(s).instruments.af_bias_lpm; }));
  k.push_back(Num("instruments", "bf_bias_lpm", "L/min", "W89 Table 6.4: base flow meter +-0.095",
                  "base flow meter calibration error", -10.0, 10.0,
                  [opt](Scenario& s) -> double& { return opt(s).instruments.bf_bias_lpm; }));
  // [valve]
  k.push_back(Num("valve", "kc", "-", "PMBC.BAS pictl: kc=20.0D0", "valve gain", 1e-12, 1e6,
                  [opt](Scenario& s) -> double& { return opt(s).valve.kc; }));
  k.push_back(Num("valve", "cv", "-", "PMBC.BAS pictl: cv=.7D0", "valve coefficient", 1e-12, 1e6,
                  [opt](Scenario& s) -> double& { return opt(s).valve.cv; }));
  k.push_back(Num("valve", "taui_s", "s", "PMBC.BAS pictl: taui=.4D0", "valve integral time", 1e-12, 1e6,
                  [opt](Scenario& s) -> double& { return opt(s).valve.taui_s; }));
  // [controller]
  auto ctl = [](Scenario& s) -> control::SupervisorOptions& { return s.options.controller; };
  k.push_back(Str("controller", "kind", "W89 ch. 5; issue 4 (PI baseline)",
                  "pmbc (the thesis's GMC supervisor) or pi (the conventional baseline)", {"pmbc", "pi"},
                  [](Scenario& s, const std::string& v) { s.options.controller_kind = control::ParseControllerKind(v); },
                  [](const Scenario& s) { return control::ToString(s.options.controller_kind); }));
  k.push_back(Num("controller", "setpoint_ph", "pH", "PMBC.BAS Sprvsr: e=7.0D0-ephoutc; W89 6.9: 9 and 5",
                  "effluent pH set point", 0.0, 14.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).setpoint_ph; }));
  k.push_back(Num("controller", "k1_base", "-", "W89 Eq. 5.2.2", "K1 = k1_base - k1_slope |e|", -kInf, kInf,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.k1_base; }));
  k.push_back(Num("controller", "k1_slope", "1/pH", "W89 Eq. 5.2.2", "", -kInf, kInf,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.k1_slope; }));
  k.push_back(Num("controller", "k2_base", "1/s", "W89 Eq. 5.2.3; Table 6.6: 0.014, 0.04, 0.07",
                  "K2 = k2_base - k2_slope |e|", -kInf, kInf,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.k2_base; }));
  k.push_back(Num("controller", "k2_slope", "1/(pH s)", "W89 Eq. 5.2.3", "", -kInf, kInf,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.k2_slope; }));
  k.push_back(Num("controller", "ph_ss_min", "pH", "PMBC.BAS Sprvsr", "clip of the GMC target", 0.0, 14.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.ph_ss_min; }));
  k.push_back(Num("controller", "ph_ss_max", "pH", "PMBC.BAS Sprvsr", "clip of the GMC target", 0.0, 14.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.ph_ss_max; }));
  k.push_back(Num("controller", "period_s", "s", "PMBC.BAS Sprvsr: ctldt=1.0D0", "control period", 0.2, 1e4,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.period_s; }));
  k.push_back(Num("controller", "base_flow_max_lpm", "L/min", "PMBC.BAS Sprvsr: 1.5D0",
                  "clip of the base flow set point to [0, max]", 1e-9, 100.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).base_flow_max_lpm; }));
  k.push_back(Bool("controller", "ratio_between_instants", "W89 5.2 (text); the listing: false",
                   "BF_sp = ratio AF at every pass",
                   [ctl](Scenario& s) -> bool& { return ctl(s).ratio_between_instants; }));
  k.push_back(Str("controller", "ssinv_denominator", "PMBC.BAS SSINV (undefined kw = 0); SPEC 2.1",
                  "listing or correct (Kw 10^p)", {"listing", "correct"},
                  [](Scenario& s, const std::string& v) {
                    s.options.controller.ssinv_denominator = v == "listing"
                        ? estimation::SsinvDenominator::kListing
                        : estimation::SsinvDenominator::kCorrect;
                  },
                  [](const Scenario& s) {
                    return s.options.controller.ssinv_denominator == estimation::SsinvDenominator::kListing
                               ? std::string("listing") : std::string("correct");
                  }));
  k.push_back(Num("controller", "mixer_volume_l", "L", "PMBC.BAS: vol=0.02D0 (W89 6.5: the model's 0.02)",
                  "mixer volume the controller assumes (CalBase)", 1e-9, 1e3,
                  [ctl](Scenario& s) -> double& { return ctl(s).base_balance.mixer_volume_l; }));
  k.push_back(Num("controller", "base_concentration", "mol/L", "PMBC.BAS: bc=0.1D0 (W89 6.5: the model's 0.1)",
                  "titrant concentration the controller assumes (CalBase, SSINV)", 1e-9, 100.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).base_balance.base_concentration; }));
  k.push_back(Num("controller", "initial_af", "mol/L", "PMBC.BAS: afic=5.55D-2", "model Af at t = 0",
                  -kInf, kInf, [ctl](Scenario& s) -> double& { return ctl(s).initial_acid.af; }));
  k.push_back(Num("controller", "initial_dgf", "cal/mol", "PMBC.BAS: gfic=4.75D3", "model dGf at t = 0",
                  -kInf, kInf, [ctl](Scenario& s) -> double& { return ctl(s).initial_acid.dgf; }));
  k.push_back(Num("controller", "initial_setpoint_lpm", "L/min", "PMBC.BAS: ebfsp=1.11D0",
                  "base flow set point at t = 0", 0.0, 100.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).initial_setpoint_lpm; }));
  // [split]
  k.push_back(Str("split", "mode", "W89 6.1 (fixed 60/40, the base case); App. G (computed)",
                  "fixed: constant from t = 0, no split calculator; computed: the listing's",
                  {"fixed", "computed"},
                  [](Scenario& s, const std::string& v) { s.options.controller.split.mode = control::ParseSplitMode(v); },
                  [](const Scenario& s) { return control::ToString(s.options.controller.split.mode); }));
  k.push_back(Num("split", "fixed", "-", "W89 6.1: 60/40; 6.6: 75/25 recommended", "fixed split to mixer 1",
                  1e-9, 1.0, [ctl](Scenario& s) -> double& { return ctl(s).split.fixed; }));
  k.push_back(Num("split", "initial", "-", "PMBC.BAS: split=0.75D0", "computed split at t = 0", 1e-9, 1.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).split.initial; }));
  k.push_back(Num("split", "mid_target_ph", "pH", "PMBC.BAS: SSINV(5.0D0, ...); Table 6.6: 4.0, 3.5",
                  "midpoint target of the split calculator", 0.0, 14.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).split.mid_target_ph; }));
  k.push_back(Num("split", "min", "-", "PMBC.BAS: 0.6D0", "clip of splitn", 0.0, 1.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).split.min; }));
  k.push_back(Num("split", "max", "-", "PMBC.BAS: 0.8D0", "clip of splitn", 0.0, 1.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).split.max; }));
  k.push_back(Num("split", "filter", "-", "PMBC.BAS: split*0.6D0+splitn*0.4D0 (text 6.7: 0.99)",
                  "split = filter split + (1 - filter) splitn", 0.0, 1.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).split.filter; }));
  // [trigger]
  {
    Key kind{.section = "trigger", .name = "kind", .type = ValueType::kInteger,
             .source = "W89 Table 6.6 footnote", .doc = "1: at every steady instant; 2: once per steady state",
             .min = 1, .max = 2};
    kind.set = [](Scenario& s, const Value& v) {
      s.options.controller.trigger.kind = v.integer == 1 ? control::TriggerKind::kEverySteadyInstant
                                                         : control::TriggerKind::kOncePerSteadyState;
    };
    kind.get = [](const Scenario& s) {
      return nlohmann::ordered_json(static_cast<int>(s.options.controller.trigger.kind));
    };
    k.push_back(kind);
  }
  auto trg = [](Scenario& s) -> control::TriggerOptions& { return s.options.controller.trigger; };
  k.push_back(Str("trigger", "loss", "W89 Table 6.6 (sv > 0.22); ch. 7 (|pH - pH_at_ss| > 0.5)",
                  "how trigger 2 decides the steady state is lost", {"sv", "ph_deviation"},
                  [](Scenario& s, const std::string& v) {
                    s.options.controller.trigger.loss = v == "sv" ? control::SteadyStateLoss::kSvAbove
                                                                  : control::SteadyStateLoss::kPhDeviation;
                  },
                  [](const Scenario& s) {
                    return s.options.controller.trigger.loss == control::SteadyStateLoss::kSvAbove
                               ? std::string("sv") : std::string("ph_deviation");
                  }));
  k.push_back(Num("trigger", "sv_threshold", "pH", "PMBC.BAS: 0.175 (single); W89 6.1: 0.18",
                  "steady state when sv is below this", 0.0, 14.0,
                  [trg](Scenario& s) -> double& { return trg(s).sv_threshold; }));
  k.push_back(Num("trigger", "setpoint_change_threshold_lpm", "L/min", "PMBC.BAS: delbfsp < 0.01 (single)",
                  "and the last set-point change below this", 0.0, 100.0,
                  [trg](Scenario& s) -> double& { return trg(s).setpoint_change_threshold_lpm; }));
  k.push_back(Num("trigger", "sv_lost", "pH", "W89 Table 6.6: 0.22", "trigger 2 (loss sv): lost above this",
                  0.0, 14.0, [trg](Scenario& s) -> double& { return trg(s).sv_lost; }));
  k.push_back(Num("trigger", "ph_deviation_lost", "pH", "W89 ch. 7: 0.5",
                  "trigger 2 (loss ph_deviation): lost when |pH_out - pH_at_ss| exceeds this", 0.0, 14.0,
                  [trg](Scenario& s) -> double& { return trg(s).ph_deviation_lost; }));
  k.push_back(Bool("trigger", "band_exit", "W89 ch. 7",
                   "also parameterize when the filtered effluent leaves setpoint +- band",
                   [trg](Scenario& s) -> bool& { return trg(s).band_exit; }));
  k.push_back(Num("trigger", "band", "pH", "W89 ch. 7: +-1", "half-width of the band", 0.0, 14.0,
                  [trg](Scenario& s) -> double& { return trg(s).band; }));
  k.push_back(Bool("trigger", "band_every_instant", "W89 ch. 7 (option)",
                   "parameterize at every control instant outside the band, not once per exit",
                   [trg](Scenario& s) -> bool& { return trg(s).band_every_instant; }));
  k.push_back(Bool("trigger", "keep_integral", "W89 ch. 7; the listing zeroes it",
                   "keep the integral of the control law at a parameterization",
                   [trg](Scenario& s) -> bool& { return trg(s).keep_integral; }));
  k.push_back(Num("trigger", "filter_alpha", "-", "PMBC.BAS Sprvsr: a2=0.3D0", "a2 of the variance filter",
                  1e-12, 1.0, [trg](Scenario& s) -> double& { return trg(s).filter_alpha; }));
  k.push_back(Num("trigger", "xf_initial", "pH", "PMBC.BAS: xf=7.0D0", "filtered effluent pH at t = 0", 0.0,
                  14.0, [trg](Scenario& s) -> double& { return trg(s).xf_initial; }));
  k.push_back(Num("trigger", "vf_initial", "pH^2", "PMBC.BAS: vf=0.15D0", "filtered variance at t = 0", 0.0,
                  100.0, [trg](Scenario& s) -> double& { return trg(s).vf_initial; }));
  // [estimator]
  k.push_back(Str("estimator", "kind", "PMBC.BAS AdaptPar; docs/estimation.md (ceres)",
                  "thesis (AdaptPar as printed) or ceres (weighted least squares, bounds, covariance)",
                  {"thesis", "ceres"},
                  [](Scenario& s, const std::string& v) {
                    s.options.controller.estimator_kind = control::ParseEstimatorKind(v);
                  },
                  [](const Scenario& s) { return control::ToString(s.options.controller.estimator_kind); }));
  k.push_back(Str("estimator", "residual", "W89 App. F (inverted); docs/estimation.md (ph)",
                  "ceres: inverted (the thesis's S) or ph (model pH - reading, over ph_sd)",
                  {"inverted", "ph"},
                  [](Scenario& s, const std::string& v) {
                    s.options.controller.ceres.residual = estimation::ParseResidualKind(v);
                  },
                  [](const Scenario& s) { return estimation::ToString(s.options.controller.ceres.residual); }));
  k.push_back(Str("estimator", "loss", "docs/estimation.md", "ceres: trivial, huber or cauchy",
                  {"trivial", "huber", "cauchy"},
                  [](Scenario& s, const std::string& v) {
                    s.options.controller.ceres.loss = estimation::ParseLossKind(v);
                  },
                  [](const Scenario& s) { return estimation::ToString(s.options.controller.ceres.loss); }));
  k.push_back(Num("estimator", "loss_scale", "residual units", "docs/estimation.md",
                  "ceres: robust loss scale a", 1e-12, 1e12,
                  [ctl](Scenario& s) -> double& { return ctl(s).ceres.loss_scale; }));
  k.push_back(Num("estimator", "ph_sd", "pH", "0.12 0.6 / sqrt(1 - 0.16): the filtered readings' sd",
                  "ceres, ph residual: sd of the readings fitted", 1e-6, 14.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).ceres.ph_sd; }));
  k.push_back(Str("estimator", "start", "docs/estimation.md",
                  "ceres: closed-form (2x2 weighted linear least squares) or previous (the model in force)",
                  {"closed-form", "previous"},
                  [](Scenario& s, const std::string& v) {
                    s.options.controller.ceres.start =
                        v == "previous" ? estimation::StartKind::kGiven : estimation::StartKind::kClosedForm;
                  },
                  [](const Scenario& s) {
                    return s.options.controller.ceres.start == estimation::StartKind::kClosedForm
                               ? std::string("closed-form") : std::string("previous");
                  }));
  {
    Key w{.section = "estimator", .name = "weights", .type = ValueType::kNumbers,
          .source = "PMBC.BAS: wf=0.333333D0; W89 6.8: 0.25/0.25/0.5, 0.1/0.4/0.5",
          .doc = "weights of influent, midpoint, effluent (both estimators)", .min = 0.0, .max = kInf, .length = 3};
    w.set = [](Scenario& s, const Value& v) {
      if (v.numbers[0] + v.numbers[1] + v.numbers[2] <= 0.0) throw InputError("at least one weight must be > 0");
      s.options.controller.estimator.weights = {v.numbers[0], v.numbers[1], v.numbers[2]};
    };
    w.get = [](const Scenario& s) { return nlohmann::ordered_json(s.options.controller.estimator.weights); };
    k.push_back(w);
  }
  {
    Key it{.section = "estimator", .name = "max_iterations", .type = ValueType::kInteger,
           .source = "PMBC.BAS AdaptPar: FOR i = 1 TO 75", .doc = "thesis: Newton iterations on Af", .min = 1,
           .max = 1e6};
    it.set = [](Scenario& s, const Value& v) {
      s.options.controller.estimator.max_iterations = static_cast<int>(v.integer);
    };
    it.get = [](const Scenario& s) { return nlohmann::ordered_json(s.options.controller.estimator.max_iterations); };
    k.push_back(it);
  }
  k.push_back(Num("estimator", "tolerance", "mol/L", "PMBC.BAS AdaptPar: 1D-12", "thesis: stop when |dAf| is below",
                  0.0, 1.0, [ctl](Scenario& s) -> double& { return ctl(s).estimator.tolerance; }));
  // [pi]
  auto pi = [](Scenario& s) -> control::PiOptions& { return s.options.pi; };
  k.push_back(Num("pi", "kc", "L/min per pH", "pmbc baseline: SIMC on an FOPDT step test",
                  "PI gain; leave unset to tune", -kInf, kInf, [pi](Scenario& s) -> double& { return pi(s).kc; }));
  k.push_back(Num("pi", "ti_s", "s", "pmbc baseline: SIMC", "PI integral time; leave unset to tune", 1e-9, kInf,
                  [pi](Scenario& s) -> double& { return pi(s).ti_s; }));
  k.push_back(Num("pi", "tauc_s", "s", "SIMC: tauc = theta when unset", "SIMC closed-loop time constant", 1e-9,
                  kInf, [pi](Scenario& s) -> double& { return pi(s).tauc_s; }));
  return k;
}

const std::vector<Key>& Keys() {
  static const std::vector<Key> keys = MakeKeys();
  return keys;
}

const Key* FindKey(const std::string& section, const std::string& name) {
  for (const Key& k : Keys()) {
    if (k.section == section && k.name == name) return &k;
  }
  return nullptr;
}

std::string Where(const std::string& source, const toml::source_region& r) {
  return source + ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column);
}

std::string Describe(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

std::string FormatNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

Value ReadValue(const Key& key, const toml::node& n, const std::string& where) {
  const std::string what = where + ": key '" + key.section + "." + key.name + "': ";
  auto number = [&](const toml::node& x) -> double {
    if (auto i = x.as_integer()) return static_cast<double>(i->get());
    if (auto f = x.as_floating_point()) return f->get();
    throw InputError(what + "expected a number, found " + Describe(x));
  };
  auto range = [&](double v) {
    if (std::isnan(v) || v < key.min || v > key.max) {
      std::string unit = key.unit.empty() || key.unit == "-" ? "" : " " + key.unit;
      throw InputError(what + FormatNumber(v) + unit + " is outside " + FormatNumber(key.min) + " to " +
                       FormatNumber(key.max) + unit);
    }
  };
  Value v;
  switch (key.type) {
    case ValueType::kNumber:
      v.number = number(n);
      range(v.number);
      break;
    case ValueType::kInteger: {
      auto i = n.as_integer();
      if (!i) throw InputError(what + "expected an integer, found " + Describe(n));
      v.integer = i->get();
      range(static_cast<double>(v.integer));
      break;
    }
    case ValueType::kBool: {
      auto b = n.as_boolean();
      if (!b) throw InputError(what + "expected true or false, found " + Describe(n));
      v.boolean = b->get();
      break;
    }
    case ValueType::kString: {
      auto s = n.as_string();
      if (!s) throw InputError(what + "expected a string, found " + Describe(n));
      v.text = s->get();
      if (!key.choices.empty()) {
        bool ok = false;
        std::string list;
        for (const std::string& c : key.choices) {
          ok = ok || c == v.text;
          list += (list.empty() ? "" : ", ") + c;
        }
        if (!ok) throw InputError(what + "'" + v.text + "' is not one of: " + list);
      }
      break;
    }
    case ValueType::kNumbers: {
      auto a = n.as_array();
      if (!a) throw InputError(what + "expected an array of numbers, found " + Describe(n));
      for (const toml::node& e : *a) {
        v.numbers.push_back(number(e));
        range(v.numbers.back());
      }
      if (key.length != 0 && v.numbers.size() != key.length) {
        throw InputError(what + "expected " + std::to_string(key.length) + " numbers, found " +
                         std::to_string(v.numbers.size()));
      }
      break;
    }
  }
  return v;
}

}  // namespace

bool IsBuiltinScenario(const std::string& name) {
  return name == "regulatory" || name == "step" || name == "ramp";
}

Scenario BuiltinScenario(const std::string& name) {
  Scenario s;
  s.name = name;
  if (name == "regulatory") {
    s.options.influent = model::RegulatorySchedule();
  } else if (name == "step") {
    s.options.influent = model::StepSchedule();
  } else if (name == "ramp") {
    s.options.influent = model::RampSchedule(model::RampReading::kTable);
  } else {
    throw InputError("'" + name +
                     "' is neither a built-in scenario (regulatory, step, ramp) nor a .toml file");
  }
  return s;
}

void SetRampReading(Scenario& s, const std::string& reading) {
  model::RampReading r;
  Rethrowing([&] { r = model::ParseRampReading(reading); });
  s.ramp_reading = reading;
  if (s.options.influent.profile == model::InfluentProfile::kRamp) {
    const model::InfluentSchedule ramp = model::RampSchedule(r);
    s.options.influent.levels = ramp.levels;
  }
}

void FinishScenario(Scenario& s) {
  // One set of weights serves both estimators (Ceres normalises them to mean 1).
  s.options.controller.ceres.weights = s.options.controller.estimator.weights;
  s.options.pi.setpoint_ph = s.options.controller.setpoint_ph;
  s.options.pi.split = s.options.controller.split.fixed;
  s.options.pi.period_s = s.options.controller.gmc.period_s;
  s.options.pi.base_flow_max_lpm = s.options.controller.base_flow_max_lpm;
  s.options.pi.initial_setpoint_lpm = s.options.controller.initial_setpoint_lpm;
}

Scenario ParseScenario(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(Where(source, e.source()) + ": malformed TOML: " + std::string(e.description()));
  }
  Scenario s;
  s.name = std::filesystem::path(source).stem().string();
  s.options.influent = model::StepSchedule();

  struct Entry {
    const Key* key;
    const toml::node* node;
    std::string where;
  };
  std::vector<Entry> first, rest;
  for (const auto& [section_key, section_node] : root) {
    const std::string section(section_key.str());
    const toml::table* table = section_node.as_table();
    const std::string where = Where(source, section_node.source());
    if (!table) {
      throw InputError(where + ": '" + section +
                       "' must be a section ([run], [influent], [plant], ...), not a top-level key");
    }
    bool known_section = false;
    for (const Key& k : Keys()) known_section = known_section || k.section == section;
    if (!known_section) {
      throw InputError(where + ": unknown section [" + section +
                       "]; sections are run, influent, disturbances, plant, thesis, ida, instruments, valve, "
                       "controller, split, trigger, estimator, pi (docs/scenarios.md)");
    }
    for (const auto& [name_key, node] : *table) {
      const std::string name(name_key.str());
      const std::string at = Where(source, node.source());
      const Key* key = FindKey(section, name);
      if (!key) {
        std::string list;
        for (const Key& k : Keys()) {
          if (k.section == section) list += (list.empty() ? "" : ", ") + k.name;
        }
        throw InputError(at + ": unknown key '" + section + "." + name + "'; keys of [" + section +
                         "] are: " + list);
      }
      const bool early = section == "influent" && (name == "profile" || name == "ramp_reading");
      (early ? first : rest).push_back({key, &node, at});
    }
  }
  // The profile loads the thesis's levels; the ramp reading picks the ramp's; then the rest.
  std::stable_sort(first.begin(), first.end(),
                   [](const Entry& a, const Entry& b) { return a.key->name == "ramp_reading" && b.key->name == "profile"; });
  for (auto* list : {&first, &rest}) {
    for (const Entry& e : *list) {
      const Value v = ReadValue(*e.key, *e.node, e.where);
      try {
        Rethrowing([&] { e.key->set(s, v); });
      } catch (const InputError& err) {
        const std::string msg = err.what();
        if (msg.rfind(source, 0) == 0) throw;
        throw InputError(e.where + ": key '" + e.key->section + "." + e.key->name + "': " + msg);
      }
    }
  }
  FinishScenario(s);
  if (auto err = control::Validate(s.options)) throw InputError(source + ": " + *err);
  return s;
}

void SetScenarioKey(Scenario& s, const std::string& dotted_key, const std::string& toml_value,
                    const std::string& where) {
  const auto dot = dotted_key.find('.');
  const Key* key = dot == std::string::npos
                       ? nullptr
                       : FindKey(dotted_key.substr(0, dot), dotted_key.substr(dot + 1));
  if (!key) {
    throw InputError(where + ": unknown scenario key '" + dotted_key +
                     "'; write it as section.key, e.g. controller.k2_base (docs/scenarios.md)");
  }
  toml::table t;
  try {
    t = toml::parse("v = " + toml_value, where);
  } catch (const toml::parse_error& e) {
    throw InputError(where + ": key '" + dotted_key + "': '" + toml_value +
                     "' is not a TOML value: " + std::string(e.description()));
  }
  const Value v = ReadValue(*key, *t.get("v"), where);
  try {
    Rethrowing([&] { key->set(s, v); });
  } catch (const InputError& err) {
    const std::string msg = err.what();
    if (msg.rfind(where, 0) == 0) throw;
    throw InputError(where + ": key '" + dotted_key + "': " + msg);
  }
}

void SetScenarioKeyFromText(Scenario& s, const std::string& dotted_key, const std::string& text,
                            const std::string& where) {
  const auto dot = dotted_key.find('.');
  const Key* key = dot == std::string::npos
                       ? nullptr
                       : FindKey(dotted_key.substr(0, dot), dotted_key.substr(dot + 1));
  std::string value = text;
  if (key && key->type == ValueType::kString) {
    value = "'" + text + "'";  // a TOML literal string: no escapes to worry about
    if (text.find('\'') != std::string::npos || text.find('\n') != std::string::npos) {
      throw InputError(where + ": '" + text + "' is not a valid choice");
    }
  } else if (key && key->type == ValueType::kNumbers && (text.empty() || text.front() != '[')) {
    value = "[" + text + "]";
  }
  SetScenarioKey(s, dotted_key, value, where);
}

Scenario LoadScenarioFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError("cannot read scenario file '" + path +
                     "'; give a built-in name (regulatory, step, ramp) or a path to a .toml file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseScenario(text.str(), path);
}

nlohmann::ordered_json ScenarioSettings(const Scenario& s) {
  nlohmann::ordered_json j;
  for (const Key& k : Keys()) j[k.section][k.name] = k.get(s);
  return j;
}

std::string ScenarioKeysMarkdown() {
  const Scenario defaults = BuiltinScenario("step");
  std::ostringstream os;
  std::string section;
  for (const Key& k : Keys()) {
    if (k.section != section) {
      section = k.section;
      os << "\n### [" << section << "]\n\n"
         << "| key | type | default | unit | allowed | source | meaning |\n"
         << "|---|---|---|---|---|---|---|\n";
    }
    std::string allowed;
    if (!k.choices.empty()) {
      for (const std::string& c : k.choices) allowed += (allowed.empty() ? "" : ", ") + c;
    } else if (k.type == ValueType::kNumber || k.type == ValueType::kInteger || k.type == ValueType::kNumbers) {
      allowed = FormatNumber(k.min) + " to " + FormatNumber(k.max);
    }
    std::string def = k.get(defaults).dump();
    os << "| `" << k.name << "` | " << TypeName(k.type) << " | `" << def << "` | "
       << (k.unit.empty() ? "-" : k.unit) << " | " << allowed << " | " << k.source << " | " << k.doc
       << " |\n";
  }
  return os.str();
}

}  // namespace pmbc::app
