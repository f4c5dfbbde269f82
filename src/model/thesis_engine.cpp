#include "model/thesis_engine.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "model/equilibrium.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::model {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kPointName[] = {"influent", "midpoint", "effluent", "blender"};

std::string Describe(const Composition& c, double temperature_k) {
  std::ostringstream os;
  os << "weak_acid " << c.weak_acid << ", strong_acid " << c.strong_acid << ", salt " << c.salt
     << ", base " << c.base << " mol/L at " << temperature_k << " K";
  return os.str();
}

}  // namespace

ThesisEngine::ThesisEngine(const PlantParams& params,
                           const PlantState& initial,
                           int euler_substeps,
                           ThesisEquilibrium equilibrium,
                           const ThesisNewtonOptions& newton)
    : PlantEngine(params),
      params_(params),
      substep_params_(params),
      euler_substeps_(euler_substeps),
      equilibrium_(equilibrium),
      newton_options_(newton),
      state_(initial) {
  if (euler_substeps < 1) {
    throw std::invalid_argument("ThesisEngine: Euler substeps " + std::to_string(euler_substeps) +
                                " must be >= 1");
  }
  if (newton.max_passes < 1) {
    throw std::invalid_argument("ThesisEngine: Newton max passes " +
                                std::to_string(newton.max_passes) + " must be >= 1");
  }
  substep_params_.dt_s = params.dt_s / static_cast<double>(euler_substeps);
  ph_guess_.fill(std::numeric_limits<double>::quiet_NaN());
}

double ThesisEngine::Solve(const Composition& c,
                           double dg,
                           double t,
                           std::size_t point,
                           const std::array<double, 4>& ph_so_far) {
  // Ka=exp(-g/(r*t)); kw=(10.0D0)^(-c1-c2*t-c3*t^2)  [PMBC.BAS DataGen]
  const double ka = DissociationConstant(dg, t);
  const double kw = WaterIonProduct(t);
  if (equilibrium_ == ThesisEquilibrium::kNewton) {
    return NewtonPh(
        ThesisSpeciation(c, ka, kw, newton_[point], newton_options_), c, dg, t, point, ph_so_far);
  }
  SpeciationOptions o;
  o.ph_guess = ph_guess_[point];
  SpeciationResult r;
  try {
    r = SolveSpeciationK(c, ka, kw, o);
  } catch (const std::invalid_argument& e) {
    std::string message = std::string("at the ") + kPointName[point] + ": " + e.what();
    if (c.weak_acid < 0.0 || c.strong_acid < 0.0 || c.salt < 0.0 || c.base < 0.0) {
      std::ostringstream os;
      os << "; the explicit Euler step overshoots below zero when dt > 2 tau (tau = 60 V / "
            "outflow; dt = "
         << params_.dt_s << " s)";
      message += os.str();
    }
    Fail("SolveSpeciation", kFailSpeciationRefused, message, state_, ph_so_far);
  }
  stats_.speciation_iterations += r.iterations;
  if (r.status != SpeciationStatus::kConverged) {
    ++stats_.not_converged;
    Fail("SolveSpeciation",
         kFailSpeciationCap,
         std::string("the speciation at the ") + kPointName[point] + " did not converge in " +
             std::to_string(r.iterations) + " iterations (" + Describe(c, t) + ")",
         state_,
         ph_so_far);
  }
  ph_guess_[point] = r.ph;
  return r.ph;
}

