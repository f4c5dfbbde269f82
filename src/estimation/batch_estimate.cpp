// The batch regression of `pmbc estimate`: one fit of a group of readings and its verdict.
// [docs/cli.md, docs/estimation.md]
#include "estimation/batch_estimate.hpp"

#include <algorithm>
#include <cmath>

#include "estimation/estimator_step.hpp"
#include "estimation/estimator_thesis.hpp"

namespace pmbc::estimation {

BatchOutcome FitGroup(const ReadingGroup& g, const BatchFitOptions& s) {
  BatchOutcome out;
  out.readings = static_cast<int>(g.readings.size());
  std::vector<Observation> obs;
  for (const LoggedReading& r : g.readings) {
    obs.push_back(r.obs);
    if (std::isfinite(r.time_s)) {
      out.from_s = std::isnan(out.from_s) ? r.time_s : std::min(out.from_s, r.time_s);
      out.to_s = std::isnan(out.to_s) ? r.time_s : std::max(out.to_s, r.time_s);
    }
    out.base_max = std::max(out.base_max, r.obs.base);
  }
  out.controller = g.controller_after;
  double wsum = 0.0;
  for (const auto& o : obs) wsum += o.weight;
  if (!(wsum > 0.0)) {
    out.result = "no_estimate";
    out.fit_status = "failed";
    out.reason = "every reading in the group has weight 0";
    return out;
  }
  out.id = AssessIdentifiability(obs, s.ph_sd, g.start);
  bool usable = false;
  if (s.thesis) {
    // AdaptPar fits the controller's three readings of one pass (checked by the caller).
    ThesisEstimatorOptions to;
    to.weights = s.weights;
    const ThesisEstimatorResult r = AdaptPar(g.start, *g.run_data, to);
    out.acid = r.acid;
    out.iterations = r.iterations;
    out.temperature_k =
        0.5 * (g.run_data->influent_temperature_k + g.run_data->effluent_temperature_k);
    out.fit_status = !r.converged ? "failed" : r.exgrt_clamped ? "on_bound" : "converged";
    usable = r.converged;
  } else {
    // A run CSV's pass alone is fitted as the controller fitted it (EstimateStep, with the
    // readings' weights); any other group by the batch regression. With a pass's three
    // readings the two are the same fit: Estimate's, or TinySolver's inside the box.
    EstimationResult r;
    if (g.run_data && obs.size() == kNumPoints) {
      EstimatorOptions step = s.ceres;
      for (std::size_t k = 0; k < kNumPoints; ++k) step.weights[k] = obs[k].weight;
      r = EstimateStep(*g.run_data, step, g.start);
    } else {
      r = EstimateObservations(obs, s.ceres, g.start);
    }
    out.acid = r.acid;
    out.iterations = r.iterations;
    out.temperature_k = r.temperature_k;
    out.cost = r.cost;
    out.fit_status = ToString(r.status);
    usable = r.usable();
    if (r.covariance.computed) {
      out.cov = r.covariance.covariance;
      out.af_se = r.covariance.af_standard_error;
      out.dgf_se = r.covariance.dgf_standard_error;
      out.corr = out.cov(0, 1) / (out.af_se * out.dgf_se);
    }
    if (!usable) out.reason = r.message;
  }
  if (!out.id.identifiable) {
    out.result = "not_identifiable";
    out.reason = "not identifiable: " + out.id.reason;
  } else if (!usable) {
    out.result = "no_estimate";
    if (out.reason.empty()) out.reason = "the estimator's fit is " + out.fit_status;
  } else {
    out.result = "estimate";
  }
  return out;
}

}  // namespace pmbc::estimation
