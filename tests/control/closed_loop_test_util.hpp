// Helpers of the closed-loop tests: a run over the thesis's random stream, its trace, and
// section 6.2's "control is regained" criterion.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "control/closed_loop.hpp"
#include "model/plant_engine.hpp"
#include "model/random.hpp"

namespace pmbc::control::closed_loop_test {

//! One run's passes: the true effluent pH and the controller's model, with the summary.
struct Trace {
  std::vector<double> time, ph_out, af, dgf;
  std::vector<bool> adapted;
  ClosedLoopSummary summary;
};

//! The closed loop `o` over QuickBASIC's stream seeded with `seed`, traced pass by pass.
inline Trace RunTrace(std::int64_t seed, const ClosedLoopOptions& o = {}) {
  model::QBasicRandom rng(static_cast<double>(seed));
  Trace t;
  t.summary = RunClosedLoop(o, rng, [&t](const PassRecord& r) {
    t.time.push_back(r.time_s);
    t.ph_out.push_back(r.ph[2]);
    t.af.push_back(r.af_fict);
    t.dgf.push_back(r.dg_fict);
    t.adapted.push_back(r.adapted);
  });
  return t;
}

//! The summary of the closed loop `o` on `engine`, QuickBASIC's stream seeded with `seed`.
inline ClosedLoopSummary RunSummary(std::int64_t seed,
                                    model::EngineKind engine,
                                    ClosedLoopOptions o = {}) {
  o.engine = engine;
  model::QBasicRandom rng(static_cast<double>(seed));
  return RunClosedLoop(o, rng);
}

//! The first time in [from, before) at which the true effluent enters 7 +- 0.5 and stays
//! there for 30 s; nullopt if none.
inline std::optional<double> RegainedAt(const Trace& t, double from, double before) {
  constexpr double kBand = 0.5;  // [pH] section 6.2's "control is regained"
  constexpr double kHold_s = 30.0;
  for (std::size_t i = 0; i < t.time.size(); ++i) {
    if (t.time[i] < from || t.time[i] >= before) continue;
    bool held = true;
    for (std::size_t j = i; j < t.time.size() && t.time[j] < t.time[i] + kHold_s; ++j) {
      if (std::abs(t.ph_out[j] - 7.0) > kBand) {
        held = false;
        break;
      }
    }
    if (held) return t.time[i];
  }
  return std::nullopt;
}

}  // namespace pmbc::control::closed_loop_test
