#include "run_config.hpp"

#include <cmath>
#include <filesystem>
#include <system_error>

#include "cli_error.hpp"
#include "estimation/estimator_ceres.hpp"
#include "io/atomic_file.hpp"
#include "io/paths.hpp"
#include "model/influent.hpp"
#include "model/plant_engine.hpp"
#include "scenario/key_help.hpp"

namespace pmbc::app {

const std::vector<RunFlag>& RunFlags() {
  static const std::string ph_sd_help = "ceres only: sd of the filtered readings [pH] (" +
                                        io::FormatDouble(estimation::kFilteredPhSd) + ")";
  static const std::vector<RunFlag> flags = {
      {"--engine",
       "run.engine",
       "plant engine: thesis (explicit Euler, the listing), exact (exact exponential solution\n"
       "between samples + robust speciation) or ida (the plant as one DAE in SUNDIALS IDA;\n"
       "docs/engines.md)",
       false},
      {"--seed",
       "run.seed",
       "random seed (RANDOMIZE seed for qbasic); thesis: 747 137 274 3117",
       false},
      {"--rng", "run.rng", "random stream: qbasic (the thesis's RND) or pcg64", false},
      {"--duration", "run.duration_s", "simulated time D [s]: round(D/0.2) - 1 passes", false},
      {"--ramp-reading",
       "influent.ramp_reading",
       "ramp end values: table (weak acid 0.041), text (percentages) or table-ocr",
       false},
      {"--controller",
       "controller.kind",
       "pmbc (the thesis's GMC supervisor) or pi (baseline)",
       false},
      {"--setpoint", "controller.setpoint_ph", "effluent pH set point [pH]", false},
      {"--k2", "controller.k2_base", "K2 intercept [1/s] (K2 = k2 - 0.002 |e|)", false},
      {"--ssinv-denominator",
       "controller.ssinv_denominator",
       "listing (its undefined kw = 0) or correct (Kw 10^p)",
       false},
      {"--ratio-between-instants",
       "controller.ratio_between_instants",
       "the text's ratio action: BF_sp = ratio AF at every pass (default: the listing's)",
       true},
      {"--split",
       "split.mode",
       "fixed (constant from t = 0, no split calculator) or computed (App. G)",
       false},
      {"--fixed-split", "split.fixed", "fixed split, fraction of the base into mixer 1", false},
      {"--initial-split", "split.initial", "computed split's starting value", false},
      {"--mid-target", "split.mid_target_ph", "midpoint pH target of the computed split", false},
      {"--split-filter",
       "split.filter",
       "computed split filter: split = f split + (1-f) splitn (code 0.6; text 0.99)",
       false},
      {"--trigger",
       "trigger.kind",
       "parameterization trigger: 1 (every steady instant) or 2",
       false},
      {"--sv-threshold",
       "trigger.sv_threshold",
       "steady-state threshold on sv [pH] (code 0.175 single; text 0.18)",
       false},
      {"--weights",
       "estimator.weights",
       "weights of influent,midpoint,effluent (a,b,c), both estimators",
       false},
      {"--estimator",
       "estimator.kind",
       "parameter estimator: thesis (AdaptPar as printed) or ceres (weighted least squares)",
       false},
      {"--residual",
       "estimator.residual",
       "ceres only: inverted (the thesis's S, default) or ph",
       false},
      {"--loss", "estimator.loss", "ceres only: trivial (default), huber or cauchy", false},
      {"--loss-scale",
       "estimator.loss_scale",
       "ceres only: robust loss scale, residual units",
       false},
      {"--ph-sd", "estimator.ph_sd", ph_sd_help.c_str(), false},
      {"--ceres-start", "estimator.start", "ceres only: closed-form (default) or previous", false},
      {"--blender",
       "plant.blender",
       "add the finishing blender of section 6.4 after mixer 2",
       true},
  };
  static const std::vector<RunFlag> all = [] {
    std::vector<RunFlag> v = flags;
    for (const RunFlag& f : ThesisFlags()) v.push_back(f);
    for (const RunFlag& f : IdaFlags()) v.push_back(f);
    return v;
  }();
  return all;
}

const std::vector<RunFlag>& ThesisFlags() {
  static const std::vector<RunFlag> flags = {
      {"--thesis-equilibrium",
       "thesis.equilibrium",
       "thesis engine: newton (the listing's 2x2 Newton, default) or robust (bracketed speciation)",
       false},
      {"--newton-max-passes",
       "thesis.newton_max_passes",
       "thesis engine: the Newton's cap; reaching it fails the run (the listing has none)",
       false},
  };
  return flags;
}

const std::vector<RunFlag>& IdaFlags() {
  static const std::vector<RunFlag> flags = {
      {"--rtol", "ida.rtol", "ida engine: relative tolerance", false},
      {"--ida-atol-conc",
       "ida.atol_concentration",
       "ida engine: absolute tolerance of the concentrations [mol/L]",
       false},
      {"--ida-atol-temp",
       "ida.atol_temperature",
       "ida engine: absolute tolerance of the temperatures [K]",
       false},
      {"--ida-atol-ph",
       "ida.atol_ph",
       "ida engine: absolute tolerance of the pH components",
       false},
      {"--ida-max-order", "ida.max_order", "ida engine: maximum BDF order, 1-5", false},
      {"--ida-max-step", "ida.max_step_s", "ida engine: step cap [s] (inf: the sample)", false},
      {"--ida-max-steps", "ida.max_steps", "ida engine: steps per sample before failing", false},
      {"--ida-ph-error-test",
       "ida.ph_error_test",
       "ida engine: on (default) or off: the pH in IDA's local error test",
       false},
      {"--ida-formulation",
       "ida.formulation",
       "ida engine: ph-log-ratio (default), ph-charge-balance or x-delta",
       false},
      {"--ida-restart",
       "ida.restart",
       "ida engine: scalar (default), calc-ic-slope or calc-ic",
       false},
      {"--ida-initial-step",
       "ida.initial_step",
       "ida engine: curvature (default), last or ida: the first step after each restart",
       false},
      {"--ida-algebra",
       "ida.algebra",
       "ida engine: dae (default) or afterwards (ablation: ODE in IDA, pH solved after)",
       false},
  };
  return flags;
}

void AddFlagOptions(CLI::App& sub, const std::vector<RunFlag>& flags, FlagValues& v) {
  // The help's type, unit and default come from the key registry: the key's value in the
  // built-in step scenario (what a flag not given leaves, unless --scenario sets it).
  static const scenario::Scenario defaults = scenario::BuiltinScenario("step");
  for (const RunFlag& f : flags) {
    if (f.is_switch) {
      sub.add_flag(f.flag, v.switches[f.flag], f.help);
    } else {
      const std::string flag = f.flag;
      scenario::KeyHelp key = scenario::DescribeKey(defaults, f.key);
      if (flag == "--ida-ph-error-test") {  // a boolean key given as on or off
        key.type = "ON|OFF";
        key.value = key.value == "true" ? "on" : "off";
      }
      std::string help = f.help;
      if (!key.unit.empty() && help.find("[" + key.unit + "]") == std::string::npos) {
        help.append(" [");
        help.append(key.unit);
        help.push_back(']');
      }
      sub.add_option(f.flag, v.values[f.flag], help)
          ->type_name(key.type)
          ->default_str(key.value)
          ->each([&v, flag](const std::string&) { v.given.insert(flag); });
    }
  }
}

void ApplyFlags(scenario::Scenario& sc, const std::vector<RunFlag>& flags, const FlagValues& v) {
  for (const RunFlag& f : flags) {
    std::string text;
    if (f.is_switch) {
      const auto it = v.switches.find(f.flag);
      if (it == v.switches.end() || !it->second) continue;
      text = "true";
    } else {
      if (v.given.count(f.flag) == 0) continue;
      text = v.values.at(f.flag);
      if (text.empty()) throw io::InputError(std::string(f.flag) + " needs a value");
    }
    if (std::string(f.flag) == "--ramp-reading" &&
        sc.options.influent.profile != model::InfluentProfile::kRamp) {
      throw io::InputError("--ramp-reading applies only to a ramp scenario");
    }
    if (std::string(f.flag) == "--ida-ph-error-test") {
      if (text != "on" && text != "off") {
        throw io::InputError("--ida-ph-error-test: '" + text + "' is neither on nor off");
      }
      text = text == "on" ? "true" : "false";
    }
    scenario::SetScenarioKeyFromText(sc, f.key, text, f.flag);
  }
}

void AddRunConfigOptions(CLI::App& sub, RunConfig& c) {
  sub.add_option("--scenario",
                 c.scenario,
                 "built-in regulatory (6.1), step (6.2), ramp (6.3), or a scenario file FILE.toml")
      ->type_name("NAME|FILE")
      ->capture_default_str();
  AddFlagOptions(sub, RunFlags(), c.flags);
}

RunSetup MakeRunSetup(const RunConfig& c) {
  RunSetup setup;
  scenario::Scenario& sc = setup.scenario;
  if (scenario::IsBuiltinScenario(c.scenario)) {
    sc = scenario::BuiltinScenario(c.scenario);
  } else {
    // A path that exists must be a readable regular file (not a folder, a FIFO or a
    // device); a missing one gets LoadScenarioFile's message with the built-in names.
    std::error_code ec;
    if (std::filesystem::exists(c.scenario, ec)) io::CheckInputFile({"--scenario", c.scenario});
    sc = scenario::LoadScenarioFile(c.scenario);
  }
  ApplyFlags(sc, RunFlags(), c.flags);
  if (sc.options.controller.estimator_kind == control::EstimatorKind::kThesis) {
    for (const char* flag : {"--residual", "--loss", "--loss-scale", "--ph-sd", "--ceres-start"}) {
      if (c.flags.given.count(flag) > 0) {
        throw io::InputError(std::string(flag) + " applies to --estimator ceres only");
      }
    }
  }
  scenario::FinishScenario(sc);
  if (auto err = control::Validate(sc.options)) throw io::InputError(*err);
  return setup;
}

}  // namespace pmbc::app
