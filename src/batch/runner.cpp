#include "batch/runner.hpp"

#include <time.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <concepts>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "control/closed_loop.hpp"
#include "io/interrupt.hpp"
#include "io/provenance.hpp"
#include "io/version.hpp"
#include "model/random.hpp"
#include "scenario/measures.hpp"
#include "scenario/run_summary.hpp"
#include "scenario/scenario.hpp"

namespace pmbc::batch {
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

// The wire format of a CaseOutcome: a version byte, then every field in WireFields' order.
// Integers are 8 bytes little-endian (two's complement), doubles their IEEE 754 bits as such
// an integer, strings a length and their bytes, optionals a presence byte and the value.
constexpr unsigned char kWireVersion = 2;  // 2: the revision field

class Writer {
 public:
  void U64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k) out_ += static_cast<char>((v >> (8 * k)) & 0xff);
  }
  template <std::integral T>
  void Int(T v) {
    U64(static_cast<std::uint64_t>(static_cast<std::int64_t>(v)));
  }
  void Real(double v) { U64(std::bit_cast<std::uint64_t>(v)); }
  void Byte(unsigned char b) { out_ += static_cast<char>(b); }
  void Flag(bool b) { Byte(b ? 1 : 0); }
  void Text(const std::string& s) {
    U64(s.size());
    out_ += s;
  }
  void Measures(const std::vector<std::optional<double>>& measures) {
    U64(measures.size());
    for (const std::optional<double>& m : measures) {
      Flag(m.has_value());
      if (m) Real(*m);
    }
  }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  explicit Reader(std::string_view in) : in_(in) {}
  std::uint64_t U64() {
    Need(8);
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in_[at_ + k])) << (8 * k);
    at_ += 8;
    return v;
  }
  template <std::integral T>
  void Int(T& v) {
    v = static_cast<T>(static_cast<std::int64_t>(U64()));
  }
  void Real(double& v) { v = std::bit_cast<double>(U64()); }
  unsigned char Byte() {
    Need(1);
    return static_cast<unsigned char>(in_[at_++]);
  }
  void Flag(bool& b) { b = Byte() != 0; }
  void Text(std::string& s) {
    const std::uint64_t n = U64();
    Need(n);
    s.assign(in_.substr(at_, n));
    at_ += n;
  }
  void Measures(std::vector<std::optional<double>>& measures) {
    const std::uint64_t n = U64();
    if (n > in_.size()) Fail("claims " + std::to_string(n) + " measures");
    measures.clear();
    for (std::uint64_t k = 0; k < n; ++k) {
      bool present = false;
      Flag(present);
      double v = 0.0;
      if (present) Real(v);
      measures.push_back(present ? std::optional<double>(v) : std::nullopt);
    }
  }
  void End() const {
    if (at_ != in_.size()) Fail("has " + std::to_string(in_.size() - at_) + " bytes after its end");
  }

 private:
  void Need(std::uint64_t n) const {
    if (n > in_.size() - at_) Fail("is cut short at byte " + std::to_string(at_));
  }
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error("a case outcome of " + std::to_string(in_.size()) + " bytes " + what);
  }
  std::string_view in_;
  std::size_t at_ = 0;
};

// Every field of a CaseOutcome in wire order, written by a Writer or read by a Reader: one
// list, so encoding and decoding cannot disagree. `Outcome` is CaseOutcome or const
// CaseOutcome.
template <typename Io, typename Outcome>
void WireFields(Io& io, Outcome& o) {
  auto& r = o.row;
  io.Text(r.case_id);
  io.Int(r.case_index);
  io.Text(r.case_label);
  io.Text(r.coordinates);
  io.Int(r.seed_index);
  io.Int(r.seed);
  io.Text(r.rng);
  io.Flag(r.ok);
  io.Text(r.error);
  io.Text(r.pmbc_version);
  io.Measures(r.measures);
  io.Text(r.settings);
  io.Text(r.summary);
  io.Text(r.revision);
  auto& t = o.timing;
  io.Text(t.case_id);
  io.Real(t.wall_s);
  io.Real(t.cpu_s);
  io.Real(t.plant_s);
  io.Int(t.worker);
  io.Int(t.jobs);
}

}  // namespace

