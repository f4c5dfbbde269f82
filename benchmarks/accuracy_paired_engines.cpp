// Does the integrator change the controller? Paired closed loops (issue 9): the same scenario,
// seed and random draws through the thesis, exact and ida engines, and the paired differences
// of the closed loop's measures, with their mean and 95 % Student interval over the seeds.
//   cmake --build build -j2 --target accuracy_paired_engines
//   build/benchmarks/accuracy_paired_engines --out-dir benchmarks/results [--seeds 30] [--jobs 2]
//
//   paired_runs.csv   one row per (scenario, seed, engine): the measures
//   paired_diff.csv   one row per (scenario, comparison, measure): n, mean, sd, 95 % interval
// Both are deterministic: each run has its own scenario and random stream, so neither the
// thread count nor the order of the runs changes a byte.
//
// Every run is `pmbc run --scenario S --rng pcg64 --seed K --engine E` (PCG64 seeded with K,
// stream 0; seeds 1..N), 1800 s, the base-case controller. The random draws do not depend on
// the engine: 11 per pass in the listing's order, none inside an engine.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "batch/stats.hpp"
#include "control/closed_loop.hpp"
#include "io/atomic_file.hpp"
#include "model/random.hpp"
#include "scenario/scenario.hpp"

namespace {

using namespace pmbc;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct MeasureDef {
  const char* name;
  double (*get)(const control::ClosedLoopSummary&);
};

const std::vector<MeasureDef>& Measures() {
  static const std::vector<MeasureDef> m = {
      {"iae", [](const control::ClosedLoopSummary& s) { return s.iae; }},
      {"iae_true", [](const control::ClosedLoopSummary& s) { return s.iae_true; }},
      {"base_used_l", [](const control::ClosedLoopSummary& s) { return s.base_used_l; }},
      {"time_outside_half_s",
       [](const control::ClosedLoopSummary& s) { return s.time_outside_half_s; }},
      {"time_outside_one_s",
       [](const control::ClosedLoopSummary& s) { return s.time_outside_one_s; }},
      {"parameterization_episodes",
       [](const control::ClosedLoopSummary& s) {
         return static_cast<double>(s.parameterization_episodes);
       }},
  };
  return m;
}

const std::vector<model::EngineKind> kEngines = {
    model::EngineKind::kThesis, model::EngineKind::kExact, model::EngineKind::kIda};
const std::vector<std::string> kScenarios = {"step", "ramp", "regulatory"};

struct Run {
  std::string scenario{};
  long long seed = 0;
  model::EngineKind engine = model::EngineKind::kThesis;
  bool ok = false;
  std::string error{};
  std::vector<double> values{};
};

void Execute(Run& r) {
  try {
    scenario::Scenario sc = scenario::BuiltinScenario(r.scenario);
    sc.rng = model::RandomKind::kPcg64;
    sc.seed = r.seed;
    sc.options.engine = r.engine;
    scenario::FinishScenario(sc);
    const std::unique_ptr<model::RandomStream> rng = model::MakeRandomStream(sc.rng, sc.seed);
    const control::ClosedLoopSummary s = control::RunClosedLoop(sc.options, *rng);
    for (const MeasureDef& m : Measures()) r.values.push_back(m.get(s));
    r.ok = true;
  } catch (const std::exception& e) {
    r.ok = false;
    r.error = e.what();
    r.values.assign(Measures().size(), kNaN);
  }
}

std::string G(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.8g", v);
  return b;
}

// Whole or not at all (io/atomic_file.hpp).
void Write(const std::filesystem::path& path, const std::string& text) {
  io::WriteFileAtomically(path.string(), [&text](std::ostream& out) { out << text; });
}

int Usage(const std::string& msg) {
  std::fprintf(stderr,
               "accuracy_paired_engines: %s\n"
               "usage: accuracy_paired_engines --out-dir DIR [--seeds N (20..10000, default 30)] "
               "[--jobs J (1..64, default 1)]\n",
               msg.c_str());
  return 2;
}

bool ParseInt(const char* text, long lo, long hi, long& out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path dir;
  long seeds = 30, jobs = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out-dir" && i + 1 < argc) {
      dir = argv[++i];
    } else if (a == "--seeds" && i + 1 < argc) {
      if (!ParseInt(argv[++i], 20, 10000, seeds)) {
        return Usage(std::string("--seeds '") + argv[i] + "' must be an integer in 20..10000");
      }
    } else if (a == "--jobs" && i + 1 < argc) {
      if (!ParseInt(argv[++i], 1, 64, jobs)) {
        return Usage(std::string("--jobs '") + argv[i] + "' must be an integer in 1..64");
      }
    } else {
      return Usage("unknown or incomplete argument '" + a + "'");
    }
  }
  if (dir.empty()) return Usage("--out-dir is required");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    return Usage("output directory '" + dir.string() + "' does not exist or is not a directory");
  }

  std::vector<Run> runs;
  for (const std::string& sc : kScenarios) {
    for (long k = 1; k <= seeds; ++k) {
      for (model::EngineKind e : kEngines) runs.push_back({.scenario = sc, .seed = k, .engine = e});
    }
  }
  // Workers take runs by index (i = w, w + J, ...): each run is independent, so the results
  // do not depend on J.
  std::vector<std::thread> workers;
  for (long w = 0; w < jobs; ++w) {
    workers.emplace_back([&runs, w, jobs] {
      for (std::size_t i = static_cast<std::size_t>(w); i < runs.size();
           i += static_cast<std::size_t>(jobs)) {
        Execute(runs[i]);
      }
    });
  }
  for (std::thread& t : workers) t.join();

  std::ostringstream rs;
  rs << "scenario,seed,engine,ok";
  for (const MeasureDef& m : Measures()) rs << ',' << m.name;
  rs << ",error\n";
  for (const Run& r : runs) {
    rs << r.scenario << ',' << r.seed << ',' << model::ToString(r.engine) << ',' << (r.ok ? 1 : 0);
    for (double v : r.values) rs << ',' << G(v);
    std::string err = r.error;
    for (char& ch : err) {
      if (ch == ',' || ch == '\n' || ch == '"') ch = ' ';
    }
    rs << ',' << err << '\n';
    if (!r.ok)
      std::fprintf(stderr,
                   "%s seed %lld %s failed: %s\n",
                   r.scenario.c_str(),
                   r.seed,
                   model::ToString(r.engine).c_str(),
                   r.error.c_str());
  }

  // Paired differences a - b over the seeds where both ran.
  struct Pair {
    model::EngineKind a, b;
  };
  const std::vector<Pair> pairs = {{model::EngineKind::kThesis, model::EngineKind::kExact},
                                   {model::EngineKind::kThesis, model::EngineKind::kIda},
                                   {model::EngineKind::kIda, model::EngineKind::kExact}};
  const auto at = [&](std::size_t s, long k, model::EngineKind e) -> const Run& {
    const std::size_t ei = e == model::EngineKind::kThesis  ? 0
                           : e == model::EngineKind::kExact ? 1
                                                            : 2;
    return runs[(s * static_cast<std::size_t>(seeds) + static_cast<std::size_t>(k - 1)) * 3 + ei];
  };
  std::ostringstream ds;
  ds << "scenario,comparison,measure,n,failed_pairs,mean_a,mean_b,mean_diff,sd_diff,ci95_low,ci95_"
        "high,"
        "max_abs_diff\n";
  for (std::size_t s = 0; s < kScenarios.size(); ++s) {
    for (const Pair& p : pairs) {
      for (std::size_t m = 0; m < Measures().size(); ++m) {
        std::vector<double> d, va, vb;
        int failed = 0;
        double max_abs = 0.0;
        for (long k = 1; k <= seeds; ++k) {
          const Run& ra = at(s, k, p.a);
          const Run& rb = at(s, k, p.b);
          if (!ra.ok || !rb.ok) {
            ++failed;
            continue;
          }
          d.push_back(ra.values[m] - rb.values[m]);
          va.push_back(ra.values[m]);
          vb.push_back(rb.values[m]);
          max_abs = std::max(max_abs, std::abs(d.back()));
        }
        const batch::SampleStats st = batch::Describe(d);
        ds << kScenarios[s] << ',' << model::ToString(p.a) << '-' << model::ToString(p.b) << ','
           << Measures()[m].name << ',' << st.n << ',' << failed << ','
           << G(batch::Describe(va).mean) << ',' << G(batch::Describe(vb).mean) << ',' << G(st.mean)
           << ',' << G(st.sd) << ',' << G(st.low()) << ',' << G(st.high()) << ',' << G(max_abs)
           << '\n';
      }
    }
  }
  Write(dir / "paired_runs.csv", rs.str());
  Write(dir / "paired_diff.csv", ds.str());
  return 0;
}
