// The scenario keys of the controller: [controller], [split], [trigger], [estimator] and
// [pi], each with its unit, default, range, source, setter and getter. [docs/scenarios.md]
#include "control/closed_loop.hpp"
#include "model/influent.hpp"
#include "model/instruments.hpp"
#include "model/plant_engine.hpp"
#include "scenario/key_builders.hpp"

// Keys are declared with designated initializers that leave the other members at their
// defaults, which is what -Wmissing-field-initializers warns about.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace pmbc::scenario::detail {

void AddControllerKeys(std::vector<Key>& k) {
  // [controller]
  auto ctl = [](Scenario& s) -> control::SupervisorOptions& { return s.options.controller; };
  k.push_back(Str(
      "controller",
      "kind",
      "W89 ch. 5; issue 4 (PI baseline)",
      "pmbc (the thesis's GMC supervisor) or pi (the conventional baseline)",
      control::kControllerNames.Names(),
      [](Scenario& s, const std::string& v) {
        s.options.controller_kind = control::ParseControllerKind(v);
      },
      [](const Scenario& s) { return control::ToString(s.options.controller_kind); }));
  k.push_back(Num("controller",
                  "setpoint_ph",
                  "pH",
                  "PMBC.BAS Sprvsr: e=7.0D0-ephoutc; W89 6.9: 9 and 5",
                  "effluent pH set point",
                  0.0,
                  14.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).setpoint_ph; }));
  k.push_back(Num("controller",
                  "k1_base",
                  "-",
                  "W89 Eq. 5.2.2; range: 80 times the thesis's 1.25 (above it pH_ss sits on its "
                  "0-14 clip for every |e| > 0.14)",
                  "K1 = k1_base - k1_slope |e|",
                  0.0,
                  100.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.k1_base; }));
  k.push_back(Num("controller",
                  "k1_slope",
                  "1/pH",
                  "W89 Eq. 5.2.2; range: 500 times the thesis's 0.02",
                  "",
                  -10.0,
                  10.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.k1_slope; }));
  k.push_back(Num("controller",
                  "k2_base",
                  "1/s",
                  "W89 Eq. 5.2.3; Table 6.6: 0.014, 0.04, 0.07; range: 140 times the largest",
                  "K2 = k2_base - k2_slope |e|",
                  0.0,
                  10.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.k2_base; }));
  k.push_back(Num("controller",
                  "k2_slope",
                  "1/(pH s)",
                  "W89 Eq. 5.2.3; range: 500 times the thesis's 0.002",
                  "",
                  -1.0,
                  1.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.k2_slope; }));
  k.push_back(Num("controller",
                  "ph_ss_min",
                  "pH",
                  "PMBC.BAS Sprvsr",
                  "clip of the GMC target",
                  0.0,
                  14.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.ph_ss_min; }));
  k.push_back(Num("controller",
                  "ph_ss_max",
                  "pH",
                  "PMBC.BAS Sprvsr",
                  "clip of the GMC target",
                  0.0,
                  14.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.ph_ss_max; }));
  k.push_back(Num("controller",
                  "period_s",
                  "s",
                  "PMBC.BAS Sprvsr: ctldt=1.0D0",
                  "control period",
                  0.2,
                  1e4,
                  [ctl](Scenario& s) -> double& { return ctl(s).gmc.period_s; }));
  k.push_back(Num("controller",
                  "base_flow_max_lpm",
                  "L/min",
                  "PMBC.BAS Sprvsr: 1.5D0",
                  "clip of the base flow set point to [0, max]",
                  1e-9,
                  100.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).base_flow_max_lpm; }));
  k.push_back(Bool("controller",
                   "ratio_between_instants",
                   "W89 5.2 (text); the listing: false",
                   "BF_sp = ratio AF at every pass",
                   [ctl](Scenario& s) -> bool& { return ctl(s).ratio_between_instants; }));
  k.push_back(Str(
      "controller",
      "ssinv_denominator",
      "PMBC.BAS SSINV (undefined kw = 0); SPEC 2.1",
      "listing or correct (Kw 10^p)",
      estimation::kSsinvDenominatorNames.Names(),
      [](Scenario& s, const std::string& v) {
        s.options.controller.ssinv_denominator =
            estimation::kSsinvDenominatorNames.Parse(v, "value");
      },
      [](const Scenario& s) {
        return std::string(
            estimation::kSsinvDenominatorNames.Name(s.options.controller.ssinv_denominator));
      }));
  k.push_back(Num("controller",
                  "mixer_volume_l",
                  "L",
                  "PMBC.BAS: vol=0.02D0 (W89 6.5: the model's 0.02)",
                  "mixer volume the controller assumes (CalBase)",
                  1e-9,
                  1e3,
                  [ctl](Scenario& s) -> double& { return ctl(s).base_balance.mixer_volume_l; }));
  k.push_back(
      Num("controller",
          "base_concentration",
          "mol/L",
          "PMBC.BAS: bc=0.1D0 (W89 6.5: the model's 0.1)",
          "titrant concentration the controller assumes (CalBase, SSINV)",
          1e-9,
          100.0,
          [ctl](Scenario& s) -> double& { return ctl(s).base_balance.base_concentration; }));
  k.push_back(Num("controller",
                  "initial_af",
                  "mol/L",
                  "PMBC.BAS: afic=5.55D-2; range: the influent levels' 0 to 10 mol/L",
                  "model Af at t = 0",
                  0.0,
                  10.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).initial_acid.af; }));
  k.push_back(Num("controller",
                  "initial_dgf",
                  "cal/mol",
                  "PMBC.BAS: gfic=4.75D3; range: the influent levels' 0 to 1e5 cal/mol (AdaptPar "
                  "clamps dGf >= 0; exp(-dGf/RT) stays finite and nonzero from 200 to 400 K)",
                  "model dGf at t = 0",
                  0.0,
                  1e5,
                  [ctl](Scenario& s) -> double& { return ctl(s).initial_acid.dgf; }));
  k.push_back(Num("controller",
                  "initial_setpoint_lpm",
                  "L/min",
                  "PMBC.BAS: ebfsp=1.11D0",
                  "base flow set point at t = 0",
                  0.0,
                  100.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).initial_setpoint_lpm; }));
  // [split]
  k.push_back(Str(
      "split",
      "mode",
      "W89 6.1 (fixed 60/40, the base case); App. G (computed)",
      "fixed: constant from t = 0, no split calculator; computed: the listing's",
      control::kSplitModeNames.Names(),
      [](Scenario& s, const std::string& v) {
        s.options.controller.split.mode = control::ParseSplitMode(v);
      },
      [](const Scenario& s) { return control::ToString(s.options.controller.split.mode); }));
  k.push_back(Num("split",
                  "fixed",
                  "-",
                  "W89 6.1: 60/40; 6.6: 75/25 recommended",
                  "fixed split to mixer 1",
                  1e-9,
                  1.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).split.fixed; }));
  k.push_back(Num("split",
                  "initial",
                  "-",
                  "PMBC.BAS: split=0.75D0",
                  "computed split at t = 0",
                  1e-9,
                  1.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).split.initial; }));
  k.push_back(Num("split",
                  "mid_target_ph",
                  "pH",
                  "PMBC.BAS: SSINV(5.0D0, ...); Table 6.6: 4.0, 3.5",
                  "midpoint target of the split calculator",
                  0.0,
                  14.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).split.mid_target_ph; }));
  k.push_back(Num("split",
                  "min",
                  "-",
                  "PMBC.BAS: 0.6D0",
                  "clip of splitn",
                  0.0,
                  1.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).split.min; }));
  k.push_back(Num("split",
                  "max",
                  "-",
                  "PMBC.BAS: 0.8D0",
                  "clip of splitn",
                  0.0,
                  1.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).split.max; }));
  k.push_back(Num("split",
                  "filter",
                  "-",
                  "PMBC.BAS: split*0.6D0+splitn*0.4D0 (text 6.7: 0.99)",
                  "split = filter split + (1 - filter) splitn",
                  0.0,
                  1.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).split.filter; }));
  // [trigger]
  {
    Key kind{.section = "trigger",
             .name = "kind",
             .type = ValueType::kInteger,
             .source = "W89 Table 6.6 footnote",
             .doc = "1: at every steady instant; 2: once per steady state",
             .min = 1,
             .max = 2};
    kind.set = [](Scenario& s, const Value& v) {
      s.options.controller.trigger.kind = v.integer == 1
                                              ? control::TriggerKind::kEverySteadyInstant
                                              : control::TriggerKind::kOncePerSteadyState;
    };
    kind.get = [](const Scenario& s) {
      return nlohmann::ordered_json(static_cast<int>(s.options.controller.trigger.kind));
    };
    k.push_back(kind);
  }
  auto trg = [](Scenario& s) -> control::TriggerOptions& { return s.options.controller.trigger; };
  k.push_back(Str(
      "trigger",
      "loss",
      "W89 Table 6.6 (sv > 0.22); ch. 7 (|pH - pH_at_ss| > 0.5)",
      "how trigger 2 decides the steady state is lost",
      control::kSteadyStateLossNames.Names(),
      [](Scenario& s, const std::string& v) {
        s.options.controller.trigger.loss = control::kSteadyStateLossNames.Parse(v, "value");
      },
      [](const Scenario& s) {
        return std::string(control::kSteadyStateLossNames.Name(s.options.controller.trigger.loss));
      }));
  k.push_back(Num("trigger",
                  "sv_threshold",
                  "pH",
                  "PMBC.BAS: 0.175 (single); W89 6.1: 0.18",
                  "steady state when sv is below this",
                  0.0,
                  14.0,
                  [trg](Scenario& s) -> double& { return trg(s).sv_threshold; }));
  k.push_back(Num("trigger",
                  "setpoint_change_threshold_lpm",
                  "L/min",
                  "PMBC.BAS: delbfsp < 0.01 (single)",
                  "and the last set-point change below this",
                  0.0,
                  100.0,
                  [trg](Scenario& s) -> double& { return trg(s).setpoint_change_threshold_lpm; }));
  k.push_back(Num("trigger",
                  "sv_lost",
                  "pH",
                  "W89 Table 6.6: 0.22",
                  "trigger 2 (loss sv): lost above this",
                  0.0,
                  14.0,
                  [trg](Scenario& s) -> double& { return trg(s).sv_lost; }));
  k.push_back(Num("trigger",
                  "ph_deviation_lost",
                  "pH",
                  "W89 ch. 7: 0.5",
                  "trigger 2 (loss ph_deviation): lost when |pH_out - pH_at_ss| exceeds this",
                  0.0,
                  14.0,
                  [trg](Scenario& s) -> double& { return trg(s).ph_deviation_lost; }));
  k.push_back(Bool("trigger",
                   "band_exit",
                   "W89 ch. 7",
                   "also parameterize when the filtered effluent leaves setpoint +- band",
                   [trg](Scenario& s) -> bool& { return trg(s).band_exit; }));
  k.push_back(Num("trigger",
                  "band",
                  "pH",
                  "W89 ch. 7: +-1",
                  "half-width of the band",
                  0.0,
                  14.0,
                  [trg](Scenario& s) -> double& { return trg(s).band; }));
  k.push_back(Bool("trigger",
                   "band_every_instant",
                   "W89 ch. 7 (option)",
                   "parameterize at every control instant outside the band, not once per exit",
                   [trg](Scenario& s) -> bool& { return trg(s).band_every_instant; }));
  k.push_back(Bool("trigger",
                   "keep_integral",
                   "W89 ch. 7; the listing zeroes it",
                   "keep the integral of the control law at a parameterization",
                   [trg](Scenario& s) -> bool& { return trg(s).keep_integral; }));
  k.push_back(Num("trigger",
                  "filter_alpha",
                  "-",
                  "PMBC.BAS Sprvsr: a2=0.3D0",
                  "a2 of the variance filter",
                  1e-12,
                  1.0,
                  [trg](Scenario& s) -> double& { return trg(s).filter_alpha; }));
  k.push_back(Num("trigger",
                  "xf_initial",
                  "pH",
                  "PMBC.BAS: xf=7.0D0",
                  "filtered effluent pH at t = 0",
                  0.0,
                  14.0,
                  [trg](Scenario& s) -> double& { return trg(s).xf_initial; }));
  k.push_back(Num("trigger",
                  "vf_initial",
                  "pH^2",
                  "PMBC.BAS: vf=0.15D0",
                  "filtered variance at t = 0",
                  0.0,
                  100.0,
                  [trg](Scenario& s) -> double& { return trg(s).vf_initial; }));
  // [estimator]
  k.push_back(Str(
      "estimator",
      "kind",
      "PMBC.BAS AdaptPar; docs/estimation.md (ceres)",
      "thesis (AdaptPar as printed) or ceres (weighted least squares, bounds, covariance)",
      control::kEstimatorNames.Names(),
      [](Scenario& s, const std::string& v) {
        s.options.controller.estimator_kind = control::ParseEstimatorKind(v);
      },
      [](const Scenario& s) { return control::ToString(s.options.controller.estimator_kind); }));
  k.push_back(Str(
      "estimator",
      "residual",
      "W89 App. F (inverted); docs/estimation.md (ph)",
      "ceres: inverted (the thesis's S) or ph (model pH - reading, over ph_sd)",
      estimation::kResidualNames.Names(),
      [](Scenario& s, const std::string& v) {
        s.options.controller.ceres.residual = estimation::ParseResidualKind(v);
      },
      [](const Scenario& s) { return estimation::ToString(s.options.controller.ceres.residual); }));
  k.push_back(Str(
      "estimator",
      "loss",
      "docs/estimation.md",
      "ceres: trivial, huber or cauchy",
      estimation::kLossNames.Names(),
      [](Scenario& s, const std::string& v) {
        s.options.controller.ceres.loss = estimation::ParseLossKind(v);
      },
      [](const Scenario& s) { return estimation::ToString(s.options.controller.ceres.loss); }));
  k.push_back(Num("estimator",
                  "loss_scale",
                  "residual units",
                  "docs/estimation.md",
                  "ceres: robust loss scale a",
                  1e-12,
                  1e12,
                  [ctl](Scenario& s) -> double& { return ctl(s).ceres.loss_scale; }));
  k.push_back(
      Num("estimator",
          "ph_sd",
          "pH",
          FormatNumber(model::kPhMeterSd) + " 0.6 / sqrt(1 - 0.16): the filtered readings' sd",
          "ceres, ph residual: sd of the readings fitted",
          1e-6,
          14.0,
          [ctl](Scenario& s) -> double& { return ctl(s).ceres.ph_sd; }));
  k.push_back(Str(
      "estimator",
      "start",
      "docs/estimation.md",
      "ceres: closed-form (2x2 weighted linear least squares) or previous (the model in force)",
      estimation::kStartNames.Names(),
      [](Scenario& s, const std::string& v) {
        s.options.controller.ceres.start = estimation::kStartNames.Parse(v, "value");
      },
      [](const Scenario& s) {
        return std::string(estimation::kStartNames.Name(s.options.controller.ceres.start));
      }));
  {
    Key w{.section = "estimator",
          .name = "weights",
          .type = ValueType::kNumbers,
          .source =
              "PMBC.BAS: wf=0.333333D0; W89 6.8: 0.25/0.25/0.5, 0.1/0.4/0.5; max: relative "
              "weights (1e6 to 1 already ignores a point)",
          .doc = "weights of influent, midpoint, effluent (both estimators)",
          .min = 0.0,
          .max = 1e6,
          .length = 3};
    w.set = [](Scenario& s, const Value& v) {
      if (v.numbers[0] + v.numbers[1] + v.numbers[2] <= 0.0)
        throw io::InputError("at least one weight must be > 0");
      s.options.controller.estimator.weights = {v.numbers[0], v.numbers[1], v.numbers[2]};
    };
    w.get = [](const Scenario& s) {
      return nlohmann::ordered_json(s.options.controller.estimator.weights);
    };
    k.push_back(w);
  }
  {
    Key it{.section = "estimator",
           .name = "max_iterations",
           .type = ValueType::kInteger,
           .source = "PMBC.BAS AdaptPar: FOR i = 1 TO 75",
           .doc = "thesis: Newton iterations on Af",
           .min = 1,
           .max = 1e6};
    it.set = [](Scenario& s, const Value& v) {
      s.options.controller.estimator.max_iterations = static_cast<int>(v.integer);
    };
    it.get = [](const Scenario& s) {
      return nlohmann::ordered_json(s.options.controller.estimator.max_iterations);
    };
    k.push_back(it);
  }
  k.push_back(Num("estimator",
                  "tolerance",
                  "mol/L",
                  "PMBC.BAS AdaptPar: 1D-12",
                  "thesis: stop when |dAf| is below",
                  0.0,
                  1.0,
                  [ctl](Scenario& s) -> double& { return ctl(s).estimator.tolerance; }));
  // [pi]
  auto pi = [](Scenario& s) -> control::PiOptions& { return s.options.pi; };
  k.push_back(Num("pi",
                  "kc",
                  "L/min per pH",
                  "pmbc baseline: SIMC on an FOPDT step test; range: the 100 L/min base flow's "
                  "reach per pH",
                  "PI gain; leave unset to tune",
                  -100.0,
                  100.0,
                  [pi](Scenario& s) -> double& { return pi(s).kc; }));
  k.push_back(Num("pi",
                  "ti_s",
                  "s",
                  "pmbc baseline: SIMC; max: the longest run (run.duration_s)",
                  "PI integral time; leave unset to tune",
                  1e-9,
                  1e6,
                  [pi](Scenario& s) -> double& { return pi(s).ti_s; }));
  k.push_back(Num("pi",
                  "tauc_s",
                  "s",
                  "SIMC: tauc = theta when unset; max: the longest run (run.duration_s)",
                  "SIMC closed-loop time constant",
                  1e-9,
                  1e6,
                  [pi](Scenario& s) -> double& { return pi(s).tauc_s; }));
}

}  // namespace pmbc::scenario::detail