CaseOutcome RunCase(const Study& st, const StudyCase& c, int worker, int jobs) {
  CaseOutcome o;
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
  r.revision = std::string(io::Revision());
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = ThreadCpuSeconds();
  try {
    scenario::Scenario sc = st.CaseScenario(c);
    sc.options.time_plant = false;  // the rows hold no engine time: no clock reads a pass
    r.settings = scenario::ScenarioSettings(sc).dump();
    std::unique_ptr<model::RandomStream> rng = model::MakeRandomStream(sc.rng, sc.seed);
    const control::ClosedLoopSummary s = control::RunClosedLoop(sc.options, *rng);
    const nlohmann::ordered_json j = scenario::SummaryJson(p.base, sc, s);
    r.summary = j.dump();
    for (const scenario::Measure& m : scenario::Measures()) {
      r.measures.push_back(scenario::MeasureValue(j, m));
    }
    o.timing.plant_s = s.passes * sc.options.plant.dt_s;  // simulated plant time
    for (const char* key : {"iae", "iae_0_1700", "iae_true"}) {
      if (!scenario::MeasureValue(j, *scenario::FindMeasure(key))) {
        r.ok = false;
        r.error = std::string("the run's ") + key + " is not a finite number";
        break;
      }
    }
  } catch (const std::exception& e) {
    r.ok = false;
    r.error = e.what();
    r.measures.assign(scenario::Measures().size(), std::nullopt);
    r.summary.clear();
  }
  o.timing.case_id = c.id;
  o.timing.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  o.timing.cpu_s = ThreadCpuSeconds() - cpu0;
  o.timing.worker = worker;
  o.timing.jobs = jobs;
  return o;
}

std::string EncodeOutcome(const CaseOutcome& o) {
  Writer w;
  w.Byte(kWireVersion);
  WireFields(w, o);
  return w.Take();
}

CaseOutcome DecodeOutcome(std::string_view bytes) {
  Reader in(bytes);
  if (const unsigned char v = in.Byte(); v != kWireVersion) {
    throw std::runtime_error("a case outcome of wire version " + std::to_string(v) + ", not " +
                             std::to_string(kWireVersion) +
                             ": every rank must run the same pmbc-mpi");
  }
  CaseOutcome o;
  WireFields(in, o);
  in.End();
  return o;
}

void OutcomeStore::Store(const CaseOutcome& o) {
  db_.Insert(o.row, o.timing);  // one transaction per result
  ++stored_;
  if (!o.row.ok) ++failed_;
  if (progress_) progress_(stored_, failed_);
}

// Runs `todo` on `jobs` threads; the calling thread stores each result as it comes.
int RunStudyCases(const Study& st,
                  const std::vector<const StudyCase*>& todo,
                  int jobs,
                  ResultsDb& db,
                  const ProgressCallback& progress) {
  OutcomeStore store(db, progress);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::condition_variable ready;
  std::deque<CaseOutcome> done;
  auto work = [&](int worker) {
    for (;;) {
      // A signal (io/interrupt.hpp) stops the workers at their next case.
      if (stop.load() || io::PendingSignal() != 0) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      CaseOutcome o = RunCase(st, *todo[k], worker, jobs);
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
  auto store_done = [&] {
    std::unique_lock<std::mutex> lock(mu);
    while (!done.empty()) {
      const CaseOutcome o = std::move(done.front());
      done.pop_front();
      lock.unlock();
      store.Store(o);
      lock.lock();
    }
  };
  try {
    while (static_cast<std::size_t>(store.stored()) < todo.size()) {
      std::unique_lock<std::mutex> lock(mu);
      ready.wait_for(lock, std::chrono::milliseconds(100), [&] { return !done.empty(); });
      if (done.empty()) {
        if (io::PendingSignal() != 0) break;
        continue;
      }
      const CaseOutcome o = std::move(done.front());
      done.pop_front();
      lock.unlock();
      store.Store(o);
    }
    if (io::PendingSignal() != 0) {
      // Interrupted: the cases in flight finish and are stored (each in its own
      // transaction), so that a rerun resumes after them.
      stop = true;
      for (std::thread& t : threads) t.join();
      threads.clear();
      store_done();
      io::ThrowIfInterrupted();
    }
  } catch (...) {
    stop = true;
    for (std::thread& t : threads) t.join();
    throw;
  }
  for (std::thread& t : threads) t.join();
  return store.failed();
}

}  // namespace pmbc::batch
