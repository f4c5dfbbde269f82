#include "scenario/run_summary.hpp"

#include <cmath>

#include "io/provenance.hpp"

namespace pmbc::scenario {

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

void AddProvenance(nlohmann::ordered_json& j) {
  for (std::string_view key : io::kProvenanceKeys)
    j[std::string(key)] = std::string(io::ProvenanceValue(key));
}

nlohmann::ordered_json FailureJson(const model::EngineFailureInfo& f, bool blender) {
  nlohmann::ordered_json state;
  state["midpoint"] = VesselJson(f.state.mixers[0]);
  state["effluent"] = VesselJson(f.state.mixers[1]);
  if (blender) state["blender"] = VesselJson(f.state.blender);
  nlohmann::ordered_json ph = {
      {"influent", Number(f.ph[0])}, {"midpoint", Number(f.ph[1])}, {"effluent", Number(f.ph[2])}};
  if (blender) ph["blender"] = Number(f.ph[3]);
  state["ph"] = ph;
  return {{"engine", f.engine},
          {"call", f.call},
          {"sample", f.sample},
          {"time_s", f.time_s},
          {"flag", f.flag},
          {"flag_name", f.flag_name},
          {"message", f.message},
          {"state", state}};
}

nlohmann::ordered_json SummaryJson(const std::string& scenario_source,
                                   const Scenario& sc,
                                   const control::ClosedLoopSummary& s,
                                   const model::EngineFailureInfo* failure) {
  nlohmann::ordered_json j;
  AddProvenance(j);
  j["status"] = failure ? "failed" : "ok";
  if (failure) j["failure"] = FailureJson(*failure, sc.options.plant.blender);
  j["scenario"] = sc.name;
  j["scenario_source"] = scenario_source;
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

nlohmann::ordered_json ReplaySummaryJson(const std::string& inputs,
                                         model::EngineKind kind,
                                         const model::EngineOptions& options,
                                         int substeps,
                                         std::size_t passes,
                                         const model::EngineStats& stats,
                                         bool blender,
                                         const model::EngineFailureInfo* failure) {
  nlohmann::ordered_json j;
  AddProvenance(j);
  j["status"] = failure ? "failed" : "ok";
  if (failure) j["failure"] = FailureJson(*failure, blender);
  j["engine"] = model::ToString(kind);
  j["inputs"] = inputs;
  j["passes"] = passes;
  if (kind == model::EngineKind::kThesis) {
    j["euler_substeps"] = substeps;
    Scenario flags = BuiltinScenario("step");
    flags.options.engine_options = options;
    j["thesis"] = ScenarioSettings(flags)["thesis"];
  }
  j["engine_counters"] = EngineCountersJson(stats, kind);
  if (kind == model::EngineKind::kIda) {
    Scenario flags = BuiltinScenario("step");
    flags.options.engine_options.ida = options.ida;
    j["ida"] = ScenarioSettings(flags)["ida"];
  }
  return j;
}

}  // namespace pmbc::scenario
