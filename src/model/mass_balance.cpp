#include "model/mass_balance.hpp"

#include <algorithm>
#include <cmath>

#include "model/units.hpp"

namespace pmbc::model {
namespace {

std::array<double, kConservedCount> Values(const MixerState& s) {
  return {s.composition.weak_acid,
          s.composition.strong_acid,
          s.composition.salt,
          s.composition.base,
          s.temperature_k};
}

}  // namespace

double PlantBalance::Residual(Conserved q) const {
  const auto i = static_cast<std::size_t>(q);
  return in[i] - out[i] - accumulation[i];
}

double PlantBalance::Scale(Conserved q) const {
  const auto i = static_cast<std::size_t>(q);
  return std::max({std::abs(in[i]), std::abs(out[i]), std::abs(accumulation[i])});
}

void AddPass(PlantBalance& b,
             const MixerInputs& in,
             const PlantParams& p,
             const PlantState& before,
             const PlantState& after,
             const MixerState& outlet_integral) {
  const double af = in.influent.flow_lpm;
  const double bf = in.base_flow_1_lpm + in.base_flow_2_lpm;
  const double minutes = p.dt_s / kSecondsPerMinute;
  const Composition& c = in.influent.composition;
  // in = dt/60 (AF c_in + BF c_b); the influent carries no base.
  const std::array<double, kConservedCount> inflow = {
      af * c.weak_acid,
      af * c.strong_acid,
      af * c.salt,
      bf * p.base_concentration,
      af * in.influent.temperature_k + bf * p.base_temperature_k};
  const std::array<double, kConservedCount> outlet = Values(outlet_integral);
  const auto m1a = Values(before.mixers[0]), m1b = Values(after.mixers[0]);
  const auto m2a = Values(before.mixers[1]), m2b = Values(after.mixers[1]);
  const auto m3a = Values(before.blender), m3b = Values(after.blender);
  for (std::size_t i = 0; i < kConservedCount; ++i) {
    b.in[i] += minutes * inflow[i];
    b.out[i] += (af + bf) / kSecondsPerMinute * outlet[i];
    double acc = p.mixer_volume_l * (m1b[i] - m1a[i]) + p.mixer_volume_l * (m2b[i] - m2a[i]);
    if (p.blender) acc += p.blender_volume_l * (m3b[i] - m3a[i]);
    b.accumulation[i] += acc;
  }
}

}  // namespace pmbc::model
