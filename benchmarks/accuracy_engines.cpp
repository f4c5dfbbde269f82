// Accuracy of the plant engines: the figures of docs/engines.md, as CSV on stdout
// (study,case,measure,value). No timing here (bm_replay times the same replays).
//   cmake --build build -j2 && build/benchmarks/accuracy_engines
//
// Inputs: the exact engine's closed loop of the step scenario (base case, seed 747),
// recorded pass by pass and replayed open loop, so that every engine sees the same inputs.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "control/closed_loop.hpp"
#include "model/exact_engine.hpp"
#include "model/exact_mixer.hpp"
#include "model/mass_balance.hpp"
#include "model/random.hpp"
#include "model/replay.hpp"
#include "model/thesis_engine.hpp"

namespace {

using namespace pmbc;

void Emit(const std::string& study, const std::string& c, const std::string& measure, double v) {
  std::printf("%s,%s,%s,%.6g\n", study.c_str(), c.c_str(), measure.c_str(), v);
}

struct Recording {
  std::vector<model::MixerInputs> inputs;
  std::vector<std::array<double, 3>> ph;
};

Recording Record(std::int64_t seed, model::EngineKind engine) {
  control::ClosedLoopOptions o;
  o.engine = engine;
  model::QBasicRandom rng(static_cast<double>(seed));
  Recording r;
  control::RunClosedLoop(o, rng, [&r](const control::PassRecord& p) {
    r.inputs.push_back(control::MixerInputsOf(p));
    r.ph.push_back(p.ph);
  });
  return r;
}

std::array<double, 5> Values(const model::MixerState& m) {
  return {m.composition.weak_acid,
          m.composition.strong_acid,
          m.composition.salt,
          m.composition.base,
          m.temperature_k};
}

double MaxRelDiff(const model::PlantState& a, const model::PlantState& b, bool blender) {
  double worst = 0.0;
  const std::array<const model::MixerState*, 3> va = {&a.mixers[0], &a.mixers[1], &a.blender};
  const std::array<const model::MixerState*, 3> vb = {&b.mixers[0], &b.mixers[1], &b.blender};
  for (std::size_t i = 0; i < (blender ? 3u : 2u); ++i) {
    const auto x = Values(*va[i]), y = Values(*vb[i]);
    for (std::size_t k = 0; k < 5; ++k) {
      const double s = std::max({std::abs(x[k]), std::abs(y[k]), 1e-300});
      worst = std::max(worst, std::abs(x[k] - y[k]) / s);
    }
  }
  return worst;
}

// Two 0.1 s steps against one 0.2 s step, over random states and inputs; a fifth of the
// cases with BF2 = 0 (equal residence times), a fifth with BF2 = 1e-9 (near-equal).
void Semigroup() {
  model::Pcg64Random rng(7);
  for (bool blender : {false, true}) {
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
      model::MixerInputs in;
      in.influent.flow_lpm = 1.0 + 2.0 * rng.Uniform();
      in.influent.composition = {.weak_acid = 0.1 * rng.Uniform(),
                                 .strong_acid = 0.02 * rng.Uniform(),
                                 .salt = 0.01 * rng.Uniform(),
                                 .base = 0.0};
      in.influent.temperature_k = 280.0 + 50.0 * rng.Uniform();
      const double bf = 1.5 * rng.Uniform();
      in.base_flow_1_lpm = bf * rng.Uniform();
      in.base_flow_2_lpm = (i % 5 == 0) ? 0.0 : ((i % 5 == 1) ? 1e-9 : bf - in.base_flow_1_lpm);
      model::PlantState s0 = model::ListingInitialState();
      for (model::MixerState* m : {&s0.mixers[0], &s0.mixers[1], &s0.blender}) {
        m->composition = {.weak_acid = 0.1 * rng.Uniform(),
                          .strong_acid = 0.02 * rng.Uniform(),
                          .salt = 0.01 * rng.Uniform(),
                          .base = 0.1 * rng.Uniform()};
        m->temperature_k = 280.0 + 50.0 * rng.Uniform();
      }
      model::PlantParams p;
      p.blender = blender;
      model::PlantState one = s0, two = s0;
      model::ExactMixerStep(one, in, p);
      model::PlantParams half = p;
      half.dt_s = 0.1;
      model::ExactMixerStep(two, in, half);
      model::ExactMixerStep(two, in, half);
      worst = std::max(worst, MaxRelDiff(one, two, blender));
    }
    Emit("semigroup", blender ? "blender" : "mixers", "max_rel_diff_2x0.1s_vs_0.2s", worst);
  }
}

