// The work-precision study's core: an engine's errors against a reference replay on the
// same inputs, the open-loop base-flow staircase, the observed order of a scheme, and the
// work at a matched error. Used by benchmarks/accuracy_work_precision (benchmarks/RESULTS.md)
// and by tests/model/work_precision_test.cpp (its short version).
//
// Errors are reported as the numerical-DAE literature reports them: max and RMS of the pH at
// each point over the samples (SciMLBenchmarks' work-precision diagrams plot such norms against
// CPU time), the error at the final time, and significant correct digits, -log10 of an error
// (the Bari test set's scd, there of the relative error at the end point).
//
// The invariants are compared only where they are above the integrator's absolute tolerance
// (atol, IdaOptions::atol_concentration, 1e-12 mol/L): below it no integrator is asked to
// resolve a component, and its relative error is noise. Without that rule the step loop's salt,
// washed out to ~4e-16 mol/L after the influent's salt is clipped to zero at 400 s, set the
// invariants' error of any span after 410 s (issue 21).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "model/ida_options.hpp"
#include "model/mixer.hpp"
#include "model/replay.hpp"

namespace pmbc::model {

//! Errors of one replay against a reference replay of the same inputs. pH errors are
//! absolute [pH]. The invariants' errors: the components are the four invariants of each
//! mixer (8); each component's |difference| over its scale, the largest |value| of that
//! component in the reference over the samples compared, counted only where that scale is
//! above atol (a component the span never lifts above atol is not compared); worst
//! component [-].
struct ReplayErrors {
  std::size_t passes = 0;              //!< samples compared [-]
  std::array<double, 3> max_abs_ph{};  //!< influent, midpoint, effluent [pH]
  std::array<double, 3> rms_ph{};      //!< sqrt(mean of squares) over the samples [pH]
  double max_abs_ph_out_time_s =
      0.0;  //!< time (end of the sample) of the largest effluent error [s]
  std::array<double, 3> final_abs_ph{};  //!< at the last sample [pH]
  double max_invariant_rel = 0.0;        //!< max over samples and compared components [-]
  double final_invariant_rel = 0.0;      //!< at the last sample [-]
  int invariants_compared = 0;           //!< components whose scale is above atol, of 8 [-]
  double max_temperature_k = 0.0;        //!< max |T - T_ref| over samples and mixers [K]
  //! scd, the Bari test set's significant correct digits (F. Mazzia, C. Magherini, Test Set
  //! for Initial Value Problem Solvers, Release 2.4, University of Bari, 2008): -log10 of the
  //! max norm of the relative error at the last sample, |y - y_ref| / |y_ref|, over the
  //! components whose reference there is above atol [-]; inf when exact, NaN when none is.
  double final_invariant_digits = 0.0;
  int final_invariants_compared = 0;  //!< components in the scd, of 8 [-]
  int nonfinite_ph = 0;               //!< samples whose pH is not finite (excluded) [-]
};

//! Compares `run` with `reference` sample by sample (the first n = min of both sizes);
//! sample i ends at (i + 1) dt_s; invariants at or below `atol_mol_per_l` in the reference
//! are not compared (the default: the ida engine's absolute tolerance on them). Throws
//! std::invalid_argument when either is empty, dt_s <= 0 or atol_mol_per_l < 0.
ReplayErrors CompareReplays(std::span<const ReplayPass> run,
                            std::span<const ReplayPass> reference,
                            double dt_s,
                            double atol_mol_per_l = IdaOptions{}.atol_concentration);

//! The open-loop base-flow staircase across the steep region of the titration curve: the
//! regulatory influent (0.05, 0.0055, 0.005 mol/L, 5000 cal/mol, 2 L/min, 298 K, no drift)
//! and the base flow held at each level for hold_s, split fixed.
struct BaseFlowStaircase {
  //! BF levels [L/min]; equivalence is near 1.11 (0.0555 mol/L of acid at 2 L/min, 0.1 M base).
  std::vector<double> levels_lpm = {1.00, 1.08, 1.10, 1.12, 1.15, 1.30, 1.12, 1.11, 1.09, 1.05};
  double hold_s = 20.0;  //!< time at each level [s]
  double split = 0.6;    //!< fraction of BF into mixer 1 [-]
  double dt_s = 0.2;     //!< sample period [s]
};

//! The staircase's inputs, one per sample (round(hold_s / dt_s) per level). Throws
//! std::invalid_argument on an empty or negative level, hold_s < dt_s, dt_s <= 0 or a split
//! outside [0, 1].
std::vector<MixerInputs> StaircaseInputs(const BaseFlowStaircase& s);

//! The plant's state for the staircase's first level held for ever (steady state of the
//! mass balance): the start of its replays.
PlantState StaircaseInitialState(const BaseFlowStaircase& s, const PlantParams& p);

//! Least-squares slope of log10(y) against log10(x) (the observed order when x is a step and
//! y an error) [-]. Throws std::invalid_argument when sizes differ, fewer than 2 points, or
//! any value is not positive and finite.
double LogLogSlope(std::span<const double> x, std::span<const double> y);

//! One point of a work-precision curve.
struct WorkPoint {
  double error = 0.0;  //!< e.g. max effluent pH error [pH]
  double cpu_s = 0.0;  //!< work [s]
};

//! The work needed to reach `target` error on a curve: the cheapest point with error <=
//! target, with log10(work) interpolated linearly in log10(error) between it and the most
//! expensive cheaper point whose error is above target. nullopt when no point reaches target;
//! when the cheapest point already does, its own work (an upper bound) and `bracketed` false.
struct MatchedWork {
  double cpu_s = 0.0;
  bool bracketed = false;  //!< target lies between two measured points
};
std::optional<MatchedWork> WorkAtError(std::span<const WorkPoint> curve, double target);

//! Explicit Euler's stability limit on the plant for inputs `in`: 2 min_v tau_v over the
//! mixers (and the blender), tau_v = 60 V / F_out,v [s]. The balances are lower triangular,
//! so Euler's amplification factors are 1 - dt / tau_v; the fastest vessel's leaves [-1, 1]
//! above the limit. Throws
//! std::invalid_argument when a vessel has no outflow.
double EulerStabilityLimit(const MixerInputs& in, const PlantParams& p);

}  // namespace pmbc::model
