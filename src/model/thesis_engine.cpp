#include "model/thesis_engine.hpp"

#include <stdexcept>
#include <string>

#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::model {

ThesisEngine::ThesisEngine(const PlantParams& params, const PlantState& initial, int euler_substeps)
    : params_(params), substep_params_(params), euler_substeps_(euler_substeps), state_(initial) {
  if (euler_substeps < 1) {
    throw std::invalid_argument("ThesisEngine: Euler substeps " + std::to_string(euler_substeps) +
                                " must be >= 1");
  }
  substep_params_.dt_s = params.dt_s / static_cast<double>(euler_substeps);
}

void ThesisEngine::Count(const ThesisSpeciationResult& r) {
  stats_.newton_iterations += r.iterations;
  stats_.singular_restarts += r.singular_restarts;
  stats_.negative_restarts += r.negative_restarts;
  if (!r.converged) ++stats_.not_converged;
}

PointValues ThesisEngine::Step(const MixerInputs& in) {
  if (euler_substeps_ == 1) {
    ThesisEulerStep(state_, in, params_);
  } else {
    for (int k = 0; k < euler_substeps_; ++k) ThesisEulerStep(state_, in, substep_params_);
  }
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