// Constant inputs (the step's second composition, BF = 0.9 L/min) for 60 residence times of
// the slowest vessel, from the listing's initial state, against the steady state of the
// mass balance; concentrations whose steady state is 0 compared against 1e-12 mol/L.
void SteadyStateStudy() {
  for (bool blender : {false, true}) {
    for (double split : {0.6, 1.0}) {
      model::MixerInputs in;
      in.influent.composition = {.weak_acid = 0.03, .strong_acid = 0.01, .salt = 5e-5, .base = 0.0};
      in.influent.temperature_k = 305.0;
      in.influent.flow_lpm = 2.01;
      in.base_flow_1_lpm = 0.9 * split;
      in.base_flow_2_lpm = 0.9 * (1.0 - split);
      model::PlantParams p;
      p.blender = blender;
      const double tau_s = 60.0 * (blender ? p.blender_volume_l : p.mixer_volume_l) /
                           (in.influent.flow_lpm + in.base_flow_1_lpm);
      model::PlantState s = model::ListingInitialState();
      const int passes = static_cast<int>(std::ceil(60.0 * tau_s / p.dt_s));
      for (int i = 0; i < passes; ++i) model::ExactMixerStep(s, in, p);
      const model::PlantState ss = model::SteadyState(in, p);
      double worst = 0.0;
      const std::array<const model::MixerState*, 3> va = {&s.mixers[0], &s.mixers[1], &s.blender};
      const std::array<const model::MixerState*, 3> vb = {
          &ss.mixers[0], &ss.mixers[1], &ss.blender};
      for (std::size_t i = 0; i < (blender ? 3u : 2u); ++i) {
        const auto x = Values(*va[i]), y = Values(*vb[i]);
        for (std::size_t k = 0; k < 5; ++k) {
          worst = std::max(
              worst, std::abs(x[k] - y[k]) / std::max({std::abs(x[k]), std::abs(y[k]), 1e-12}));
        }
      }
      char c[48];
      std::snprintf(c, sizeof c, "%s_split%g", blender ? "blender" : "mixers", split);
      Emit("steady_state", c, "max_rel_diff_after_60_tau", worst);
    }
  }
}

void Balance(const Recording& rec) {
  for (bool blender : {false, true}) {
    model::PlantParams p;
    p.blender = blender;
    const std::string tag = blender ? "+blender" : "";
    {
      model::ExactEngine engine(p);
      model::PlantBalance b;
      for (const model::MixerInputs& in : rec.inputs) {
        const model::PlantState before = engine.state();
        const model::PlantState integral = model::ExactIntervalIntegral(before, in, p);
        (void)engine.Step(in);
        model::AddPass(
            b, in, p, before, engine.state(), blender ? integral.blender : integral.mixers[1]);
      }
      for (std::size_t q = 0; q < model::kConservedCount; ++q) {
        const auto c = static_cast<model::Conserved>(q);
        Emit("balance",
             "exact" + tag,
             "residual_over_scale_q" + std::to_string(q),
             std::abs(b.Residual(c)) / b.Scale(c));
      }
    }
    for (int n : {1, 10, 100}) {
      // The thesis scheme's own balance: n Euler substeps (ThesisEulerStep, as the engine
      // takes them), each removing dt/n times the outlet's state at its start.
      model::PlantParams sub = p;
      sub.dt_s = p.dt_s / n;
      model::PlantState s = model::ListingInitialState();
      model::PlantBalance b;
      for (const model::MixerInputs& in : rec.inputs) {
        const model::PlantState before = s;
        std::array<double, 5> v{};
        for (int k = 0; k < n; ++k) {
          const auto o = Values(blender ? s.blender : s.mixers[1]);
          for (std::size_t q = 0; q < 5; ++q) v[q] += sub.dt_s * o[q];
          model::ThesisEulerStep(s, in, sub);
        }
        model::MixerState integral;
        integral.composition = {.weak_acid = v[0], .strong_acid = v[1], .salt = v[2], .base = v[3]};
        integral.temperature_k = v[4];
        model::AddPass(b, in, p, before, s, integral);
      }
      for (std::size_t q = 0; q < model::kConservedCount; ++q) {
        const auto c = static_cast<model::Conserved>(q);
        Emit("balance",
             "thesis_n" + std::to_string(n) + tag,
             "residual_over_scale_q" + std::to_string(q),
             std::abs(b.Residual(c)) / b.Scale(c));
      }
    }
  }
}

