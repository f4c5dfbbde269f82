#include "model/equilibrium_thesis.hpp"

#include <cmath>

namespace pmbc::model {

ThesisSpeciationResult ThesisSpeciation(const Composition& c,
                                        double ka,
                                        double kw,
                                        ThesisNewtonState& state,
                                        const ThesisNewtonOptions& options) {
  const double wa = c.weak_acid;
  const double sa = c.strong_acid;
  const double salt = c.salt;
  const double basek = c.base;
  double x = state.x;
  double del = state.delta;
  // PMBC.BAS keeps h from the previous call (STATIC); only the first pass would read it
  // before it is set, and then only after an accepted step, which sets it.
  double h = sa + x + del;
  double dx = 0.0;
  double ddel = 0.0;

  ThesisSpeciationResult r;
  for (int pass = 0;; ++pass) {
    if (pass >= options.max_passes) {
      r.converged = false;
      break;
    }
    // 200 [PMBC.BAS DataGen]
    const double f1 = ka * (wa - x) - (sa + x + del) * (x + salt);
    const double f2 = kw - (sa + x + del) * (del + basek);
    const double df1dx = -ka - 2.0 * x - sa - del - salt;
    const double df1ddel = -x - salt;
    const double df2dx = -del - basek;
    const double df2ddel = -sa - x - 2.0 * del - basek;
    const double det = df1dx * df2ddel - df1ddel * df2dx;
    if (det == 0.0) {
      x = x * 0.03;
      del = del * 0.03;
      ++r.singular_restarts;
      continue;
    }
    dx = (f2 * df1ddel - f1 * df2ddel) / det;
    ddel = (f1 * df2dx - f2 * df1dx) / det;
    x = x + dx;
    del = del + ddel;
    h = sa + x + del;
    if (h < 0.0) {
      x = x * 1.5;
      del = del * 0.03;
      ++r.negative_restarts;
      continue;
    }
    ++r.iterations;
    // IF (ABS(dx) > 1D-14) AND (ABS(ddel) > 1D-14) THEN GO TO 200
    if (std::abs(dx) > options.step_tolerance && std::abs(ddel) > options.step_tolerance) {
      continue;
    }
    break;
  }
  state.x = x;
  state.delta = del;
  r.hydrogen = h;
  // z = LOG(10.0D0): ph = -1*LOG(h)/z
  const double z = std::log(10.0);
  r.ph = -1.0 * std::log(h) / z;
  return r;
}

}  // namespace pmbc::model
