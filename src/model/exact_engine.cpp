#include "model/exact_engine.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "model/exact_mixer.hpp"

namespace pmbc::model {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kPointName[] = {"influent", "midpoint", "effluent", "blender"};

}  // namespace

ExactEngine::ExactEngine(const PlantParams& params, const PlantState& initial)
    : PlantEngine(params), params_(params), state_(initial) {
  if (!(params.dt_s > 0.0)) throw std::invalid_argument("ExactEngine: dt must be > 0 s");
  if (!(params.mixer_volume_l > 0.0)) {
    throw std::invalid_argument("ExactEngine: mixer volume must be > 0 L");
  }
  if (params.blender && !(params.blender_volume_l > 0.0)) {
    throw std::invalid_argument("ExactEngine: blender volume must be > 0 L");
  }
  ph_guess_.fill(std::numeric_limits<double>::quiet_NaN());
}

double ExactEngine::Solve(const Composition& c,
                          double dg,
                          double temperature_k,
                          std::size_t point,
                          const std::array<double, 4>& ph_so_far) {
  SpeciationOptions options;
  options.ph_guess = ph_guess_[point];
  SpeciationResult r;
  try {
    r = SolveSpeciation(c, dg, temperature_k, options);
  } catch (const std::invalid_argument& e) {
    Fail("SolveSpeciation",
         kFailSpeciationRefused,
         std::string("at the ") + kPointName[point] + ": " + e.what(),
         state_,
         ph_so_far);
  }
  stats_.speciation_iterations += r.iterations;
  if (r.status != SpeciationStatus::kConverged) {
    ++stats_.not_converged;
    Fail("SolveSpeciation",
         kFailSpeciationCap,
         std::string("the speciation at the ") + kPointName[point] + " did not converge in " +
             std::to_string(r.iterations) + " iterations",
         state_,
         ph_so_far);
  }
  ph_guess_[point] = r.ph;
  return r.ph;
}

PointValues ExactEngine::Advance(const MixerInputs& in) {
  ExactMixerStep(state_, in, params_);
  CheckFinite(state_, "ExactMixerStep");
  ++stats_.steps;
  const double g = in.influent.dg_cal_per_mol;
  PointValues out;
  out.temperature_k = {
      in.influent.temperature_k, state_.mixers[0].temperature_k, state_.mixers[1].temperature_k};
  Composition influent = in.influent.composition;
  influent.base = 0.0;  // the influent carries no base (as DataGen's basek = 0)
  std::array<double, 4> ph = {kNaN, kNaN, kNaN, kNaN};
  ph[0] = Solve(influent, g, out.temperature_k[0], 0, ph);
  ph[1] = Solve(state_.mixers[0].composition, g, out.temperature_k[1], 1, ph);
  ph[2] = Solve(state_.mixers[1].composition, g, out.temperature_k[2], 2, ph);
  out.ph = {ph[0], ph[1], ph[2]};
  if (params_.blender) {
    out.temperature_blend_k = state_.blender.temperature_k;
    out.ph_blend = Solve(state_.blender.composition, g, out.temperature_blend_k, 3, ph);
  }
  return out;
}

}  // namespace pmbc::model
