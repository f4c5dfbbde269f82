#include "control/closed_loop.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "model/units.hpp"
#include "model/water.hpp"

namespace pmbc::control {

std::optional<std::string> Validate(const ClosedLoopOptions& o) {
  std::ostringstream os;
  if (!(o.duration_s >= 2.0 * o.plant.dt_s) || !std::isfinite(o.duration_s)) {
    os << "duration " << o.duration_s << " s must be at least two samples (" << 2 * o.plant.dt_s
       << " s)";
    return os.str();
  }
  if (!(o.plant.dt_s > 0.0)) return "sample period must be > 0 s";
  if (!(o.plant.mixer_volume_l > 0.0)) return "plant mixer volume must be > 0 L";
  if (!(o.plant.base_concentration > 0.0)) return "plant base concentration must be > 0 mol/L";
  if (!(o.initial_base_flow_lpm >= 0.0)) return "initial base flow must be >= 0 L/min";
  if (auto err = model::Validate(o.engine, o.engine_options)) return *err;
  if (o.controller_kind == ControllerKind::kPi) return Validate(o.pi);
  return Validate(o.controller);
}

int PassCount(const ClosedLoopOptions& o) {
  return static_cast<int>(std::lround(o.duration_s / o.plant.dt_s)) - 1;
}

ClosedLoopSummary RunClosedLoop(const ClosedLoopOptions& o,
                                model::RandomStream& rng,
                                const PassObserver& observer) {
  if (auto err = Validate(o)) throw std::invalid_argument(*err);
  const double dt = o.plant.dt_s;
  const double setpoint =
      o.controller_kind == ControllerKind::kPi ? o.pi.setpoint_ph : o.controller.setpoint_ph;

  model::InfluentDrifts drifts;
  const std::unique_ptr<model::PlantEngine> engine =
      model::MakeEngine(o.engine, o.plant, model::ListingInitialState(), o.engine_options);
  model::InstrumentState instruments;
  ClosedLoopSummary sum;
  std::unique_ptr<Controller> controller;
  if (o.controller_kind == ControllerKind::kPi) {
    PiOptions pi = o.pi;
    if (std::isnan(pi.kc) || std::isnan(pi.ti_s)) {
      const Fopdt m =
          IdentifyFopdt(o.plant, o.instruments, o.valve, o.initial_base_flow_lpm, pi.split);
      TuneSimc(m, pi);
      sum.pi_model = m;
    }
    sum.pi_tuning = pi;
    controller = std::make_unique<PiController>(pi);
  } else {
    controller = std::make_unique<Supervisor>(o.controller);
  }
  estimation::BaseEstimates base;
  // Filtered readings: ebfcf=1.11D0 eafcf=2.0D0 ephoutcf=7.0D0 eph2cf=3.5D0 ephincf=2.0D0
  double ebfcf = 1.11;
  double eafcf = 2.0;
  std::array<double, 3> ph_filt = {2.0, 3.5, 7.0};
  double bfc = o.initial_base_flow_lpm;

  // The summary's totals after `passes` completed passes (all of them, or those before a
  // failure).
  auto finish = [&](int passes) {
    sum.passes = passes;
    const ControllerCounters c = controller->counters();
    sum.adaptpar_calls = c.adaptpar_calls;
    sum.adaptpar_not_converged = c.adaptpar_not_converged;
    sum.fits = c.fits;
    sum.base_used_mol = sum.base_used_l * o.plant.base_concentration;
    sum.engine = engine->stats();
  };
  sum.passes = PassCount(o);
  bool previous_instant_adapted = false;
  PassRecord rec;
  for (int i = 0; i < sum.passes; ++i) {
    // time=i*dt with i counting completed passes  [PMBC.BAS main program]
    const double time = static_cast<double>(i) * dt;
    // 100 bfc1=bfc*split; bfc2=bfc*(1.0D0-split)
    const double split = controller->split();
    model::MixerInputs in;
    in.base_flow_1_lpm = bfc * split;
    in.base_flow_2_lpm = bfc * (1.0 - split);
    drifts.Update(rng, o.disturbances);
    in.influent = model::InfluentAt(o.influent, time, drifts);
    sum.influent_clips += in.influent.clipped;
    if (in.influent.flow_clipped) ++sum.influent_flow_clips;

    model::PointValues pv;
    std::chrono::steady_clock::time_point plant_start;
    if (o.time_plant) plant_start = std::chrono::steady_clock::now();
    try {
      pv = engine->Step(in);
    } catch (const model::EngineFailure& e) {
      finish(i);
      throw ClosedLoopFailure(e, sum);
    }
    if (o.time_plant) {
      sum.plant_time_s +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - plant_start).count();
    }
    const model::Readings r =
        model::Measure(in.influent.flow_lpm, bfc, pv.ph, instruments, rng, o.instruments);
    // Filter the process variable readings
    ebfcf = .6 * r.base_flow_lpm + .4 * ebfcf;
    eafcf = .6 * r.wastewater_flow_lpm + .4 * eafcf;
    if (o.instruments.ph_bias_scope == model::PhBiasScope::kReadings) {
      for (int p = 2; p >= 0; --p) ph_filt[p] = .6 * r.ph[p] + .4 * ph_filt[p];
    } else {
      // DEVIATION [W89 6.5], option only: the bias reaches the control law, not the fit.
      for (int p = 2; p >= 0; --p) {
        const double unbiased = r.ph[p] - o.instruments.ph_bias[static_cast<std::size_t>(p)];
        ph_filt[p] = .6 * unbiased + .4 * ph_filt[p];
      }
    }

    estimation::UpdateBaseEstimates(base, ebfcf, eafcf, split, o.controller.base_balance);

    const ControllerInputs ci{.ph_out_measured = r.ph[2],
                              .ph_filtered = ph_filt,
                              .wastewater_flow_lpm = eafcf,
                              .base_flow_lpm = ebfcf,
                              .influent_temperature_k = pv.temperature_k[0],
                              .effluent_temperature_k = pv.temperature_k[2]};
    const ControllerStep step = controller->Step(time, ci, base);
    if (!std::isfinite(step.setpoint_lpm) || !std::isfinite(step.split)) {
      // The listing would carry the NaN (or stop on QuickBASIC's overflow or division by
      // zero): the run fails here, with the plant's state at the end of the pass.
      std::ostringstream msg;
      // NaN as "nan" whatever its sign bit (inf / inf is -nan on x86).
      auto number = [](double v) {
        std::ostringstream t;
        if (std::isnan(v)) {
          t << "nan";
        } else {
          t << v;
        }
        return t.str();
      };
      msg << "the controller's base flow set point is " << number(step.setpoint_lpm)
          << " L/min and its split " << number(step.split)
          << " (filtered readings: wastewater flow " << number(eafcf) << " L/min, base flow "
          << number(ebfcf) << " L/min; CalBase's base estimates " << number(base.e[1]) << ", "
          << number(base.e[2]) << " mol/L; model Af " << number(step.af_fict) << " mol/L, dGf "
          << number(step.dg_fict) << " cal/mol)";
      model::EngineFailureInfo info;
      info.engine = engine->name();
      info.sample = i;
      info.time_s = time + dt;
      info.flag_name = model::kFailNonFiniteSetpoint;
      info.call = o.controller_kind == ControllerKind::kPi ? "PiController" : "Sprvsr";
      info.message = msg.str();
      info.state = engine->state();
      info.ph = {pv.ph[0], pv.ph[1], pv.ph[2], pv.ph_blend};
      finish(i);
      throw ClosedLoopFailure(model::EngineFailure(std::move(info)), sum);
    }

    sum.base_used_l += bfc * dt / model::kSecondsPerMinute;
    // bfsp=ebfsp; CALL pictl(bfsp, bfc)
    bfc = model::ValveStep(bfc, step.setpoint_lpm, o.valve);

    for (double reading : r.ph) {
      if (!(reading >= 0.0 && reading <= 14.0)) {
        ++sum.readings_ph_outside_0_14;
        break;
      }
    }
    if (!(eafcf > 0.0)) ++sum.wastewater_flow_readings_nonpositive;
    if (base.e[1] < 0.0 || base.e[2] < 0.0) ++sum.base_estimates_negative;
    if (step.setpoint_clipped) ++sum.setpoint_clips;
    if (step.control_instant) {
      ++sum.control_instants;
      if (step.target_clipped) ++sum.target_clips;
      // IF (time>200) THEN proIAE=proIAE+ABS(e)
      if (time > o.iae_start_s) {
        sum.iae += std::abs(step.error);
        sum.iae_true += std::abs(setpoint - pv.ph[2]);
        if (o.plant.blender) sum.blend_iae_true += std::abs(setpoint - pv.ph_blend);
      }
      if (time <= o.iae_alt_end_s) sum.iae_0_1700 += std::abs(step.error);
      if (step.adapted && !previous_instant_adapted) ++sum.parameterization_episodes;
      previous_instant_adapted = step.adapted;
    }
    sum.ph_out_max = std::fmax(sum.ph_out_max, pv.ph[2]);  // fmax(NaN, x) = x
    sum.ph_out_min = std::fmin(sum.ph_out_min, pv.ph[2]);
    if (o.plant.blender) {
      sum.blend_ph_max = std::fmax(sum.blend_ph_max, pv.ph_blend);
      sum.blend_ph_min = std::fmin(sum.blend_ph_min, pv.ph_blend);
    }
    sum.af_fict_min = std::fmin(sum.af_fict_min, step.af_fict);
    if (step.setpoint_lpm == 0.0) sum.time_setpoint_zero_s += dt;
    const double dev = std::abs(pv.ph[2] - setpoint);
    if (dev > 0.5) sum.time_outside_half_s += dt;
    if (dev > 1.0) sum.time_outside_one_s += dt;
    if (o.plant.blender) {
      const double dev_blend = std::abs(pv.ph_blend - setpoint);
      if (dev_blend > 0.5) sum.blend_time_outside_half_s += dt;
      if (dev_blend > 1.0) sum.blend_time_outside_one_s += dt;
    }
    for (double t : pv.temperature_k) {
      if (!model::InsideWaterFitRange(t)) {
        ++sum.samples_temperature_outside_fit;
        break;
      }
    }

    if (observer) {
      rec.time_s = time;
      rec.setpoint_ph = setpoint;
      rec.ph = pv.ph;
      rec.ph_measured = r.ph;
      rec.ph_filtered = ph_filt;
      rec.base_flow_sp_lpm = step.setpoint_lpm;
      rec.base_flow_lpm = bfc;
      rec.split = step.split;
      rec.af_fict = step.af_fict;
      rec.dg_fict = step.dg_fict;
      rec.iae = sum.iae;
      rec.influent = in.influent;
      rec.base_flow_1_lpm = in.base_flow_1_lpm;
      rec.base_flow_2_lpm = in.base_flow_2_lpm;
      rec.t_mid_k = pv.temperature_k[1];
      rec.t_out_k = pv.temperature_k[2];
      rec.ph_blend = pv.ph_blend;
      rec.e_mid_est = base.e[1];
      rec.e_out_est = base.e[2];
      rec.wastewater_flow_filt_lpm = eafcf;
      rec.base_flow_filt_lpm = ebfcf;
      rec.sv = step.sv;
      rec.ph_ss_target = step.ph_ss_target;
      rec.control_instant = step.control_instant;
      rec.adapted = step.adapted;
      observer(rec);
    }
  }
  finish(sum.passes);
  return sum;
}

}  // namespace pmbc::control
