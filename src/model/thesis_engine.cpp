#include "model/thesis_engine.hpp"

#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::model {

ThesisEngine::ThesisEngine(const PlantParams& params, const PlantState& initial)
    : params_(params), state_(initial) {}

void ThesisEngine::Count(const ThesisSpeciationResult& r) {
  stats_.newton_iterations += r.iterations;
  stats_.singular_restarts += r.singular_restarts;
  stats_.negative_restarts += r.negative_restarts;
  if (!r.converged) ++stats_.not_converged;
}

PointValues ThesisEngine::Step(const MixerInputs& in) {
  ThesisEulerStep(state_, in, params_);
  ++stats_.steps;
  const double g = in.influent.dg_cal_per_mol;
  PointValues out;
  const std::array<const Composition*, 3> comps = {
      &in.influent.composition, &state_.mixers[0].composition, &state_.mixers[1].composition};
  out.temperature_k = {in.influent.temperature_k, state_.mixers[0].temperature_k,
                       state_.mixers[1].temperature_k};
  for (int i = 0; i < 3; ++i) {
    const double t = out.temperature_k[i];
    // Ka=exp(-g/(r*t)); kw=(10.0D0)^(-c1-c2*t-c3*t^2)  [PMBC.BAS DataGen]
    const double ka = DissociationConstant(g, t);
    const double kw = WaterIonProduct(t);
    Composition c = *comps[i];
    if (i == 0) c.base = 0.0;  // basek=0.0D0 at the influent
    const ThesisSpeciationResult r = ThesisSpeciation(c, ka, kw, newton_[i]);
    Count(r);
    out.ph[i] = r.ph;
  }
  if (params_.blender) {
    const double t = state_.blender.temperature_k;
    const ThesisSpeciationResult r = ThesisSpeciation(
        state_.blender.composition, DissociationConstant(g, t), WaterIonProduct(t), newton_[3]);
    Count(r);
    out.ph_blend = r.ph;
    out.temperature_blend_k = t;
  }
  return out;
}

}  // namespace pmbc::model
