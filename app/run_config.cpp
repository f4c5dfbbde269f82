#include "run_config.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cli_error.hpp"
#include "model/influent.hpp"

namespace pmbc::app {
namespace {

std::array<double, 3> ParseWeights(const std::string& text) {
  std::array<double, 3> w{};
  std::size_t pos = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t end = i < 2 ? text.find(',', pos) : text.size();
    if (end == std::string::npos) {
      throw InputError("--weights '" + text +
                       "': expected three comma-separated numbers, e.g. 0.25,0.25,0.5");
    }
    const std::string cell = text.substr(pos, end - pos);
    double v = 0.0;
    const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
    if (cell.empty() || r.ec != std::errc() || r.ptr != cell.data() + cell.size() ||
        !std::isfinite(v) || v < 0.0) {
      throw InputError("--weights '" + text + "': weight " + std::to_string(i + 1) + " ('" + cell +
                       "') is not a non-negative number");
    }
    w[static_cast<std::size_t>(i)] = v;
    pos = end + 1;
  }
  if (w[0] + w[1] + w[2] <= 0.0) throw InputError("--weights: at least one weight must be > 0");
  return w;
}

void RequireRange(double v, double lo, double hi, const char* flag, const char* unit) {
  if (!(v >= lo && v <= hi)) {
    std::ostringstream os;
    os << flag << " " << v << " " << unit << " is outside " << lo << " to " << hi;
    throw InputError(os.str());
  }
}

}  // namespace

void AddRunConfigOptions(CLI::App& sub, RunConfig& c) {
  sub.add_option("--scenario", c.scenario, "regulatory (6.1), step (6.2) or ramp (6.3)")
      ->capture_default_str();
  sub.add_option("--engine", c.engine, "plant engine: thesis (explicit Euler, the listing)")
      ->capture_default_str();
  sub.add_option("--seed", c.seed, "random seed (RANDOMIZE seed for qbasic); thesis: 747 137 274 3117")
      ->capture_default_str();
  sub.add_option("--rng", c.rng, "random stream: qbasic (the thesis's RND) or pcg64")
      ->capture_default_str();
  sub.add_option("--split", c.split_mode,
                 "fixed (constant from t = 0, no split calculator) or computed (Appendix G)")
      ->capture_default_str();
  sub.add_option("--fixed-split", c.fixed_split, "split of a fixed split, fraction to mixer 1 [-]")
      ->capture_default_str();
  sub.add_option("--initial-split", c.initial_split, "computed split's starting value [-]")
      ->capture_default_str();
  sub.add_option("--weights", c.weights, "AdaptPar weights of influent,midpoint,effluent")
      ->capture_default_str();
  sub.add_option("--k2", c.k2, "K2 intercept [1/s] (K2 = k2 - 0.002 |e|)")->capture_default_str();
  sub.add_option("--setpoint", c.setpoint, "effluent pH set point [pH]")->capture_default_str();
  sub.add_option("--mid-target", c.mid_target, "midpoint pH target of the computed split [pH]")
      ->capture_default_str();
  sub.add_option("--duration", c.duration_s, "simulated time D [s]: round(D/0.2) - 1 passes")
      ->capture_default_str();
  sub.add_option("--ramp-reading", c.ramp_reading,
                 "ramp end values: table (weak acid 0.041), text (percentages) or table-ocr")
      ->capture_default_str();
  sub.add_flag("--ratio-between-instants", c.ratio_between_instants,
               "the text's ratio action: BF_sp = ratio AF at every pass (default: the listing's)");
  sub.add_option("--ssinv-denominator", c.ssinv_denominator,
                 "listing (its undefined kw = 0) or correct (Kw 10^p)")
      ->capture_default_str();
  sub.add_option("--sv-threshold", c.sv_threshold,
                 "steady-state threshold on sv [pH] (code 0.175 single; text 0.18)")
      ->capture_default_str();
  sub.add_option("--split-filter", c.split_filter,
                 "computed split filter: split = f split + (1-f) splitn (code 0.6; text 0.99)")
      ->capture_default_str();
  sub.add_option("--controller", c.controller, "pmbc (the thesis's GMC supervisor) or pi (baseline)")
      ->capture_default_str();
  sub.add_option("--trigger", c.trigger, "parameterization trigger: 1 (every steady instant) or 2")
      ->capture_default_str();
  sub.add_flag("--blender", c.blender, "add the finishing blender of section 6.4 after mixer 2");
}

void RecordGivenFlags(const CLI::App& sub, RunConfig& cfg) {
  for (const CLI::Option* o : sub.get_options()) {
    if (o->count() > 0) cfg.given.insert("--" + o->get_single_name());
  }
}

