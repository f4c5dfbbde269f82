#include "batch_runner.hpp"

#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "control/closed_loop.hpp"
#include "measures.hpp"
#include "model/random.hpp"
#include "run_config.hpp"

namespace pmbc::app {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0.0;
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string CoordinatesJson(const StudyPoint& p) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [name, label] : p.coordinates) j[name] = label;
  return j.dump();
}

struct Outcome {
  ResultRow row;
  TimingRow timing;
};

// Runs one case on its own: its own scenario and random stream, so the result does not
// depend on which thread runs it or when.
Outcome RunCase(const Study& st, const StudyCase& c, int worker, int jobs) {
  Outcome o;
  ResultRow& r = o.row;
  const StudyPoint& p = st.points[static_cast<std::size_t>(c.point)];
  r.case_id = c.id;
  r.case_index = c.index;
  r.case_label = p.case_label;
  r.coordinates = CoordinatesJson(p);
  r.seed_index = c.seed_index;
  r.seed = st.seeds[static_cast<std::size_t>(c.seed_index)];
  r.rng = model::ToString(st.rng);
  r.pmbc_version = PMBC_VERSION;
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = ThreadCpuSeconds();
  try {
    RunSetup setup{st.CaseScenario(c)};
    r.settings = ScenarioSettings(setup.scenario).dump();
    std::unique_ptr<model::RandomStream> rng = model::MakeRandomStream(setup.scenario.rng, setup.scenario.seed);
    const control::ClosedLoopSummary s = control::RunClosedLoop(setup.options(), *rng);
    RunConfig cfg;
    cfg.scenario = p.base;
    const nlohmann::ordered_json j = SummaryJson(cfg, setup, s);
    r.summary = j.dump();
    for (const Measure& m : Measures()) r.measures.push_back(MeasureValue(j, m));
    o.timing.plant_s = s.passes * setup.options().plant.dt_s;  // simulated plant time
    for (const char* key : {"iae", "iae_0_1700", "iae_true"}) {
      if (!MeasureValue(j, *FindMeasure(key))) {
        r.ok = false;
        r.error = std::string("the run's ") + key + " is not a finite number";
        break;
      }
    }
  } catch (const std::exception& e) {
    r.ok = false;
    r.error = e.what();
    r.measures.assign(Measures().size(), std::nullopt);
    r.summary.clear();
  }
  o.timing.case_id = c.id;
  o.timing.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  o.timing.cpu_s = ThreadCpuSeconds() - cpu0;
  o.timing.worker = worker;
  o.timing.jobs = jobs;
  return o;
}

}  // namespace

// Runs `todo` on `jobs` threads; the calling thread stores each result as it comes.
int RunStudyCases(const Study& st, const std::vector<const StudyCase*>& todo, int jobs, ResultsDb& db,
                  Progress& progress) {
  int failed = 0;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::condition_variable ready;
  std::deque<Outcome> done;
  auto work = [&](int worker) {
    for (;;) {
      if (stop.load()) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      Outcome o = RunCase(st, *todo[k], worker, jobs);
      {
        std::lock_guard<std::mutex> lock(mu);
        done.push_back(std::move(o));
      }
      ready.notify_one();
    }
  };
  std::vector<std::thread> threads;
  const int n = std::min<int>(jobs, static_cast<int>(todo.size()));
  for (int w = 0; w < n; ++w) threads.emplace_back(work, w);
  try {
    for (std::size_t stored = 0; stored < todo.size();) {
      std::unique_lock<std::mutex> lock(mu);
      ready.wait(lock, [&] { return !done.empty(); });
      Outcome o = std::move(done.front());
      done.pop_front();
      lock.unlock();
      db.Insert(o.row, o.timing);  // one transaction per result
      ++stored;
      if (!o.row.ok) ++failed;
      progress.Update(static_cast<int>(stored), failed);
    }
  } catch (...) {
    stop = true;
    for (std::thread& t : threads) t.join();
    throw;
  }
  for (std::thread& t : threads) t.join();
  return failed;
}

}  // namespace pmbc::app
