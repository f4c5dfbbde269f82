#include "scenario/measures.hpp"

#include <cmath>

namespace pmbc::scenario {

const std::vector<Measure>& Measures() {
  static const std::vector<Measure> measures = {
      {"iae",
       "/iae",
       false,
       "pH s",
       "IAE of the measured effluent, control instants after run.iae_start_s"},
      {"iae_0_1700",
       "/iae_0_1700",
       false,
       "pH s",
       "the same up to run.iae_alt_end_s (W89 6.5: 0-1700 s)"},
      {"iae_true", "/iae_true", false, "pH s", "IAE of the true effluent pH (no noise floor)"},
      {"adaptpar_calls", "/adaptpar_calls", true, "-", "AdaptPar calls"},
      {"adaptpar_not_converged",
       "/adaptpar_not_converged",
       true,
       "-",
       "AdaptPar calls that did not converge"},
      {"parameterization_episodes",
       "/parameterization_episodes",
       true,
       "-",
       "runs of consecutive control instants with AdaptPar"},
      {"fits_on_bound",
       "/fits/on_bound",
       true,
       "-",
       "parameterizations ending on a bound (AdaptPar: exp(dGf/RT) raised to 1, dGf = 0)"},
      {"control_instants", "/control_instants", true, "-", "control instants"},
      {"passes", "/passes", true, "-", "0.2 s passes"},
      {"base_used_l", "/base_used_l", false, "L", "titrant through the valve"},
      {"base_used_mol", "/base_used_mol", false, "mol", "titrant through the valve"},
      {"time_outside_setpoint_0_5_s",
       "/time_outside_setpoint_0_5_s",
       false,
       "s",
       "true effluent outside setpoint +- 0.5"},
      {"time_outside_setpoint_1_s",
       "/time_outside_setpoint_1_s",
       false,
       "s",
       "true effluent outside setpoint +- 1"},
      {"ph_out_max",
       "/ph_out_max",
       false,
       "pH",
       "highest true effluent pH over the run (W89 6.2: near 12.3)"},
      {"ph_out_min",
       "/ph_out_min",
       false,
       "pH",
       "lowest true effluent pH over the run (W89 6.2: near 4.5)"},
      {"af_fict_min",
       "/af_fict_min",
       false,
       "mol/L",
       "lowest fictitious-acid Af of the model over the run (negative: the fit failed; empty for "
       "PI)"},
      {"time_setpoint_zero_s",
       "/time_setpoint_zero_s",
       false,
       "s",
       "time with the base flow set point at 0 L/min"},
      {"blender_iae_true",
       "/blender/iae_true",
       false,
       "pH s",
       "with a blender: IAE of its true pH (else empty)"},
      {"blender_time_outside_setpoint_0_5_s",
       "/blender/time_outside_setpoint_0_5_s",
       false,
       "s",
       "with a blender: its true pH outside setpoint +- 0.5"},
      {"blender_time_outside_setpoint_1_s",
       "/blender/time_outside_setpoint_1_s",
       false,
       "s",
       "with a blender: its true pH outside setpoint +- 1"},
      {"blender_ph_max",
       "/blender/ph_max",
       false,
       "pH",
       "with a blender: highest true pH leaving it"},
      {"blender_ph_min",
       "/blender/ph_min",
       false,
       "pH",
       "with a blender: lowest true pH leaving it"},
      {"samples_temperature_outside_273_333_k",
       "/samples_temperature_outside_273_333_k",
       true,
       "-",
       "passes with a temperature outside the Kw fit"},
      {"influent_concentration_clips",
       "/influent_concentration_clips",
       true,
       "-",
       "influent concentrations clipped at zero"},
      {"engine_steps", "/engine_counters/steps", true, "-", "engine counter: passes"},
      {"newton_iterations",
       "/engine_counters/newton_iterations",
       true,
       "-",
       "engine counter: Newton steps"},
      {"newton_singular_restarts",
       "/engine_counters/newton_singular_restarts",
       true,
       "-",
       "engine counter: det = 0 restarts"},
      {"newton_negative_restarts",
       "/engine_counters/newton_negative_restarts",
       true,
       "-",
       "engine counter: [H+] < 0 restarts"},
      {"newton_not_converged",
       "/engine_counters/newton_not_converged",
       true,
       "-",
       "engine counter: solves that hit the pass limit"},
  };
  return measures;
}

const Measure* FindMeasure(const std::string& name) {
  for (const Measure& m : Measures()) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

std::string MeasureNames() {
  std::string list;
  for (const Measure& m : Measures()) list += (list.empty() ? "" : ", ") + m.name;
  return list;
}

std::optional<double> MeasureValue(const nlohmann::ordered_json& summary, const Measure& m) {
  const nlohmann::ordered_json::json_pointer ptr(m.pointer);
  if (!summary.contains(ptr)) return std::nullopt;
  const auto& v = summary.at(ptr);
  if (!v.is_number()) return std::nullopt;
  const double x = v.get<double>();
  if (!std::isfinite(x)) return std::nullopt;
  return x;
}

}  // namespace pmbc::scenario