RunSetup MakeRunSetup(const RunConfig& c) {
  RunSetup setup;
  Scenario& sc = setup.scenario;
  sc = IsBuiltinScenario(c.scenario) ? BuiltinScenario(c.scenario) : LoadScenarioFile(c.scenario);
  control::ClosedLoopOptions& o = sc.options;
  control::SupervisorOptions& k = o.controller;
  auto given = [&c](const char* flag) { return c.given.count(flag) > 0; };
  try {
    if (given("--engine")) o.engine = model::ParseEngineKind(c.engine);
    if (given("--rng")) sc.rng = model::ParseRandomKind(c.rng);
    if (given("--split")) k.split.mode = control::ParseSplitMode(c.split_mode);
    if (given("--controller")) o.controller_kind = control::ParseControllerKind(c.controller);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  if (given("--seed")) {
    if (c.seed < 0) throw InputError("--seed " + std::to_string(c.seed) + " must be >= 0");
    if (c.seed > 9007199254740992LL) throw InputError("--seed must be below 2^53");
    sc.seed = c.seed;
  }
  if (given("--ramp-reading")) {
    if (o.influent.profile != model::InfluentProfile::kRamp) {
      throw InputError("--ramp-reading applies only to a ramp scenario");
    }
    SetRampReading(sc, c.ramp_reading);
  }
  if (given("--fixed-split")) {
    RequireRange(c.fixed_split, 1e-9, 1.0, "--fixed-split", "");
    k.split.fixed = c.fixed_split;
  }
  if (given("--initial-split")) {
    RequireRange(c.initial_split, 1e-9, 1.0, "--initial-split", "");
    k.split.initial = c.initial_split;
  }
  if (given("--setpoint")) {
    RequireRange(c.setpoint, 0.0, 14.0, "--setpoint", "pH");
    k.setpoint_ph = c.setpoint;
  }
  if (given("--mid-target")) {
    RequireRange(c.mid_target, 0.0, 14.0, "--mid-target", "pH");
    k.split.mid_target_ph = c.mid_target;
  }
  if (given("--k2")) {
    RequireRange(c.k2, -1.0, 1.0, "--k2", "1/s");
    k.gmc.k2_base = c.k2;
  }
  if (given("--duration")) {
    RequireRange(c.duration_s, 0.4, 1.0e6, "--duration", "s");
    o.duration_s = c.duration_s;
  }
  if (given("--sv-threshold")) {
    RequireRange(c.sv_threshold, 0.0, 14.0, "--sv-threshold", "pH");
    k.trigger.sv_threshold = c.sv_threshold;
  }
  if (given("--split-filter")) {
    RequireRange(c.split_filter, 0.0, 1.0, "--split-filter", "");
    k.split.filter = c.split_filter;
  }
  if (given("--weights")) k.estimator.weights = ParseWeights(c.weights);
  if (given("--ratio-between-instants")) k.ratio_between_instants = c.ratio_between_instants;
  if (given("--blender")) o.plant.blender = c.blender;
  if (given("--trigger")) {
    if (c.trigger != 1 && c.trigger != 2) {
      throw InputError("--trigger " + std::to_string(c.trigger) + ": choose 1 or 2");
    }
    k.trigger.kind = c.trigger == 1 ? control::TriggerKind::kEverySteadyInstant
                                    : control::TriggerKind::kOncePerSteadyState;
  }
  if (given("--ssinv-denominator")) {
    if (c.ssinv_denominator == "listing") {
      k.ssinv_denominator = estimation::SsinvDenominator::kListing;
    } else if (c.ssinv_denominator == "correct") {
      k.ssinv_denominator = estimation::SsinvDenominator::kCorrect;
    } else {
      throw InputError("--ssinv-denominator '" + c.ssinv_denominator + "'; choose listing or correct");
    }
  }
  FinishScenario(sc);
  if (auto err = control::Validate(o)) throw InputError(*err);
  return setup;
}

nlohmann::ordered_json SummaryJson(const RunConfig& c,
                                   const RunSetup& setup,
                                   const control::ClosedLoopSummary& s) {
  const Scenario& sc = setup.scenario;
  nlohmann::ordered_json j;
  j["pmbc_version"] = PMBC_VERSION;
  j["status"] = "ok";
  j["scenario"] = sc.name;
  j["scenario_source"] = c.scenario;
  j["engine"] = model::ToString(sc.options.engine);
  j["controller"] = control::ToString(sc.options.controller_kind);
  j["seed"] = sc.seed;
  j["rng"] = model::ToString(sc.rng);
  j["iae"] = s.iae;
  j["iae_0_1700"] = s.iae_0_1700;
  j["iae_true"] = s.iae_true;
  j["adaptpar_calls"] = s.adaptpar_calls;
  j["adaptpar_not_converged"] = s.adaptpar_not_converged;
  j["parameterization_episodes"] = s.parameterization_episodes;
  j["control_instants"] = s.control_instants;
  j["passes"] = s.passes;
  j["base_used_l"] = s.base_used_l;
  j["base_used_mol"] = s.base_used_mol;
  j["time_outside_setpoint_0_5_s"] = s.time_outside_half_s;
  j["time_outside_setpoint_1_s"] = s.time_outside_one_s;
  if (sc.options.plant.blender) {
    j["blender"] = {{"iae_true", s.blend_iae_true},
                    {"time_outside_setpoint_0_5_s", s.blend_time_outside_half_s},
                    {"time_outside_setpoint_1_s", s.blend_time_outside_one_s}};
  }
  j["samples_temperature_outside_273_333_k"] = s.samples_temperature_outside_fit;
  j["influent_concentration_clips"] = s.influent_clips;
  j["engine_counters"] = {{"steps", s.engine.steps},
                          {"newton_iterations", s.engine.newton_iterations},
                          {"newton_singular_restarts", s.engine.singular_restarts},
                          {"newton_negative_restarts", s.engine.negative_restarts},
                          {"newton_not_converged", s.engine.not_converged}};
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
