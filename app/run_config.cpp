#include "run_config.hpp"

#include <cmath>

#include "cli_error.hpp"
#include "model/influent.hpp"
#include "model/plant_engine.hpp"

namespace pmbc::app {

const std::vector<RunFlag>& RunFlags() {
  static const std::vector<RunFlag> flags = {
      {"--engine", "run.engine",
       "plant engine: thesis (explicit Euler, the listing), exact (exact exponential solution\n"
       "between samples + robust speciation) or ida (the plant as one DAE in SUNDIALS IDA;\n"
       "docs/engines.md)", false},
      {"--seed", "run.seed", "random seed (RANDOMIZE seed for qbasic); thesis: 747 137 274 3117", false},
      {"--rng", "run.rng", "random stream: qbasic (the thesis's RND) or pcg64", false},
      {"--duration", "run.duration_s", "simulated time D [s]: round(D/0.2) - 1 passes (1800)", false},
      {"--ramp-reading", "influent.ramp_reading",
       "ramp end values: table (weak acid 0.041), text (percentages) or table-ocr", false},
      {"--controller", "controller.kind", "pmbc (the thesis's GMC supervisor) or pi (baseline)", false},
      {"--setpoint", "controller.setpoint_ph", "effluent pH set point [pH] (7)", false},
      {"--k2", "controller.k2_base", "K2 intercept [1/s] (0.014; K2 = k2 - 0.002 |e|)", false},
      {"--ssinv-denominator", "controller.ssinv_denominator",
       "listing (its undefined kw = 0) or correct (Kw 10^p)", false},
      {"--ratio-between-instants", "controller.ratio_between_instants",
       "the text's ratio action: BF_sp = ratio AF at every pass (default: the listing's)", true},
      {"--split", "split.mode", "fixed (constant from t = 0, no split calculator) or computed (App. G)", false},
      {"--fixed-split", "split.fixed", "fixed split, fraction of the base into mixer 1 (0.6)", false},
      {"--initial-split", "split.initial", "computed split's starting value (0.75)", false},
      {"--mid-target", "split.mid_target_ph", "midpoint pH target of the computed split (5.0)", false},
      {"--split-filter", "split.filter",
       "computed split filter: split = f split + (1-f) splitn (code 0.6; text 0.99)", false},
      {"--trigger", "trigger.kind", "parameterization trigger: 1 (every steady instant) or 2", false},
      {"--sv-threshold", "trigger.sv_threshold",
       "steady-state threshold on sv [pH] (code 0.175 single; text 0.18)", false},
      {"--weights", "estimator.weights", "weights of influent,midpoint,effluent (a,b,c), both estimators", false},
      {"--estimator", "estimator.kind",
       "parameter estimator: thesis (AdaptPar as printed) or ceres (weighted least squares)", false},
      {"--residual", "estimator.residual", "ceres only: inverted (the thesis's S, default) or ph", false},
      {"--loss", "estimator.loss", "ceres only: trivial (default), huber or cauchy", false},
      {"--loss-scale", "estimator.loss_scale", "ceres only: robust loss scale, residual units (1)", false},
      {"--ph-sd", "estimator.ph_sd", "ceres only: sd of the filtered readings [pH] (0.0785584)", false},
      {"--ceres-start", "estimator.start", "ceres only: closed-form (default) or previous", false},
      {"--blender", "plant.blender", "add the finishing blender of section 6.4 after mixer 2", true},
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
      {"--thesis-equilibrium", "thesis.equilibrium",
       "thesis engine: newton (the listing's 2x2 Newton, default) or robust (bracketed speciation)",
       false},
      {"--newton-max-passes", "thesis.newton_max_passes",
       "thesis engine: the Newton's cap; reaching it fails the run (10000; the listing has none)",
       false},
  };
  return flags;
}

const std::vector<RunFlag>& IdaFlags() {
  static const std::vector<RunFlag> flags = {
      {"--rtol", "ida.rtol", "ida engine: relative tolerance (1e-7)", false},
      {"--ida-atol-conc", "ida.atol_concentration",
       "ida engine: absolute tolerance of the concentrations [mol/L] (1e-12)", false},
      {"--ida-atol-temp", "ida.atol_temperature",
       "ida engine: absolute tolerance of the temperatures [K] (1e-6)", false},
      {"--ida-atol-ph", "ida.atol_ph", "ida engine: absolute tolerance of the pH components (1e-8)",
       false},
      {"--ida-max-order", "ida.max_order", "ida engine: maximum BDF order, 1-5 (5)", false},
      {"--ida-max-step", "ida.max_step_s", "ida engine: step cap [s] (inf: the sample)", false},
      {"--ida-max-steps", "ida.max_steps", "ida engine: steps per sample before failing (20000)", false},
      {"--ida-ph-error-test", "ida.ph_error_test",
       "ida engine: on (default) or off: the pH in IDA's local error test", false},
      {"--ida-formulation", "ida.formulation",
       "ida engine: ph-log-ratio (default), ph-charge-balance or x-delta", false},
      {"--ida-restart", "ida.restart", "ida engine: scalar (default), calc-ic-slope or calc-ic", false},
      {"--ida-initial-step", "ida.initial_step",
       "ida engine: curvature (default), last or ida: the first step after each restart", false},
      {"--ida-algebra", "ida.algebra",
       "ida engine: dae (default) or afterwards (ablation: ODE in IDA, pH solved after)", false},
  };
  return flags;
}

void AddFlagOptions(CLI::App& sub, const std::vector<RunFlag>& flags, FlagValues& v) {
  for (const RunFlag& f : flags) {
    if (f.is_switch) {
      sub.add_flag(f.flag, v.switches[f.flag], f.help);
    } else {
      const std::string flag = f.flag;
      sub.add_option(f.flag, v.values[f.flag], f.help)->each([&v, flag](const std::string&) {
        v.given.insert(flag);
      });
    }
  }
}

void ApplyFlags(Scenario& sc, const std::vector<RunFlag>& flags, const FlagValues& v) {
  for (const RunFlag& f : flags) {
    std::string text;
    if (f.is_switch) {
      const auto it = v.switches.find(f.flag);
      if (it == v.switches.end() || !it->second) continue;
      text = "true";
    } else {
      if (v.given.count(f.flag) == 0) continue;
      text = v.values.at(f.flag);
      if (text.empty()) throw InputError(std::string(f.flag) + " needs a value");
    }
    if (std::string(f.flag) == "--ramp-reading" &&
        sc.options.influent.profile != model::InfluentProfile::kRamp) {
      throw InputError("--ramp-reading applies only to a ramp scenario");
    }
    if (std::string(f.flag) == "--ida-ph-error-test") {
      if (text != "on" && text != "off") {
        throw InputError("--ida-ph-error-test: '" + text + "' is neither on nor off");
      }
      text = text == "on" ? "true" : "false";
    }
    SetScenarioKeyFromText(sc, f.key, text, f.flag);
  }
}

void AddRunConfigOptions(CLI::App& sub, RunConfig& c) {
  sub.add_option("--scenario", c.scenario,
                 "built-in regulatory (6.1), step (6.2), ramp (6.3), or a scenario file FILE.toml")
      ->capture_default_str();
  AddFlagOptions(sub, RunFlags(), c.flags);
}

RunSetup MakeRunSetup(const RunConfig& c) {
  RunSetup setup;
  Scenario& sc = setup.scenario;
  sc = IsBuiltinScenario(c.scenario) ? BuiltinScenario(c.scenario) : LoadScenarioFile(c.scenario);
  ApplyFlags(sc, RunFlags(), c.flags);
  if (sc.options.controller.estimator_kind == control::EstimatorKind::kThesis) {
    for (const char* flag : {"--residual", "--loss", "--loss-scale", "--ph-sd", "--ceres-start"}) {
      if (c.flags.given.count(flag) > 0) {
        throw InputError(std::string(flag) + " applies to --estimator ceres only");
      }
    }
  }
  FinishScenario(sc);
  if (auto err = control::Validate(sc.options)) throw InputError(*err);
  return setup;
}

nlohmann::ordered_json EngineCountersJson(const model::EngineStats& e, model::EngineKind kind) {
  nlohmann::ordered_json j = {{"steps", e.steps},
                              {"newton_iterations", e.newton_iterations},
                              {"newton_singular_restarts", e.singular_restarts},
                              {"newton_negative_restarts", e.negative_restarts},
                              {"newton_not_converged", e.not_converged},
                              {"speciation_iterations", e.speciation_iterations}};
  if (kind == model::EngineKind::kIda) {
    j["ida_steps"] = e.ida_steps;
    j["ida_residual_evals"] = e.ida_residual_evals;
    j["ida_jacobian_evals"] = e.ida_jacobian_evals;
    j["ida_nonlinear_iterations"] = e.ida_nonlinear_iterations;
    j["ida_nonlinear_conv_failures"] = e.ida_nonlinear_conv_failures;
    j["ida_error_test_failures"] = e.ida_error_test_failures;
    j["ida_restarts"] = e.ida_restarts;
    j["ida_calc_ic_calls"] = e.ida_calc_ic_calls;
    j["ida_clamped_concentrations"] = e.ida_clamped_concentrations;
  }
  return j;
}

namespace {

nlohmann::ordered_json VesselJson(const model::MixerState& m) {
  return {{"weak_acid", m.composition.weak_acid},
          {"strong_acid", m.composition.strong_acid},
          {"salt", m.composition.salt},
          {"base", m.composition.base},
          {"temperature_k", m.temperature_k}};
}

nlohmann::ordered_json Number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json FailureJson(const model::EngineFailureInfo& f, bool blender) {
  nlohmann::ordered_json state;
  state["midpoint"] = VesselJson(f.state.mixers[0]);
  state["effluent"] = VesselJson(f.state.mixers[1]);
  if (blender) state["blender"] = VesselJson(f.state.blender);
  nlohmann::ordered_json ph = {{"influent", Number(f.ph[0])},
                               {"midpoint", Number(f.ph[1])},
                               {"effluent", Number(f.ph[2])}};
  if (blender) ph["blender"] = Number(f.ph[3]);
  state["ph"] = ph;
  return {{"engine", f.engine},   {"call", f.call},       {"sample", f.sample},
          {"time_s", f.time_s},   {"flag", f.flag},       {"flag_name", f.flag_name},
          {"message", f.message}, {"state", state}};
}

nlohmann::ordered_json SummaryJson(const RunConfig& c,
                                   const RunSetup& setup,
                                   const control::ClosedLoopSummary& s,
                                   const model::EngineFailureInfo* failure) {
  const Scenario& sc = setup.scenario;
  nlohmann::ordered_json j;
  j["pmbc_version"] = PMBC_VERSION;
  j["status"] = failure ? "failed" : "ok";
  if (failure) j["failure"] = FailureJson(*failure, sc.options.plant.blender);
  j["scenario"] = sc.name;
  j["scenario_source"] = c.scenario;
  j["engine"] = model::ToString(sc.options.engine);
  j["controller"] = control::ToString(sc.options.controller_kind);
  j["seed"] = sc.seed;
  j["rng"] = model::ToString(sc.rng);
  j["iae"] = s.iae;
  j["iae_0_1700"] = s.iae_0_1700;
  j["iae_true"] = s.iae_true;
  j["estimator"] = control::ToString(sc.options.controller.estimator_kind);
  j["adaptpar_calls"] = s.adaptpar_calls;
  j["adaptpar_not_converged"] = s.adaptpar_not_converged;
  j["parameterization_episodes"] = s.parameterization_episodes;
  j["fits"] = {{"total", s.fits.Total()},
               {"converged", s.fits.converged},
               {"on_bound", s.fits.on_bound},
               {"rank_deficient", s.fits.rank_deficient},
               {"failed", s.fits.failed},
               {"kept_previous", s.fits.kept_previous}};
  j["control_instants"] = s.control_instants;
  j["passes"] = s.passes;
  j["base_used_l"] = s.base_used_l;
  j["base_used_mol"] = s.base_used_mol;
  j["time_outside_setpoint_0_5_s"] = s.time_outside_half_s;
  j["time_outside_setpoint_1_s"] = s.time_outside_one_s;
  j["ph_out_max"] = s.ph_out_max;
  j["ph_out_min"] = s.ph_out_min;
  j["af_fict_min"] = s.af_fict_min;  // NaN (null) for the PI baseline
  j["time_setpoint_zero_s"] = s.time_setpoint_zero_s;
  if (sc.options.plant.blender) {
    j["blender"] = {{"iae_true", s.blend_iae_true},
                    {"time_outside_setpoint_0_5_s", s.blend_time_outside_half_s},
                    {"time_outside_setpoint_1_s", s.blend_time_outside_one_s},
                    {"ph_max", s.blend_ph_max},
                    {"ph_min", s.blend_ph_min}};
  }
  j["samples_temperature_outside_273_333_k"] = s.samples_temperature_outside_fit;
  j["influent_concentration_clips"] = s.influent_clips;
  j["influent_flow_clips"] = s.influent_flow_clips;
  j["setpoint_clips"] = s.setpoint_clips;
  j["target_clips"] = s.target_clips;
  j["readings_ph_outside_0_14"] = s.readings_ph_outside_0_14;
  j["wastewater_flow_readings_nonpositive"] = s.wastewater_flow_readings_nonpositive;
  j["base_estimates_negative"] = s.base_estimates_negative;
  j["engine_counters"] = EngineCountersJson(s.engine, sc.options.engine);
  if (s.pi_tuning) {
    nlohmann::ordered_json pi;
    if (s.pi_model) {
      pi["fopdt_gain_ph_per_lpm"] = s.pi_model->gain;
      pi["fopdt_tau_s"] = s.pi_model->tau_s;
      pi["fopdt_theta_s"] = s.pi_model->theta_s;
    }
    pi["kc_lpm_per_ph"] = s.pi_tuning->kc;
    pi["ti_s"] = s.pi_tuning->ti_s;
    j["pi"] = pi;
  }
  j["settings"] = ScenarioSettings(sc);
  return j;
}

}  // namespace pmbc::app
