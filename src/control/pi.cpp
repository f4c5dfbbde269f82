#include "control/pi.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "model/disturbances.hpp"
#include "model/plant_engine.hpp"

namespace pmbc::control {
namespace {

// A stream of 0.5: every drift stays 0 and every noise term is 0 (Rhinehart(0.5) = 0).
class MidpointStream final : public model::RandomStream {
 public:
  double Uniform() override { return 0.5; }
};

// The first time y crosses y0 + f (y1 - y0), linearly interpolated [s].
double CrossingTime(const std::vector<double>& t,
                    const std::vector<double>& y,
                    double target,
                    bool rising) {
  for (std::size_t i = 1; i < y.size(); ++i) {
    const bool crossed =
        rising ? (y[i - 1] < target && y[i] >= target) : (y[i - 1] > target && y[i] <= target);
    if (crossed) return t[i - 1] + (t[i] - t[i - 1]) * (target - y[i - 1]) / (y[i] - y[i - 1]);
  }
  throw std::runtime_error("IdentifyFopdt: the step response never crossed its 28/63 % levels");
}

}  // namespace

Fopdt IdentifyFopdt(const model::PlantParams& plant,
                    const model::InstrumentOptions& instruments,
                    const model::ValveOptions& valve,
                    double initial_base_flow_lpm,
                    double split,
                    const StepTestOptions& options) {
  model::PlantParams p = plant;
  p.blender = false;
  const std::unique_ptr<model::PlantEngine> engine =
      model::MakeEngine(model::EngineKind::kThesis, p);
  const model::InfluentSchedule schedule = model::RegulatorySchedule();
  model::InfluentDrifts no_drift;  // stays zero: no Update
  model::InstrumentState lags;
  MidpointStream zero;
  model::InstrumentOptions inst = instruments;
  inst.ph_bias = {0.0, 0.0, 0.0};
  inst.af_bias_lpm = inst.bf_bias_lpm = 0.0;
  const double u0 = initial_base_flow_lpm;
  const double u1 = u0 * (1.0 + options.relative_step);
  double bfc = u0;
  const int settle = static_cast<int>(std::lround(options.duration_s / p.dt_s));
  std::vector<double> t, y;
  double y0 = 0.0;
  for (int i = 0; i < 2 * settle; ++i) {
    const double time = static_cast<double>(i) * p.dt_s;
    model::MixerInputs in;
    in.influent = model::InfluentAt(schedule, time, no_drift);
    in.base_flow_1_lpm = bfc * split;
    in.base_flow_2_lpm = bfc * (1.0 - split);
    const model::PointValues pv = engine->Step(in);
    const model::Readings r = model::Measure(in.influent.flow_lpm, bfc, pv.ph, lags, zero, inst);
    const bool stepped = i >= settle;
    bfc = model::ValveStep(bfc, stepped ? u1 : u0, valve);
    if (i == settle - 1) y0 = r.ph[2];
    if (stepped) {
      t.push_back(time - static_cast<double>(settle) * p.dt_s);
      y.push_back(r.ph[2]);
    }
  }
  const double y1 = y.back();
  const bool rising = y1 > y0;
  Fopdt m;
  m.gain = (y1 - y0) / (u1 - u0);
  const double t28 = CrossingTime(t, y, y0 + 0.283 * (y1 - y0), rising);
  const double t63 = CrossingTime(t, y, y0 + 0.632 * (y1 - y0), rising);
  m.tau_s = 1.5 * (t63 - t28);
  m.theta_s = std::max(0.0, t63 - m.tau_s);
  return m;
}

void TuneSimc(const Fopdt& model, PiOptions& o) {
  const double theta = model.theta_s + 0.5 * o.period_s;
  const double tauc = std::isnan(o.tauc_s) ? theta : o.tauc_s;
  o.kc = model.tau_s / (model.gain * (tauc + theta));
  o.ti_s = std::min(model.tau_s, 4.0 * (tauc + theta));
}

std::optional<std::string> Validate(const PiOptions& o) {
  std::ostringstream os;
  if (!(o.setpoint_ph >= 0.0 && o.setpoint_ph <= 14.0)) return "PI setpoint outside 0-14 pH";
  if (!std::isnan(o.kc) && !std::isfinite(o.kc)) return "PI kc must be finite";
  if (!std::isnan(o.ti_s) && !(o.ti_s > 0.0)) return "PI ti_s must be > 0 s";
  if (!(o.period_s > 0.0)) return "PI period must be > 0 s";
  if (!(o.split > 0.0 && o.split <= 1.0)) return "PI split must lie in (0, 1]";
  if (!(o.base_flow_max_lpm > 0.0)) return "PI base flow maximum must be > 0 L/min";
  return std::nullopt;
}

PiController::PiController(const PiOptions& options)
    : o_(options), u_(options.initial_setpoint_lpm) {
  if (auto err = Validate(o_)) throw std::invalid_argument(*err);
  if (std::isnan(o_.kc) || std::isnan(o_.ti_s)) {
    throw std::invalid_argument("PiController: kc and ti_s must be set (TuneSimc)");
  }
}

ControllerStep PiController::Step(double time_s,
                                  const ControllerInputs& in,
                                  const estimation::BaseEstimates& /*base*/) {
  ControllerStep step;
  if (time_s > ctltime_) {
    ctltime_ = ctltime_ + o_.period_s;
    step.control_instant = true;
    step.error = o_.setpoint_ph - in.ph_out_measured;
    const double e = o_.setpoint_ph - in.ph_filtered[2];
    const double de = first_ ? 0.0 : e - e_prev_;
    first_ = false;
    const double u = u_ + o_.kc * (de + o_.period_s / o_.ti_s * e);
    u_ = std::clamp(u, 0.0, o_.base_flow_max_lpm);
    step.setpoint_clipped = u_ != u;
    e_prev_ = e;
  }
  step.setpoint_lpm = u_;
  step.split = o_.split;
  return step;
}

}  // namespace pmbc::control
