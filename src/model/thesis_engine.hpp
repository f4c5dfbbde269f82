// The `thesis` engine: PMBC.BAS's DataGen, i.e. explicit Euler for the mixer balances
// at dt = 0.2 s and the thesis's 2x2 Newton at the three points after each step.
// Kept faithful as the baseline that the other engines are compared against.
#pragma once

#include <array>

#include "model/equilibrium_thesis.hpp"
#include "model/mixer.hpp"

namespace pmbc::model {

//! True values at the three points after one pass: influent, midpoint, effluent.
struct PointValues {
  std::array<double, 3> ph{};             //!< [-]
  std::array<double, 3> temperature_k{};  //!< [K]
};

//! Work counters of an engine over a run.
struct EngineStats {
  long long steps = 0;               //!< passes [-]
  long long newton_iterations = 0;   //!< accepted Newton steps, all points [-]
  long long singular_restarts = 0;   //!< det = 0 restarts [-]
  long long negative_restarts = 0;   //!< [H+] < 0 restarts [-]
  long long not_converged = 0;       //!< solves that hit ThesisNewtonOptions::max_passes [-]
};

class ThesisEngine {
 public:
  explicit ThesisEngine(const PlantParams& params, const PlantState& initial = ListingInitialState());

  //! One pass of DataGen: influent point, then mixer 1, then mixer 2 (which uses mixer 1's
  //! values already updated in this pass), each followed by its Newton solve.
  PointValues Step(const MixerInputs& in);

  const PlantState& state() const { return state_; }
  const EngineStats& stats() const { return stats_; }

 private:
  void Count(const ThesisSpeciationResult& r);

  PlantParams params_;
  PlantState state_;
  //! x, delta of each point from the previous pass (x = .1D-4, del = 0D0 at start).
  std::array<ThesisNewtonState, 3> newton_{};
  EngineStats stats_;
};

}  // namespace pmbc::model
