#include "control/supervisor.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "estimation/estimator_step.hpp"

namespace pmbc::control {
namespace {

// The base flow set point clipped to [0, max] [PMBC.BAS Sprvsr]; `clipped` is set when it was.
void ClipSetpoint(double& setpoint_lpm, double max_lpm, bool& clipped) {
  if (setpoint_lpm < 0.0) {
    setpoint_lpm = 0.0;
    clipped = true;
  } else if (setpoint_lpm > max_lpm) {
    setpoint_lpm = max_lpm;
    clipped = true;
  }
}

}  // namespace

std::optional<std::string> Validate(const GmcOptions& o) {
  if (!(o.period_s > 0.0)) return "gmc period must be > 0 s";
  if (!(o.ph_ss_min < o.ph_ss_max)) return "gmc pH_ss clip needs min < max";
  if (!std::isfinite(o.k1_base) || !std::isfinite(o.k2_base) || !std::isfinite(o.k1_slope) ||
      !std::isfinite(o.k2_slope)) {
    return "gmc gains must be finite";
  }
  return std::nullopt;
}

void FitCounts::Count(estimation::EstimationStatus status) {
  switch (status) {
    case estimation::EstimationStatus::kConverged:
      ++converged;
      break;
    case estimation::EstimationStatus::kOnBound:
      ++on_bound;
      break;
    case estimation::EstimationStatus::kRankDeficient:
      ++rank_deficient;
      break;
    case estimation::EstimationStatus::kFailed:
      ++failed;
      break;
  }
}

std::optional<std::string> Validate(const SupervisorOptions& o) {
  std::ostringstream os;
  if (!(o.setpoint_ph >= 0.0 && o.setpoint_ph <= 14.0)) {
    os << "setpoint " << o.setpoint_ph << " pH is outside 0-14";
    return os.str();
  }
  if (auto g = Validate(o.gmc)) return g;
  if (!(o.split.fixed > 0.0 && o.split.fixed <= 1.0)) {
    os << "fixed split " << o.split.fixed << " must lie in (0, 1]";
    return os.str();
  }
  if (!(o.split.initial > 0.0 && o.split.initial <= 1.0)) {
    os << "initial split " << o.split.initial << " must lie in (0, 1]";
    return os.str();
  }
  if (!(o.split.mid_target_ph >= 0.0 && o.split.mid_target_ph <= 14.0)) {
    os << "midpoint target " << o.split.mid_target_ph << " pH is outside 0-14";
    return os.str();
  }
  double sum = 0.0;
  for (double w : o.estimator.weights) {
    if (!(w >= 0.0) || !std::isfinite(w)) return "weights must be finite and >= 0";
    sum += w;
  }
  if (!(sum > 0.0)) return "at least one weight must be positive";
  if (o.estimator_kind == EstimatorKind::kCeres) {
    if (auto c = estimation::Validate(o.ceres)) return "ceres estimator: " + *c;
  }
  if (!(o.base_balance.mixer_volume_l > 0.0)) return "controller mixer volume must be > 0 L";
  if (!(o.base_balance.base_concentration > 0.0)) {
    return "controller base concentration must be > 0 mol/L";
  }
  if (!(o.base_flow_max_lpm > 0.0)) return "base flow maximum must be > 0 L/min";
  return std::nullopt;
}

Supervisor::Supervisor(const SupervisorOptions& options)
    : o_(options),
      ebfsp_(options.initial_setpoint_lpm),
      split_(options.split.mode == SplitMode::kFixed ? options.split.fixed : options.split.initial),
      acid_(options.initial_acid) {
  if (auto err = Validate(options)) throw std::invalid_argument(*err);
  filter_.xf = o_.trigger.xf_initial;
  filter_.vf = o_.trigger.vf_initial;
  ratio_ = ebfsp_ / o_.initial_wastewater_flow_lpm;  // ratio=bfsp/afc
}

ControllerStep Supervisor::Step(double time_s,
                                const ControllerInputs& in,
                                const estimation::BaseEstimates& base) {
  ControllerStep step;
  const double eafcf = in.wastewater_flow_lpm;
  if (!(time_s > ctltime_)) {
    if (o_.ratio_between_instants) {
      ebfsp_ = ratio_ * eafcf;
      // The set point's clip to [0, max] as at the control instants: with the wastewater flow
      // reading near zero (a flow-meter bias) the ratio action could ask for a negative flow.
      ClipSetpoint(ebfsp_, o_.base_flow_max_lpm, step.setpoint_clipped);
    }
    Snapshot(step);
    return step;
  }
  step.control_instant = true;
  const double ctldt = o_.gmc.period_s;
  ctltime_ = ctltime_ + ctldt;
  const double e = o_.setpoint_ph - in.ph_out_measured;
  step.error = e;
  eint_ = eint_ + e * ctldt;

  // SS identification [W89 App. H]
  filter_.Update(in.ph_out_measured, o_.trigger.filter_alpha);

  // [W89 Eq. 5.2.1] pH_ss = pH_out + K1 e + K2 int(e), clipped to [0, 14]
  phss_ = GmcTarget(in.ph_out_measured, e, eint_, o_.gmc, &step.target_clipped);

  const estimation::SsinvInputs ssinv{.wastewater_flow_lpm = eafcf,
                                      .temperature_k = in.effluent_temperature_k,
                                      .base_concentration = o_.base_balance.base_concentration,
                                      .denominator = o_.ssinv_denominator};
  // CALL SSINV: delbfsp = |result before clipping - set point in force|
  const double obfsp = ebfsp_;
  ebfsp_ = estimation::SteadyStateBaseFlow(phss_, acid_, ssinv);
  const double delbfsp = std::abs(ebfsp_ - obfsp);
  ClipSetpoint(ebfsp_, o_.base_flow_max_lpm, step.setpoint_clipped);
  ratio_ = ebfsp_ / eafcf;

  if (ShouldParameterize(in, delbfsp)) {
    const estimation::ThesisEstimatorData data{.ph = in.ph_filtered,
                                               .base = base.e,
                                               .influent_temperature_k = in.influent_temperature_k,
                                               .effluent_temperature_k = in.effluent_temperature_k,
                                               .wastewater_flow_lpm = eafcf,
                                               .base_flow_lpm = in.base_flow_lpm,
                                               .split = split_};
    if (o_.estimator_kind == EstimatorKind::kThesis) {
      const estimation::ThesisEstimatorResult r = estimation::AdaptPar(acid_, data, o_.estimator);
      acid_ = r.acid;  // used whatever happened, as the listing does
      ++adaptpar_calls_;
      if (!r.converged) ++adaptpar_not_converged_;
      fits_.Count(!r.converged      ? estimation::EstimationStatus::kFailed
                  : r.exgrt_clamped ? estimation::EstimationStatus::kOnBound
                                    : estimation::EstimationStatus::kConverged);
    } else {
      // The current model is the fallback start (and the start of StartKind::kGiven). The
      // per-step path: TinySolver, Estimate's answer (docs/estimation.md section 5).
      const estimation::EstimationResult r = estimation::EstimateStep(data, o_.ceres, acid_);
      fits_.Count(r.status);
      if (r.usable()) {
        acid_ = r.acid;
      } else {
        ++fits_.kept_previous;  // keep the previous (Af, dGf)
      }
    }
    step.adapted = true;  // and, as the listing, the integral is reset whatever the fit did
    if (!o_.trigger.keep_integral) eint_ = 0.0;  // irp=0; eint=0.0D0
  }

  if (o_.split.mode == SplitMode::kComputed) {
    // CALL SSINV(5.0D0, afic, gfic, eafcf, ebfph5, etoutc, delbfph5)  [W89 App. G]
    const double ebfph5 = estimation::SteadyStateBaseFlow(o_.split.mid_target_ph, acid_, ssinv);
    split_ = NextSplit(split_, ebfph5, ebfsp_, o_.split);
  }

  // ebfsp=ratio*eafcf: inside the control block, so the set point changes only here.
  ebfsp_ = ratio_ * eafcf;
  Snapshot(step);
  return step;
}

bool Supervisor::ShouldParameterize(const ControllerInputs& in, double setpoint_change_lpm) {
  const TriggerOptions& t = o_.trigger;
  // IF (sv < 0.175) AND (delbfsp < 0.01)  [PMBC.BAS Sprvsr]
  const bool steady = Trigger1(filter_.sv, setpoint_change_lpm, t);
  bool fire = false;
  if (t.kind == TriggerKind::kEverySteadyInstant) {
    fire = steady;
  } else {
    // Trigger 2: once per steady state, until the steady state is lost. [W89 Table 6.6]
    if (in_steady_state_) {
      const bool lost = t.loss == SteadyStateLoss::kSvAbove
                            ? filter_.sv > t.sv_lost
                            : std::abs(in.ph_out_measured - ph_at_ss_) > t.ph_deviation_lost;
      if (lost) in_steady_state_ = false;
    }
    if (!in_steady_state_ && steady) {
      fire = true;
      in_steady_state_ = true;
      ph_at_ss_ = filter_.xf;
    }
  }
  if (t.band_exit) {
    // Chapter 7: parameterize when the (filtered) effluent leaves setpoint +- band.
    const bool outside = std::abs(o_.setpoint_ph - in.ph_filtered[2]) > t.band;
    if (outside && (!outside_band_ || t.band_every_instant)) fire = true;
    outside_band_ = outside;
  }
  return fire;
}

void Supervisor::Snapshot(ControllerStep& step) const {
  step.setpoint_lpm = ebfsp_;
  step.split = split_;
  step.af_fict = acid_.af;
  step.dg_fict = acid_.dgf;
  step.sv = filter_.sv;
  step.ph_ss_target = phss_;
}

}  // namespace pmbc::control
