// Work-precision study of the plant engines (issue 9): error against the exact engine versus
// CPU time, plant only, on replayed inputs, for the thesis's explicit Euler with substeps and
// for IDA over rtol with the pH in and out of the error test; Euler's observed order and its
// stability limit; the work at matched effluent errors. Writes CSV files into a directory:
//   cmake --build build -j2 --target accuracy_work_precision
//   build/benchmarks/accuracy_work_precision --out-dir benchmarks/results    (a minute or two)
//
//   wp_errors.csv   one row per (input, span, method, setting): errors and work counters
//                   (deterministic: the same bytes on every run and machine build); the
//                   invariants compared only above the ida engine's atol (work_precision.hpp)
//   wp_times.csv    the CPU time of each row's replay, timed in a separate loop (not
//                   reproducible; the minimum over repetitions)
//   order.csv       Euler's observed order: least-squares slopes of log error on log dt
//   stability.csv   Euler's error at sample periods around its stability limit (deterministic)
//   plant.csv       residence times of each mixer over each full input, Euler's limit and the
//                   gain of the effluent's titration curve
//   matched.csv     CPU time of Euler and IDA at matched max effluent-pH errors, and the
//                   crossover (from the times: not reproducible)
//
// Inputs (SPEC 1.2: the plant is linear in its differential states, not stiff, and its
// algebra does not feed back into them):
//   step_loop   the exact engine's closed loop of the step scenario (base case, seed 747,
//               QuickBASIC stream), recorded pass by pass: 8999 samples, 1800 s
//   staircase   open-loop base-flow steps across the steep region (model::BaseFlowStaircase):
//               1000 samples, 200 s
// Each over its full length ("full") and over a 10 s window around a crossing of the steep
// region ("window"), started from the exact engine's state at the window's start. Euler's
// finest steps (down to 1e-7 s: 2e6 substeps per sample) run only on the windows: over 1800 s
// dt = 1e-7 s would be 1.8e10 steps. Full spans stop at dt = 4e-6 s (step loop) and 2e-6 s
// (staircase).
#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "control/closed_loop.hpp"
#include "io/atomic_file.hpp"
#include "model/equilibrium.hpp"
#include "model/exact_mixer.hpp"
#include "model/random.hpp"
#include "model/replay.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"
#include "model/work_precision.hpp"

