#include "model/influent.hpp"

namespace pmbc::model {

InfluentLevel NominalLevel(const InfluentSchedule& s, double time_s) {
  switch (s.profile) {
    case InfluentProfile::kConstant:
      return s.levels[0];
    case InfluentProfile::kStep:
      // IF (time < 400) ... ELSEIF (time < 1200) ... ELSE  [PMBC.BAS main program]
      if (time_s < s.step_times_s[0]) return s.levels[0];
      if (time_s < s.step_times_s[1]) return s.levels[1];
      return s.levels[2];
    case InfluentProfile::kRamp: {
      if (time_s <= s.ramp_start_s) return s.levels[0];
      if (time_s >= s.ramp_end_s) return s.levels[1];
      const double f = (time_s - s.ramp_start_s) / (s.ramp_end_s - s.ramp_start_s);
      const InfluentLevel& a = s.levels[0];
      const InfluentLevel& b = s.levels[1];
      return {.weak_acid = a.weak_acid + f * (b.weak_acid - a.weak_acid),
              .strong_acid = a.strong_acid + f * (b.strong_acid - a.strong_acid),
              .salt = a.salt + f * (b.salt - a.salt),
              .dg_cal_per_mol = a.dg_cal_per_mol + f * (b.dg_cal_per_mol - a.dg_cal_per_mol)};
    }
  }
  return s.levels[0];
}

InfluentSchedule RegulatorySchedule() {
  InfluentSchedule s;
  s.profile = InfluentProfile::kConstant;
  s.levels[0] = kBaseCaseLevel;
  return s;
}

InfluentSchedule StepSchedule() {
  InfluentSchedule s;
  s.profile = InfluentProfile::kStep;
  s.levels = {kBaseCaseLevel,
              InfluentLevel{0.03, 0.01, 0.00005, 7.0e3},
              InfluentLevel{0.06, 0.004, 0.002, 6.0e3}};
  return s;
}

InfluentSchedule RampSchedule(RampReading reading) {
  InfluentSchedule s;
  s.profile = InfluentProfile::kRamp;
  const InfluentLevel start{0.053, 0.005, 0.0075, 5000.0};
  s.levels[0] = start;
  switch (reading) {
    case RampReading::kTable:
      s.levels[1] = {0.041, 0.01, 0.0005, 7000.0};
      break;
    case RampReading::kText:
      s.levels[1] = {start.weak_acid * (1.0 - 0.225),
                     start.strong_acid * (1.0 + 0.82),
                     start.salt * (1.0 - 0.965),
                     start.dg_cal_per_mol * (1.0 + 0.40)};
      break;
    case RampReading::kTableOcr:
      s.levels[1] = {0.01, 0.01, 0.0005, 7000.0};
      break;
  }
  s.levels[2] = s.levels[1];
  return s;
}

Influent InfluentAt(const InfluentSchedule& s, double time_s, const InfluentDrifts& d) {
  const InfluentLevel n = NominalLevel(s, time_s);
  Influent in;
  in.flow_lpm = s.flow_lpm + d.flow.dist;
  in.composition.weak_acid = n.weak_acid + d.weak_acid.dist;
  in.composition.strong_acid = n.strong_acid + d.strong_acid.dist;
  in.composition.salt = n.salt + d.salt.dist;
  in.composition.base = 0.0;
  in.dg_cal_per_mol = n.dg_cal_per_mol + d.dg.dist;
  in.temperature_k = s.temperature_k + d.temperature.dist;
  // Concentrations cannot drift below zero  [PMBC.BAS main program]
  for (double* c : {&in.composition.weak_acid, &in.composition.strong_acid, &in.composition.salt}) {
    if (*c < 0.0) {
      *c = 0.0;
      ++in.clipped;
    }
  }
  // DEVIATION [SPEC 1.4]: the listing clips the concentrations only; its flow drift (b2 =
  // 2.5e-4 L/min) never comes near zero, but a larger one can, and a negative flow has no
  // meaning: the flow stops at zero instead (counted by the closed loop).
  if (in.flow_lpm < 0.0) {
    in.flow_lpm = 0.0;
    in.flow_clipped = true;
  }
  return in;
}

}  // namespace pmbc::model
