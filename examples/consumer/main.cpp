// pmbc as a library, from an installed package: the base case of the thesis and one speciation.
//
// Problem: run the base-case closed loop of `pmbc run` (the step scenario of W89 6.2, the
// thesis engine, the QuickBASIC stream with seed 747) and print its IAE, which must be the
// one `pmbc run` prints (the same rounding to 0.1); then solve the equilibrium of the
// thesis's base wastewater (W89 Table 6.1: weak acid 0.05, strong acid 0.0055, salt
// 0.005 mol/L, no base, dG 5000 cal/mol, 298 K) and print its pH. [W89 Eq. 4.2.1, App. A]
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "control/closed_loop.hpp"
#include "io/atomic_file.hpp"
#include "io/provenance.hpp"
#include "io/version.hpp"
#include "model/composition.hpp"
#include "model/equilibrium.hpp"
#include "model/influent.hpp"
#include "model/random.hpp"
#include "scenario/scenario.hpp"

int main() {
  namespace model = pmbc::model;
  std::printf("pmbc %s (headers), package %s\n", PMBC_VERSION, PMBC_PACKAGE_VERSION);
  // The build's provenance, from the installed library (the revision of the build installed).
  std::printf("revision: %.*s (library)\n",
              static_cast<int>(pmbc::io::Revision().size()),
              pmbc::io::Revision().data());

  // The closed loop, as app/cmd_run.cpp runs it.
  const pmbc::scenario::Scenario sc = pmbc::scenario::BuiltinScenario("step");
  std::unique_ptr<model::RandomStream> rng = model::MakeRandomStream(sc.rng, sc.seed);
  const pmbc::control::ClosedLoopSummary s = pmbc::control::RunClosedLoop(sc.options, *rng);
  // Rounded to 0.1 and printed in the shortest form that reads back, as `pmbc run` does.
  const std::string iae = pmbc::io::FormatDouble(std::round(s.iae * 10.0) / 10.0);
  std::printf("closed loop: scenario %s, engine %s, seed %lld (%s): IAE %s, %d passes\n",
              sc.name.c_str(),
              model::ToString(sc.options.engine).c_str(),
              static_cast<long long>(sc.seed),
              model::ToString(sc.rng).c_str(),
              iae.c_str(),
              s.passes);

  // The base wastewater: the regulatory schedule's level, with no base added.
  const model::InfluentSchedule schedule = model::RegulatorySchedule();
  const model::InfluentLevel& level = schedule.levels[0];
  const model::Composition wastewater{.weak_acid = level.weak_acid,
                                      .strong_acid = level.strong_acid,
                                      .salt = level.salt,
                                      .base = 0.0};
  const model::SpeciationResult eq =
      model::SolveSpeciation(wastewater, level.dg_cal_per_mol, schedule.temperature_k);
  if (eq.status != model::SpeciationStatus::kConverged) {
    std::fprintf(stderr, "speciation did not converge\n");
    return 1;
  }
  std::printf(
      "speciation: weak acid %g, strong acid %g, salt %g, base %g mol/L, "
      "dG %g cal/mol, %g K: pH %s\n",
      wastewater.weak_acid,
      wastewater.strong_acid,
      wastewater.salt,
      wastewater.base,
      level.dg_cal_per_mol,
      schedule.temperature_k,
      pmbc::io::FormatDouble(eq.ph).c_str());
  return 0;
}