void Convergence(const Recording& rec) {
  const model::PlantParams p;
  const model::ReplayResult exact = model::Replay(rec.inputs, model::EngineKind::kExact, p);
  std::array<double, 4> scale{};
  for (const model::ReplayPass& r : exact.passes) {
    for (const model::MixerState& m : r.state.mixers) {
      const model::Composition& c = m.composition;
      scale = {std::max(scale[0], c.weak_acid),
               std::max(scale[1], c.strong_acid),
               std::max(scale[2], c.salt),
               std::max(scale[3], c.base)};
    }
  }
  double previous = 0.0;
  for (int n : {1, 10, 100, 1000}) {
    const model::ReplayResult euler = model::Replay(rec.inputs,
                                                    model::EngineKind::kThesis,
                                                    p,
                                                    model::ListingInitialState(),
                                                    model::EulerSubsteps(n));
    double worst = 0.0, worst_t = 0.0;
    std::vector<double> dph;
    for (std::size_t i = 0; i < exact.passes.size(); ++i) {
      for (std::size_t m = 0; m < 2; ++m) {
        const model::Composition& a = euler.passes[i].state.mixers[m].composition;
        const model::Composition& b = exact.passes[i].state.mixers[m].composition;
        worst = std::max({worst,
                          std::abs(a.weak_acid - b.weak_acid) / scale[0],
                          std::abs(a.strong_acid - b.strong_acid) / scale[1],
                          std::abs(a.salt - b.salt) / scale[2],
                          std::abs(a.base - b.base) / scale[3]});
        worst_t = std::max(worst_t,
                           std::abs(euler.passes[i].state.mixers[m].temperature_k -
                                    exact.passes[i].state.mixers[m].temperature_k));
      }
      dph.push_back(std::abs(euler.passes[i].values.ph[2] - exact.passes[i].values.ph[2]));
    }
    std::sort(dph.begin(), dph.end());
    char c[32];
    std::snprintf(c, sizeof c, "n%d_dt%g", n, p.dt_s / n);
    Emit("convergence", c, "max_invariant_error_rel", worst);
    if (previous > 0.0) Emit("convergence", c, "ratio_to_previous", previous / worst);
    previous = worst;
    Emit("convergence", c, "max_temperature_error_k", worst_t);
    Emit("convergence", c, "ph_out_median_abs_diff", dph[dph.size() / 2]);
    Emit("convergence", c, "ph_out_p99_abs_diff", dph[dph.size() * 99 / 100]);
    Emit("convergence", c, "ph_out_max_abs_diff", dph.back());
  }
}

void RoundTrip() {
  for (std::int64_t seed : {747, 137, 274, 3117}) {
    const Recording rec = Record(seed, model::EngineKind::kExact);
    const model::ReplayResult r = model::Replay(rec.inputs, model::EngineKind::kExact, {});
    double worst = 0.0;
    for (std::size_t i = 0; i < rec.ph.size(); ++i) {
      for (std::size_t k = 0; k < 3; ++k) {
        worst = std::max(worst, std::abs(rec.ph[i][k] - r.passes[i].values.ph[k]));
      }
    }
    Emit(
        "roundtrip", "seed" + std::to_string(seed), "max_abs_dph_exact_run_vs_exact_replay", worst);
  }
}

}  // namespace

int main() {
  std::printf("study,case,measure,value\n");
  Semigroup();
  SteadyStateStudy();
  const Recording rec = Record(747, model::EngineKind::kExact);
  Balance(rec);
  Convergence(rec);
  RoundTrip();
  return 0;
}