double ThesisEngine::NewtonPh(const ThesisSpeciationResult& r,
                              const Composition& c,
                              double dg,
                              double t,
                              std::size_t point,
                              const std::array<double, 4>& ph_so_far) {
  stats_.newton_iterations += r.iterations;
  stats_.singular_restarts += r.singular_restarts;
  stats_.negative_restarts += r.negative_restarts;
  if (!r.converged) {
    ++stats_.not_converged;
    std::ostringstream os;
    os << "the thesis Newton at the " << kPointName[point] << " reached its cap of "
       << newton_options_.max_passes << " passes without dx or ddelta falling to "
       << newton_options_.step_tolerance << " mol/L (" << Describe(c, t) << ", dG " << dg
       << " cal/mol; last x " << newton_[point].x << ", delta " << newton_[point].delta
       << " mol/L); the listing has no cap and would not stop";
    if (c.weak_acid < 0.0 || c.strong_acid < 0.0 || c.salt < 0.0 || c.base < 0.0) {
      os << "; a concentration is negative: the explicit Euler step overshoots below zero when "
            "dt > 2 tau (tau = 60 V / outflow; dt = "
         << params_.dt_s << " s)";
    }
    os << ". The robust equilibrium (thesis.equilibrium = \"robust\") solves every point";
    Fail("ThesisSpeciation", kFailNewtonCap, os.str(), state_, ph_so_far);
  }
  return r.ph;
}

PointValues ThesisEngine::Advance(const MixerInputs& in) {
  // tau = 60 vol / (af + bfc1): DataGen divides by the flow through mixer 1.
  if (!(in.influent.flow_lpm + in.base_flow_1_lpm > 0.0)) {
    std::ostringstream os;
    os << "the flow through mixer 1, AF + BF1 = " << in.influent.flow_lpm << " + "
       << in.base_flow_1_lpm
       << " L/min, is 0: DataGen's residence time 60 V / (AF + BF1) divides by it (the exact "
          "and ida engines hold the mixers instead)";
    Fail("ThesisEulerStep", kFailZeroFlow, os.str(), state_, {kNaN, kNaN, kNaN, kNaN});
  }
  if (euler_substeps_ == 1) {
    ThesisEulerStep(state_, in, params_);
  } else {
    for (int k = 0; k < euler_substeps_; ++k) ThesisEulerStep(state_, in, substep_params_);
  }
  CheckFinite(state_, "ThesisEulerStep");
  ++stats_.steps;
  const double g = in.influent.dg_cal_per_mol;
  PointValues out;
  const std::array<const Composition*, 3> comps = {
      &in.influent.composition, &state_.mixers[0].composition, &state_.mixers[1].composition};
  out.temperature_k = {
      in.influent.temperature_k, state_.mixers[0].temperature_k, state_.mixers[1].temperature_k};
  std::array<double, 4> ph = {kNaN, kNaN, kNaN, kNaN};
  if (equilibrium_ == ThesisEquilibrium::kNewton) {
    // The three points' Newton solves side by side (ThesisSpeciation3: bit for bit the three
    // ThesisSpeciation calls), then counted and checked in DataGen's order, so that a failure
    // reports the same point, pHs so far and counters.
    std::array<Composition, 3> cs{};
    std::array<double, 3> ka{};
    std::array<double, 3> kw{};
    for (std::size_t i = 0; i < 3; ++i) {
      cs[i] = *comps[i];
      ka[i] = DissociationConstant(g, out.temperature_k[i]);
      kw[i] = WaterIonProduct(out.temperature_k[i]);
    }
    cs[0].base = 0.0;  // basek=0.0D0 at the influent
    const std::array<ThesisSpeciationResult, 3> r =
        ThesisSpeciation3(cs, ka, kw, {&newton_[0], &newton_[1], &newton_[2]}, newton_options_);
    for (std::size_t i = 0; i < 3; ++i) {
      ph[i] = NewtonPh(r[i], cs[i], g, out.temperature_k[i], i, ph);
      out.ph[i] = ph[i];
    }
  } else {
    for (std::size_t i = 0; i < 3; ++i) {
      Composition c = *comps[i];
      if (i == 0) c.base = 0.0;  // basek=0.0D0 at the influent
      ph[i] = Solve(c, g, out.temperature_k[i], i, ph);
      out.ph[i] = ph[i];
    }
  }
  if (params_.blender) {
    const double t = state_.blender.temperature_k;
    out.ph_blend = Solve(state_.blender.composition, g, t, 3, ph);
    out.temperature_blend_k = t;
  }
  return out;
}

}  // namespace pmbc::model