namespace {

using namespace pmbc;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A set of replayed inputs and its exact reference.
struct Case {
  std::string input;  // step_loop | staircase
  std::string span;   // full | window
  double t0_s = 0.0;  // plant time at the start of the first sample [s]
  std::vector<model::MixerInputs> inputs;
  model::PlantState initial;
  model::PlantParams params;
  model::ReplayResult exact;
};

struct Method {
  std::string name;  // euler | ida
  int substeps = 1;
  double rtol = kNaN;
  bool ph_in = true;
  model::EngineKind kind() const {
    return name == "euler" ? model::EngineKind::kThesis : model::EngineKind::kIda;
  }
  model::EngineOptions options() const {
    model::EngineOptions o;
    o.euler_substeps = substeps;
    if (name == "ida") {
      o.ida.rtol = rtol;
      o.ida.ph_in_error_test = ph_in;
    }
    return o;
  }
  std::string setting() const {
    char b[48];
    if (name == "euler") {
      std::snprintf(b, sizeof b, "n%d", substeps);
    } else {
      std::snprintf(b, sizeof b, "rtol%g_%s", rtol, ph_in ? "ph_in" : "ph_out");
    }
    return b;
  }
};

std::vector<model::MixerInputs> RecordStepLoop() {
  control::ClosedLoopOptions o;
  o.engine = model::EngineKind::kExact;
  model::QBasicRandom rng(747.0);
  std::vector<model::MixerInputs> v;
  control::RunClosedLoop(
      o, rng, [&v](const control::PassRecord& p) { v.push_back(control::MixerInputsOf(p)); });
  return v;
}

Case MakeCase(const std::string& input,
              const std::string& span,
              double t0_s,
              std::vector<model::MixerInputs> inputs,
              const model::PlantState& initial) {
  Case c;
  c.input = input;
  c.span = span;
  c.t0_s = t0_s;
  c.inputs = std::move(inputs);
  c.initial = initial;
  c.exact = model::Replay(c.inputs, model::EngineKind::kExact, c.params, c.initial);
  return c;
}

// The window [t0, t0 + 10 s) of a full case, from the exact state at t0.
Case Window(const Case& full, double t0_s) {
  constexpr double kWindowS = 10.0;
  const auto i0 = static_cast<std::size_t>(std::llround((t0_s - full.t0_s) / full.params.dt_s));
  const auto n = static_cast<std::size_t>(std::llround(kWindowS / full.params.dt_s));
  const model::PlantState start = i0 == 0 ? full.initial : full.exact.passes[i0 - 1].state;
  std::vector<model::MixerInputs> in(full.inputs.begin() + static_cast<std::ptrdiff_t>(i0),
                                     full.inputs.begin() + static_cast<std::ptrdiff_t>(i0 + n));
  return MakeCase(full.input, "window", t0_s, std::move(in), start);
}

double CpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

volatile double g_sink = 0.0;

// CPU time of one replay of the case through the engine, plant only (engine Steps, nothing
// stored): the minimum over repetitions, repeated until 0.3 s in all (at most 30).
std::pair<double, int> TimeReplay(const Case& c,
                                  model::EngineKind kind,
                                  const model::EngineOptions& options) {
  std::vector<double> t;
  double total = 0.0;
  while (t.empty() || (total < 0.3 && t.size() < 30)) {
    const auto engine = model::MakeEngine(kind, c.params, c.initial, options);
    double sink = 0.0;
    const double t0 = CpuNow();
    for (const model::MixerInputs& in : c.inputs) sink += engine->Step(in).ph[2];
    const double dt = CpuNow() - t0;
    g_sink = g_sink + sink;
    t.push_back(dt);
    total += dt;
  }
  return {*std::min_element(t.begin(), t.end()), static_cast<int>(t.size())};
}

std::pair<double, int> TimeReplay(const Case& c, const Method& m) {
  return TimeReplay(c, m.kind(), m.options());
}

double TimeExact(const Case& c) { return TimeReplay(c, model::EngineKind::kExact, {}).first; }

std::string G(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

struct Row {
  const Case* c = nullptr;
  Method m;
  bool failed = false;
  double failure_time_s = kNaN;
  model::ReplayErrors e;
  model::EngineStats s;
  double cpu_s = kNaN;
  int reps = 0;
};

Row RunRow(const Case& c, const Method& m) {
  Row r;
  r.c = &c;
  r.m = m;
  try {
    const model::ReplayResult res =
        model::Replay(c.inputs, m.kind(), c.params, c.initial, m.options());
    r.e = model::CompareReplays(res.passes, c.exact.passes, c.params.dt_s);
    r.s = res.stats;
  } catch (const model::ReplayFailure& f) {
    r.failed = true;
    r.failure_time_s = c.t0_s + f.info().time_s;
    r.s = f.partial().stats;
    std::fprintf(
        stderr, "%s %s %s: %s\n", c.input.c_str(), c.span.c_str(), m.setting().c_str(), f.what());
  }
  if (!r.failed) {
    const auto [t, reps] = TimeReplay(c, m);
    r.cpu_s = t;
    r.reps = reps;
  }
  std::fprintf(stderr,
               "  %s %s %-22s max dpH_out %-10s cpu %s s\n",
               c.input.c_str(),
               c.span.c_str(),
               m.setting().c_str(),
               r.failed ? "failed" : G(r.e.max_abs_ph[2]).c_str(),
               G(r.cpu_s).c_str());
  return r;
}

void WriteErrors(std::ostream& os, const std::vector<Row>& rows) {
  os << "input,span,t0_s,t1_s,passes,method,setting,dt_s,rtol,ph_in_error_test,failed,failure_time_"
        "s,"
        "max_ph_in,max_ph_mid,max_ph_out,rms_ph_in,rms_ph_mid,rms_ph_out,max_ph_out_time_s,"
        "final_ph_in,final_ph_mid,final_ph_out,max_invariant_rel,final_invariant_rel,"
        "final_invariant_digits,max_temperature_k,digits_ph_out,newton_iterations,ida_steps,"
        "ida_residual_evals,ida_jacobian_evals,ida_nonlinear_iterations,"
        "ida_nonlinear_conv_failures,ida_error_test_failures,invariants_compared,"
        "final_invariants_compared\n";
  for (const Row& r : rows) {
    const Case& c = *r.c;
    const double dt = r.m.name == "euler" ? c.params.dt_s / r.m.substeps : kNaN;
    const double t1 = c.t0_s + c.params.dt_s * static_cast<double>(c.inputs.size());
    os << c.input << ',' << c.span << ',' << G(c.t0_s) << ',' << G(t1) << ',' << c.inputs.size()
       << ',' << r.m.name << ',' << r.m.setting() << ',' << G(dt) << ',' << G(r.m.rtol) << ','
       << (r.m.name == "ida" ? (r.m.ph_in ? "1" : "0") : "") << ',' << (r.failed ? 1 : 0) << ','
       << G(r.failure_time_s) << ',';
    const model::ReplayErrors& e = r.e;
    if (r.failed) {
      for (int k = 0; k < 15; ++k) os << "nan,";
    } else {
      for (double v : e.max_abs_ph) os << G(v) << ',';
      for (double v : e.rms_ph) os << G(v) << ',';
      os << G(c.t0_s + e.max_abs_ph_out_time_s) << ',';
      for (double v : e.final_abs_ph) os << G(v) << ',';
      os << G(e.max_invariant_rel) << ',' << G(e.final_invariant_rel) << ','
         << G(e.final_invariant_digits) << ',' << G(e.max_temperature_k) << ','
         << G(e.max_abs_ph[2] > 0.0 ? -std::log10(e.max_abs_ph[2])
                                    : std::numeric_limits<double>::infinity())
         << ',';
    }
    const model::EngineStats& s = r.s;
    os << s.newton_iterations + s.speciation_iterations << ',' << s.ida_steps << ','
       << s.ida_residual_evals << ',' << s.ida_jacobian_evals << ',' << s.ida_nonlinear_iterations
       << ',' << s.ida_nonlinear_conv_failures << ',' << s.ida_error_test_failures << ',';
    if (r.failed) {
      os << "nan,nan\n";
    } else {
      os << e.invariants_compared << ',' << e.final_invariants_compared << '\n';
    }
  }
}

void WriteTimes(std::ostream& os, const std::vector<Row>& rows, const std::vector<Case>& cases) {
  os << "input,span,method,setting,cpu_s,repetitions,max_ph_out,exact_cpu_s\n";
  std::vector<double> exact_cpu;
  for (const Case& c : cases) exact_cpu.push_back(TimeExact(c));
  for (const Row& r : rows) {
    const auto ci = static_cast<std::size_t>(r.c - cases.data());
    os << r.c->input << ',' << r.c->span << ',' << r.m.name << ',' << r.m.setting() << ','
       << G(r.cpu_s) << ',' << r.reps << ',' << (r.failed ? "nan" : G(r.e.max_abs_ph[2])) << ','
       << G(exact_cpu[ci]) << '\n';
  }
}

// Euler's observed order: slopes of the invariants' max error and of the pH's on log dt.
void WriteOrder(std::ostream& os, const std::vector<Row>& rows) {
  os << "input,span,quantity,dt_min_s,dt_max_s,points,slope\n";
  struct Range {
    double lo, hi;
  };
  for (const char* input : {"step_loop", "staircase"}) {
    for (const char* span : {"full", "window"}) {
      for (const Range rg : {Range{2e-4, 2e-2}, Range{2e-2, 0.2}, Range{1e-6, 1e-4}}) {
        for (const char* q : {"max_invariant_rel", "max_ph_out", "rms_ph_out"}) {
          std::vector<double> dt, err;
          for (const Row& r : rows) {
            if (r.m.name != "euler" || r.c->input != input || r.c->span != span || r.failed)
              continue;
            const double d = r.c->params.dt_s / r.m.substeps;
            if (d < rg.lo * (1 - 1e-9) || d > rg.hi * (1 + 1e-9)) continue;
            const double v = std::strcmp(q, "max_invariant_rel") == 0 ? r.e.max_invariant_rel
                             : std::strcmp(q, "max_ph_out") == 0      ? r.e.max_abs_ph[2]
                                                                      : r.e.rms_ph[2];
            dt.push_back(d);
            err.push_back(v);
          }
          if (dt.size() < 2) continue;
          os << input << ',' << span << ',' << q << ',' << G(rg.lo) << ',' << G(rg.hi) << ','
             << dt.size() << ',' << G(model::LogLogSlope(dt, err)) << '\n';
        }
      }
    }
  }
}

// Euler's stability: constant inputs at the valve's largest flow (BF 1.5 L/min, split 0.6,
// the regulatory influent), from the listing's initial state, 60 s; the mixers by explicit
// Euler (ThesisEulerStep, n steps of T/n per sample T) against the exact solution at each
// sample. Above the limit the error grows as |1 - dt/tau|^steps.
void WriteStability(std::ostream& os) {
  os << "sample_s,substeps,dt_s,limit_s,amplification,max_invariant_rel,final_invariant_rel,"
        "stable\n";
  model::BaseFlowStaircase st;
  st.levels_lpm = {1.5};
  st.hold_s = 1.0;
  const model::MixerInputs in = model::StaircaseInputs(st).front();
  struct Point {
    double sample_s;
    int n;
  };
  std::vector<Point> pts;
  for (double t : {0.2, 0.4, 0.5, 0.6, 0.65, 0.68, 0.69, 0.70, 0.72, 0.75, 0.8, 0.9, 1.0}) {
    pts.push_back({t, 1});
  }
  for (int n : {2, 3, 5, 10}) pts.push_back({1.0, n});
  for (const Point& pt : pts) {
    model::PlantParams p;
    p.dt_s = pt.sample_s;
    model::PlantParams sub = p;
    sub.dt_s = pt.sample_s / pt.n;
    const double limit = model::EulerStabilityLimit(in, p);
    const double tau = limit / 2.0;
    model::PlantState e = model::ListingInitialState(), x = e;
    const auto samples = static_cast<int>(std::llround(60.0 / pt.sample_s));
    double worst = 0.0, last = 0.0;
    std::array<double, 4> scale{};
    const model::PlantState ss = model::SteadyState(in, p);
    const std::array<const model::MixerState*, 4> vessels = {
        &ss.mixers[0], &ss.mixers[1], &x.mixers[0], &x.mixers[1]};
    for (const model::MixerState* m : vessels) {
      const std::array<double, 4> v = {m->composition.weak_acid,
                                       m->composition.strong_acid,
                                       m->composition.salt,
                                       m->composition.base};
      for (std::size_t q = 0; q < 4; ++q) scale[q] = std::max(scale[q], std::abs(v[q]));
    }
    for (int i = 0; i < samples; ++i) {
      for (int k = 0; k < pt.n; ++k) model::ThesisEulerStep(e, in, sub);
      model::ExactMixerStep(x, in, p);
      double err = 0.0;
      for (std::size_t m = 0; m < 2; ++m) {
        const model::Composition& a = e.mixers[m].composition;
        const model::Composition& b = x.mixers[m].composition;
        err = std::max({err,
                        std::abs(a.weak_acid - b.weak_acid) / scale[0],
                        std::abs(a.strong_acid - b.strong_acid) / scale[1],
                        std::abs(a.salt - b.salt) / scale[2],
                        std::abs(a.base - b.base) / scale[3]});
      }
      if (!std::isfinite(err)) err = std::numeric_limits<double>::infinity();
      worst = std::max(worst, err);
      last = err;
    }
    os << G(pt.sample_s) << ',' << pt.n << ',' << G(sub.dt_s) << ',' << G(limit) << ','
       << G(std::abs(1.0 - sub.dt_s / tau)) << ',' << G(worst) << ',' << G(last) << ','
       << (sub.dt_s < limit ? 1 : 0) << '\n';
  }
}

// Work at matched errors: of the effluent pH (the max over the samples, as the issue asks, and
// the RMS) and of the invariants (max). Where no Euler setting reached the target, Euler's work
// is also extrapolated at first order from its most accurate setting (error ~ dt, work ~ 1/dt:
// work = work_finest * error_finest / target), flagged. The crossover, where Euler's curve and
// IDA's (pH in the error test) meet: the largest error on a grid of 0.05 decade, among errors
// both measured curves bracket, below which Euler is the slower.
void WriteMatched(std::ostream& os, const std::vector<Row>& rows, const std::vector<Case>& cases) {
  os << "input,span,metric,target,euler_cpu_s,euler_bracketed,euler_extrapolated_cpu_s,"
        "ida_ph_in_cpu_s,ida_ph_in_bracketed,ida_ph_out_cpu_s,ida_ph_out_bracketed,"
        "euler_over_ida_ph_in,ratio_uses_extrapolation,crossover\n";
  for (const Case& c : cases) {
    for (const char* metric : {"max_ph_out", "rms_ph_out", "max_invariant_rel"}) {
      const auto value = [metric](const Row& r) {
        if (std::strcmp(metric, "max_ph_out") == 0) return r.e.max_abs_ph[2];
        if (std::strcmp(metric, "rms_ph_out") == 0) return r.e.rms_ph[2];
        return r.e.max_invariant_rel;
      };
      std::vector<model::WorkPoint> eu, in, out;
      for (const Row& r : rows) {
        if (r.c != &c || r.failed) continue;
        const model::WorkPoint w{.error = value(r), .cpu_s = r.cpu_s};
        if (r.m.name == "euler") eu.push_back(w);
        if (r.m.name == "ida") (r.m.ph_in ? in : out).push_back(w);
      }
      model::WorkPoint finest{.error = kNaN, .cpu_s = kNaN};
      for (const model::WorkPoint& w : eu) {
        if (std::isnan(finest.error) || w.error < finest.error) finest = w;
      }
      double crossover = kNaN;
      std::optional<double> prev_sign;
      for (int i = 20; i <= 200; ++i) {  // 1e-1 .. 1e-10
        const double target = std::pow(10.0, -0.05 * i);
        const auto a = model::WorkAtError(eu, target);
        const auto b = model::WorkAtError(in, target);
        if (!a || !b || !a->bracketed || !b->bracketed) continue;
        const double sign = a->cpu_s > b->cpu_s ? 1.0 : -1.0;
        if (prev_sign && *prev_sign < 0 && sign > 0 && std::isnan(crossover)) crossover = target;
        prev_sign = sign;
      }
      for (double target : {1e-3, 1e-4, 1e-5, 1e-6}) {
        const auto a = model::WorkAtError(eu, target);
        const auto b = model::WorkAtError(in, target);
        const auto d = model::WorkAtError(out, target);
        const double extrapolated =
            !a && finest.error > target ? finest.cpu_s * finest.error / target : kNaN;
        const auto val = [](const std::optional<model::MatchedWork>& w) {
          return w ? G(w->cpu_s) + "," + (w->bracketed ? "1" : "0") : std::string("nan,");
        };
        const double euler = a ? a->cpu_s : extrapolated;
        os << c.input << ',' << c.span << ',' << metric << ',' << G(target) << ',' << val(a) << ','
           << G(extrapolated) << ',' << val(b) << ',' << val(d) << ','
           << (b ? G(euler / b->cpu_s) : "nan") << ',' << (a ? 0 : 1) << ',' << G(crossover)
           << '\n';
      }
    }
  }
}

// The residence times tau = 60 V / F_out of each mixer over each full input [s], Euler's
// stability limit 2 min tau over the input, and the gain of the effluent's titration curve,
// |dpH/d eps| at the exact engine's effluent of every sample [pH per mol/L]: with F the charge
// balance of equilibrium.hpp, dh/d eps = -1 / (dF/dh), so [W89 Eqs 3.4.1-3.4.3]
//   |dpH/d eps| = 1 / (ln 10 h dF/dh)
void WritePlant(std::ostream& os, const std::vector<Case>& cases) {
  os << "input,passes,tau_mixer1_min_s,tau_mixer1_max_s,tau_mixer2_min_s,tau_mixer2_max_s,"
        "euler_limit_min_s,gain_out_min,gain_out_median,gain_out_max\n";
  for (const Case& c : cases) {
    if (c.span != "full") continue;
    double t1lo = kNaN, t1hi = kNaN, t2lo = kNaN, t2hi = kNaN, lim = kNaN;
    std::vector<double> gain;
    for (std::size_t i = 0; i < c.inputs.size(); ++i) {
      const model::MixerInputs& in = c.inputs[i];
      const double f1 = in.influent.flow_lpm + in.base_flow_1_lpm;
      const double f2 = f1 + in.base_flow_2_lpm;
      const double t1 = 60.0 * c.params.mixer_volume_l / f1,
                   t2 = 60.0 * c.params.mixer_volume_l / f2;
      t1lo = std::fmin(t1lo, t1);
      t1hi = std::fmax(t1hi, t1);
      t2lo = std::fmin(t2lo, t2);
      t2hi = std::fmax(t2hi, t2);
      lim = std::fmin(lim, model::EulerStabilityLimit(in, c.params));
      const model::MixerState& out = c.exact.passes[i].state.mixers[1];
      const double ka = model::DissociationConstant(in.influent.dg_cal_per_mol, out.temperature_k);
      const double kw = model::WaterIonProduct(out.temperature_k);
      const double h = std::pow(10.0, -c.exact.passes[i].values.ph[2]);
      gain.push_back(1.0 /
                     (std::log(10.0) * h * model::ChargeBalanceSlope(out.composition, ka, kw, h)));
    }
    std::sort(gain.begin(), gain.end());
    os << c.input << ',' << c.inputs.size() << ',' << G(t1lo) << ',' << G(t1hi) << ',' << G(t2lo)
       << ',' << G(t2hi) << ',' << G(lim) << ',' << G(gain.front()) << ','
       << G(gain[gain.size() / 2]) << ',' << G(gain.back()) << '\n';
  }
}

// Whole or not at all (io/atomic_file.hpp).
void Write(const std::filesystem::path& path, const std::string& text) {
  io::WriteFileAtomically(path.string(), [&text](std::ostream& out) { out << text; });
}

int Usage(const char* msg) {
  std::fprintf(stderr,
               "accuracy_work_precision: %s\n"
               "usage: accuracy_work_precision --out-dir DIR\n"
               "  writes wp_errors.csv, wp_times.csv, order.csv, stability.csv, matched.csv, "
               "plant.csv into DIR (an existing directory)\n",
               msg);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path dir;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--out-dir") == 0 && i + 1 < argc) {
      dir = argv[++i];
    } else if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      Usage("the work-precision study of benchmarks/RESULTS.md");
      return 0;
    } else {
      return Usage((std::string("unknown or incomplete argument '") + argv[i] + "'").c_str());
    }
  }
  if (dir.empty()) return Usage("--out-dir is required");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    return Usage(
        ("output directory '" + dir.string() + "' does not exist or is not a directory").c_str());
  }

  std::vector<Case> cases;
  cases.reserve(4);
  cases.push_back(
      MakeCase("step_loop", "full", 0.0, RecordStepLoop(), model::ListingInitialState()));
  const model::BaseFlowStaircase st;
  cases.push_back(MakeCase(
      "staircase", "full", 0.0, model::StaircaseInputs(st), model::StaircaseInitialState(st, {})));
  // Windows: after the 400 s upset, where the effluent crosses the steep region (the thesis
  // engine's largest error is at 422.6 s), and the staircase's 1.10 -> 1.12 L/min step at 60 s,
  // across equivalence (1.11 L/min).
  cases.push_back(Window(cases[0], 414.0));
  cases.push_back(Window(cases[1], 58.0));

  std::vector<Method> methods;
  for (int n : {1,    2,    5,     10,    20,    50,     100,    200,    500,     1000,
                2000, 5000, 10000, 20000, 50000, 100000, 200000, 500000, 1000000, 2000000}) {
    methods.push_back({.name = "euler", .substeps = n});
  }
  for (double rtol : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11}) {
    for (bool ph_in : {true, false})
      methods.push_back({.name = "ida", .rtol = rtol, .ph_in = ph_in});
  }
  // The finest Euler step over the full spans: dt 4e-6 s over the step loop's 1800 s (2.3e9
  // steps, about 50 s with the timing), 2e-6 s over the staircase's 200 s.
  const auto full_max_substeps = [](const Case& c) {
    return c.input == "step_loop" ? 50000 : 100000;
  };
  std::vector<Row> rows;
  for (const Case& c : cases) {
    std::fprintf(stderr,
                 "%s %s: %zu samples from t = %g s\n",
                 c.input.c_str(),
                 c.span.c_str(),
                 c.inputs.size(),
                 c.t0_s);
    for (const Method& m : methods) {
      if (m.name == "euler" && c.span == "full" && m.substeps > full_max_substeps(c)) continue;
      rows.push_back(RunRow(c, m));
    }
  }
  std::ostringstream errors, times, order, stability, matched, plant;
  WritePlant(plant, cases);
  WriteErrors(errors, rows);
  WriteTimes(times, rows, cases);
  WriteOrder(order, rows);
  WriteStability(stability);
  WriteMatched(matched, rows, cases);
  Write(dir / "wp_errors.csv", errors.str());
  Write(dir / "wp_times.csv", times.str());
  Write(dir / "order.csv", order.str());
  Write(dir / "stability.csv", stability.str());
  Write(dir / "matched.csv", matched.str());
  Write(dir / "plant.csv", plant.str());
  return 0;
}
