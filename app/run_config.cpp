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

void SetEstimator(const RunConfig& c, control::SupervisorOptions& k) {
  try {
    k.estimator_kind = control::ParseEstimatorKind(c.estimator);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--estimator: ") + e.what());
  }
  const bool ceres_flag_given = !c.residual.empty() || !c.loss.empty() ||
                                !std::isnan(c.loss_scale) || !std::isnan(c.ph_sd) ||
                                !c.ceres_start.empty();
  if (k.estimator_kind == control::EstimatorKind::kThesis) {
    if (ceres_flag_given) {
      throw InputError(
          "--residual, --loss, --loss-scale, --ph-sd and --ceres-start apply to --estimator "
          "ceres only");
    }
    return;
  }
  estimation::EstimatorOptions& e = k.ceres;
  e.weights = k.estimator.weights;  // --weights serves both estimators
  try {
    if (!c.residual.empty()) e.residual = estimation::ParseResidualKind(c.residual);
    if (!c.loss.empty()) e.loss = estimation::ParseLossKind(c.loss);
  } catch (const std::invalid_argument& err) {
    throw InputError(std::string("--residual/--loss: ") + err.what());
  }
  if (c.ceres_start == "previous") {
    e.start = estimation::StartKind::kGiven;
  } else if (!c.ceres_start.empty() && c.ceres_start != "closed-form") {
    throw InputError("--ceres-start '" + c.ceres_start + "'; choose closed-form or previous");
  }
  if (!std::isnan(c.loss_scale)) {
    if (!(c.loss_scale > 0.0) || !std::isfinite(c.loss_scale)) {
      std::ostringstream os;
      os << "--loss-scale " << c.loss_scale << " must be finite and > 0";
      throw InputError(os.str());
    }
    e.loss_scale = c.loss_scale;
  }
  if (!std::isnan(c.ph_sd)) {
    RequireRange(c.ph_sd, 1e-6, 14.0, "--ph-sd", "pH");
    e.ph_sd = c.ph_sd;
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
  sub.add_option("--estimator", c.estimator,
                 "parameter estimator: thesis (AdaptPar as printed) or ceres (weighted least "
                 "squares with Ceres; a fit other than converged keeps the previous model)")
      ->capture_default_str();
  sub.add_option("--residual", c.residual,
                 "ceres only: inverted (the thesis's S, default) or ph (model pH - reading, "
                 "over --ph-sd)");
  sub.add_option("--loss", c.loss, "ceres only: trivial (default), huber or cauchy");
  sub.add_option("--loss-scale", c.loss_scale,
                 "ceres only: robust loss scale, in residual units (sd for ph, L/mol for "
                 "inverted); default 1");
  sub.add_option("--ph-sd", c.ph_sd,
                 "ceres only: sd of the filtered readings the ph residual divides by [pH]; "
                 "default 0.0785584 = 0.12 * 0.6 / sqrt(1 - 0.4^2)");
  sub.add_option("--ceres-start", c.ceres_start,
                 "ceres only: closed-form (the inverted residual's 2x2 linear least squares, "
                 "default) or previous (the controller's current model)");
}

RunSetup MakeRunSetup(const RunConfig& c) {
  RunSetup s;
  control::ClosedLoopOptions& o = s.options;
  if (c.scenario == "regulatory") {
    o.influent = model::RegulatorySchedule();
  } else if (c.scenario == "step") {
    o.influent = model::StepSchedule();
  } else if (c.scenario == "ramp") {
    try {
      o.influent = model::RampSchedule(model::ParseRampReading(c.ramp_reading));
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--ramp-reading: ") + e.what());
    }
  } else {
    throw InputError("--scenario '" + c.scenario + "' is not a built-in scenario; choose regulatory, step or ramp");
  }
  try {
    o.engine = model::ParseEngineKind(c.engine);
    s.rng = model::ParseRandomKind(c.rng);
    o.controller.split.mode = control::ParseSplitMode(c.split_mode);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--engine/--rng/--split: ") + e.what());
  }
  if (c.seed < 0) throw InputError("--seed " + std::to_string(c.seed) + " must be >= 0");
  if (s.rng == model::RandomKind::kQBasic && c.seed > 9007199254740992LL) {
    throw InputError("--seed: RANDOMIZE takes a double; use a seed below 2^53");
  }
  RequireRange(c.fixed_split, 0.0, 1.0, "--fixed-split", "");
  RequireRange(c.initial_split, 0.0, 1.0, "--initial-split", "");
  RequireRange(c.setpoint, 0.0, 14.0, "--setpoint", "pH");
  RequireRange(c.mid_target, 0.0, 14.0, "--mid-target", "pH");
  RequireRange(c.k2, -1.0, 1.0, "--k2", "1/s");
  RequireRange(c.duration_s, 0.4, 1.0e6, "--duration", "s");
  RequireRange(c.sv_threshold, 0.0, 14.0, "--sv-threshold", "pH");
  RequireRange(c.split_filter, 0.0, 1.0, "--split-filter", "");
  if (c.fixed_split == 0.0) throw InputError("--fixed-split must be > 0");
  o.controller.split.fixed = c.fixed_split;
  o.controller.split.initial = c.initial_split;
  o.controller.split.mid_target_ph = c.mid_target;
  o.controller.split.filter = c.split_filter;
  o.controller.estimator.weights = ParseWeights(c.weights);
  o.controller.gmc.k2_base = c.k2;
  o.controller.setpoint_ph = c.setpoint;
  o.controller.trigger.sv_threshold = c.sv_threshold;
  o.controller.ratio_between_instants = c.ratio_between_instants;
  if (c.ssinv_denominator == "listing") {
    o.controller.ssinv_denominator = estimation::SsinvDenominator::kListing;
  } else if (c.ssinv_denominator == "correct") {
    o.controller.ssinv_denominator = estimation::SsinvDenominator::kCorrect;
  } else {
    throw InputError("--ssinv-denominator '" + c.ssinv_denominator + "'; choose listing or correct");
  }
  o.duration_s = c.duration_s;
  SetEstimator(c, o.controller);
  if (auto err = control::Validate(o)) throw InputError(*err);
  return s;
}

nlohmann::ordered_json SummaryJson(const RunConfig& c,
                                   const RunSetup& setup,
                                   const control::ClosedLoopSummary& s) {
  nlohmann::ordered_json j;
  j["pmbc_version"] = PMBC_VERSION;
  j["status"] = "ok";
  j["scenario"] = c.scenario;
  j["engine"] = c.engine;
  j["seed"] = c.seed;
  j["rng"] = model::ToString(setup.rng);
  j["iae"] = s.iae;
  j["iae_0_1700"] = s.iae_0_1700;
  j["iae_true"] = s.iae_true;
  j["estimator"] = control::ToString(setup.options.controller.estimator_kind);
  j["adaptpar_calls"] = s.adaptpar_calls;
  j["adaptpar_not_converged"] = s.adaptpar_not_converged;
  j["fits"] = {{"total", s.fits.Total()},
               {"converged", s.fits.converged},
               {"on_bound", s.fits.on_bound},
               {"rank_deficient", s.fits.rank_deficient},
               {"failed", s.fits.failed},
               {"kept_previous", s.fits.kept_previous}};
  j["parameterization_episodes"] = s.parameterization_episodes;
  j["control_instants"] = s.control_instants;
  j["passes"] = s.passes;
  j["base_used_l"] = s.base_used_l;
  j["base_used_mol"] = s.base_used_mol;
  j["time_outside_setpoint_0_5_s"] = s.time_outside_half_s;
  j["time_outside_setpoint_1_s"] = s.time_outside_one_s;
  j["samples_temperature_outside_273_333_k"] = s.samples_temperature_outside_fit;
  j["influent_concentration_clips"] = s.influent_clips;
  j["engine_counters"] = {{"steps", s.engine.steps},
                          {"newton_iterations", s.engine.newton_iterations},
                          {"newton_singular_restarts", s.engine.singular_restarts},
                          {"newton_negative_restarts", s.engine.negative_restarts},
                          {"newton_not_converged", s.engine.not_converged}};
  const control::SupervisorOptions& k = setup.options.controller;
  j["settings"] = {
      {"split", control::ToString(k.split.mode)},
      {"fixed_split", k.split.fixed},
      {"initial_split", k.split.initial},
      {"split_filter", k.split.filter},
      {"mid_target_ph", k.split.mid_target_ph},
      {"weights", k.estimator.weights},
      {"k1_base", k.gmc.k1_base},
      {"k1_slope", k.gmc.k1_slope},
      {"k2_base", k.gmc.k2_base},
      {"k2_slope", k.gmc.k2_slope},
      {"setpoint_ph", k.setpoint_ph},
      {"trigger", 1},
      {"sv_threshold", k.trigger.sv_threshold},
      {"setpoint_change_threshold_lpm", k.trigger.setpoint_change_threshold_lpm},
      {"ssinv_denominator", c.ssinv_denominator},
      {"ratio_between_instants", k.ratio_between_instants},
      {"ramp_reading", c.scenario == "ramp" ? c.ramp_reading : "n/a"},
      {"duration_s", setup.options.duration_s},
      {"dt_s", setup.options.plant.dt_s},
      {"iae_start_s", setup.options.iae_start_s},
      {"plant_mixer_volume_l", setup.options.plant.mixer_volume_l},
      {"plant_base_concentration_mol_per_l", setup.options.plant.base_concentration},
      {"controller_mixer_volume_l", k.base_balance.mixer_volume_l},
      {"controller_base_concentration_mol_per_l", k.base_balance.base_concentration},
      {"ph_lag", setup.options.instruments.ph_lag},
      {"flow_lag", setup.options.instruments.flow_lag},
      {"ph_noise_sd", setup.options.instruments.ph_noise_sd}};
  if (k.estimator_kind == control::EstimatorKind::kCeres) {
    const estimation::EstimatorOptions& e = k.ceres;
    j["settings"]["ceres"] = {
        {"residual", estimation::ToString(e.residual)},
        {"loss", estimation::ToString(e.loss)},
        {"loss_scale", e.loss_scale},
        {"ph_sd", e.ph_sd},
        {"start", e.start == estimation::StartKind::kClosedForm ? "closed-form" : "previous"},
        {"weights", e.weights},
        {"af_bounds_mol_per_l", {e.bounds.af_min, e.bounds.af_max}},
        {"dgf_bounds_cal_per_mol", {e.bounds.dgf_min, e.bounds.dgf_max}},
        {"max_iterations", e.max_iterations}};
  }
  return j;
}

}  // namespace pmbc::app
