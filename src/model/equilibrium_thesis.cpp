#include "model/equilibrium_thesis.hpp"

#include <array>
#include <cmath>

namespace pmbc::model {

namespace {

// One thesis Newton solve, pass by pass (DataGen's label 200): ThesisSpeciation runs one to its
// end, ThesisSpeciation3 three side by side. One body, so both do the same arithmetic.
class NewtonLane {
 public:
  NewtonLane(const Composition& c, double ka, double kw, const ThesisNewtonState& state)
      : wa_(c.weak_acid),
        sa_(c.strong_acid),
        salt_(c.salt),
        basek_(c.base),
        ka_(ka),
        kw_(kw),
        x_(state.x),
        del_(state.delta),
        // PMBC.BAS keeps h from the previous call (STATIC); only the first pass would read it
        // before it is set, and then only after an accepted step, which sets it.
        h_(sa_ + x_ + del_) {}

  // One pass of the loop; true when the solve has ended (converged, or at the cap).
  bool Pass(const ThesisNewtonOptions& options) {
    if (pass_ >= options.max_passes) {
      r_.converged = false;
      return true;
    }
    ++pass_;
    const double wa = wa_;
    const double sa = sa_;
    const double salt = salt_;
    const double basek = basek_;
    const double x = x_;
    const double del = del_;
    // 200 [PMBC.BAS DataGen]
    const double f1 = ka_ * (wa - x) - (sa + x + del) * (x + salt);
    const double f2 = kw_ - (sa + x + del) * (del + basek);
    const double df1dx = -ka_ - 2.0 * x - sa - del - salt;
    const double df1ddel = -x - salt;
    const double df2dx = -del - basek;
    const double df2ddel = -sa - x - 2.0 * del - basek;
    const double det = df1dx * df2ddel - df1ddel * df2dx;
    if (det == 0.0) {
      x_ = x * 0.03;
      del_ = del * 0.03;
      ++r_.singular_restarts;
      return false;
    }
    const double dx = (f2 * df1ddel - f1 * df2ddel) / det;
    const double ddel = (f1 * df2dx - f2 * df1dx) / det;
    x_ = x + dx;
    del_ = del + ddel;
    h_ = sa + x_ + del_;
    if (h_ < 0.0) {
      x_ = x_ * 1.5;
      del_ = del_ * 0.03;
      ++r_.negative_restarts;
      return false;
    }
    ++r_.iterations;
    // IF (ABS(dx) > 1D-14) AND (ABS(ddel) > 1D-14) THEN GO TO 200
    return !(std::abs(dx) > options.step_tolerance && std::abs(ddel) > options.step_tolerance);
  }

  ThesisSpeciationResult Finish(ThesisNewtonState& state) {
    state.x = x_;
    state.delta = del_;
    r_.hydrogen = h_;
    // z = LOG(10.0D0): ph = -1*LOG(h)/z
    const double z = std::log(10.0);
    r_.ph = -1.0 * std::log(h_) / z;
    return r_;
  }

 private:
  double wa_, sa_, salt_, basek_, ka_, kw_;
  double x_, del_, h_;
  int pass_ = 0;
  ThesisSpeciationResult r_;
};

}  // namespace

ThesisSpeciationResult ThesisSpeciation(const Composition& c,
                                        double ka,
                                        double kw,
                                        ThesisNewtonState& state,
                                        const ThesisNewtonOptions& options) {
  NewtonLane lane(c, ka, kw, state);
  while (!lane.Pass(options)) {
  }
  return lane.Finish(state);
}

std::array<ThesisSpeciationResult, 3> ThesisSpeciation3(const std::array<Composition, 3>& c,
                                                        const std::array<double, 3>& ka,
                                                        const std::array<double, 3>& kw,
                                                        std::array<ThesisNewtonState*, 3> state,
                                                        const ThesisNewtonOptions& options) {
  NewtonLane l0(c[0], ka[0], kw[0], *state[0]);
  NewtonLane l1(c[1], ka[1], kw[1], *state[1]);
  NewtonLane l2(c[2], ka[2], kw[2], *state[2]);
  bool d0 = false;
  bool d1 = false;
  bool d2 = false;
  // The three chains are independent: passes of one overlap the others' in the CPU.
  while (!(d0 && d1 && d2)) {
    if (!d0) d0 = l0.Pass(options);
    if (!d1) d1 = l1.Pass(options);
    if (!d2) d2 = l2.Pass(options);
  }
  return {l0.Finish(*state[0]), l1.Finish(*state[1]), l2.Finish(*state[2])};
}

}  // namespace pmbc::model
