// pmbc-mpi: `pmbc batch` over MPI ranks, for studies larger than one machine. [docs/batch.md]
//
//   mpirun -np N pmbc-mpi batch STUDY.toml --db results.sqlite
//
// Rank 0 reads the study and the results db (batch_command.hpp, as `pmbc batch` does), hands
// out the cases that the db does not hold and stores each result as it comes back (one
// transaction each, as the threaded batch does: batch_runner.hpp's OutcomeStore), so the db
// lives on rank 0's filesystem only. Ranks 1 to N-1 read the study themselves (every rank
// needs the study file and its scenario files), check that it is rank 0's (same hash, same
// pmbc version) and run cases with batch_runner.hpp's RunCase, the threaded batch's code
// path, sending back the encoded row (EncodeOutcome). With N = 1, rank 0 runs every case
// itself.
//
// The schedule is dynamic: each worker holds up to kCasesInHand cases (the one it runs and
// the next, so it does not wait for rank 0 between cases) and gets another for each result
// it sends, so uneven cases spread by themselves. The messages (tags):
//   worker -> 0   kTagReady (empty) or kTagError (why the worker cannot run), then a
//                 kTagResult (an encoded CaseOutcome) for each case it was handed;
//   0 -> worker   kTagWork (a case's position in the study's expansion, StudyCase::index,
//                 8 bytes little-endian) or kTagStop (no more work).
// Then rank 0 broadcasts the exit code, and every rank exits with it (mpirun passes it on).
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <exception>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "batch/runner.hpp"
#include "batch_command.hpp"
#include "cli_error.hpp"
#include "io/provenance.hpp"
#include "io/version.hpp"
#include "progress.hpp"

namespace pmbc::app {
namespace {

enum Tag : int { kTagReady = 1, kTagError = 2, kTagResult = 3, kTagWork = 4, kTagStop = 5 };

constexpr int kRun = -1;  // the start broadcast's code: go on and run
constexpr std::size_t kCasesInHand = 2;
// Waiting for a message (Receive): the first and the longest sleep between polls. The cases
// in hand cover a worker's wait for rank 0.
constexpr auto kPollSleepMin = std::chrono::microseconds(10);
constexpr auto kPollSleepMax = std::chrono::microseconds(1000);

// MPI_Init and MPI_Finalize.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv) { MPI_Init(argc, argv); }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
};

struct Message {
  int source = 0;
  int tag = 0;
  std::string bytes;
};

void Send(const std::string& bytes, int dest, int tag) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

Message ReceiveProbed(const MPI_Status& status) {
  int n = 0;
  MPI_Get_count(&status, MPI_BYTE, &n);
  Message m{.source = status.MPI_SOURCE,
            .tag = status.MPI_TAG,
            .bytes = std::string(static_cast<std::size_t>(n), '\0')};
  MPI_Recv(m.bytes.data(), n, MPI_BYTE, m.source, m.tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return m;
}

// A message from `source` (or any rank), if one is there.
std::optional<Message> TryReceive(int source = MPI_ANY_SOURCE) {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return std::nullopt;
  return ReceiveProbed(status);
}

// The next message from `source` (or any rank). It polls, sleeping from kPollSleepMin
// doubling up to kPollSleepMax while there is none, rather than spin in a blocking MPI call:
// the ranks of a node may share its cores (rank 0 with a worker; more ranks than cores).
Message Receive(int source = MPI_ANY_SOURCE) {
  for (auto sleep = kPollSleepMin;; sleep = std::min(2 * sleep, kPollSleepMax)) {
    if (std::optional<Message> m = TryReceive(source)) return *std::move(m);
    std::this_thread::sleep_for(sleep);
  }
}

std::string EncodePosition(std::uint64_t k) {
  std::string s(8, '\0');
  for (std::size_t b = 0; b < 8; ++b) s[b] = static_cast<char>((k >> (8 * b)) & 0xff);
  return s;
}

std::uint64_t DecodePosition(const std::string& s) {
  if (s.size() != 8)
    throw std::runtime_error("a work message of " + std::to_string(s.size()) + " bytes, not 8");
  std::uint64_t k = 0;
  for (std::size_t b = 0; b < 8; ++b)
    k |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[b])) << (8 * b);
  return k;
}

// Broadcasts a string from rank 0 (its length, then its bytes).
void BroadcastString(std::string& s) {
  std::uint64_t n = s.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  s.resize(n);
  MPI_Bcast(s.data(), static_cast<int>(n), MPI_BYTE, 0, MPI_COMM_WORLD);
}

int BroadcastCode(int code) {
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return code;
}

std::string ProcessorName() {
  char name[MPI_MAX_PROCESSOR_NAME] = {};
  int n = 0;
  MPI_Get_processor_name(name, &n);
  return std::string(name, static_cast<std::size_t>(n));
}

[[noreturn]] void Abort(int rank, const std::string& what) {
  std::cerr << "pmbc-mpi: failed on rank " << rank << ": " << what << std::endl;
  MPI_Abort(MPI_COMM_WORLD, kExitFailed);
  std::terminate();  // MPI_Abort does not return
}

// Hands out the plan's cases to ranks 1 to size-1 and stores their results. A worker that
// cannot run (its study differs) adds its reason to `errors`; then no more cases are handed
// out, the cases in hand are stored and every worker is stopped.
void Coordinate(const BatchPlan& plan,
                int size,
                batch::OutcomeStore& store,
                std::vector<std::string>& errors) {
  const std::vector<const batch::StudyCase*>& todo = plan.todo;
  std::vector<std::deque<const batch::StudyCase*>> in_hand(static_cast<std::size_t>(size));
  std::size_t next = 0;
  int running = size - 1;  // workers not yet stopped
  auto hand_out = [&](int w) {
    std::deque<const batch::StudyCase*>& hand = in_hand[static_cast<std::size_t>(w)];
    while (errors.empty() && hand.size() < kCasesInHand && next < todo.size()) {
      Send(EncodePosition(static_cast<std::uint64_t>(todo[next]->index)), w, kTagWork);
      hand.push_back(todo[next++]);
    }
    if (hand.empty()) {
      Send(std::string(), w, kTagStop);
      --running;
    }
  };
  while (running > 0) {
    const Message m = Receive();
    std::deque<const batch::StudyCase*>& hand = in_hand[static_cast<std::size_t>(m.source)];
    switch (m.tag) {
      case kTagReady:
        break;
      case kTagError:
        errors.push_back(m.bytes);
        break;
      case kTagResult: {
        const batch::CaseOutcome o = batch::DecodeOutcome(m.bytes);
        // A worker runs its cases in the order it was handed them.
        if (hand.empty() || o.row.case_id != hand.front()->id) {
          throw std::runtime_error("rank " + std::to_string(m.source) +
                                   " sent the result of case " + o.row.case_id +
                                   ", which it was not running");
        }
        hand.pop_front();
        store.Store(o);
        break;
      }
      default:
        throw std::runtime_error("rank " + std::to_string(m.source) + " sent a message with tag " +
                                 std::to_string(m.tag));
    }
    hand_out(m.source);
  }
}

// What every rank must share: the study's hash, pmbc's version and the code revision.
std::string Identity(const std::string& study_hash) {
  return study_hash + " (pmbc " PMBC_VERSION ", revision " + std::string(pmbc::io::Revision()) +
         ")";
}

int RunRank0(const BatchConfig& cfg, int size) {
  std::optional<BatchPlan> plan;
  int code = RunReportingErrors("pmbc-mpi", [&] {
    plan = ReadBatch(cfg);
    if (cfg.list) {
      std::cout << CaseListCsv(plan->study) << std::flush;
      return static_cast<int>(kExitOk);
    }
    OpenBatchDb(*plan);
    return kRun;
  });
  BroadcastCode(code);
  if (code != kRun) return code;
  std::string identity = Identity(plan->study.hash);
  BroadcastString(identity);

  const int workers = size - 1;
  const std::string runners =
      workers == 0 ? "1 MPI rank (rank 0 runs the cases)"
                   : std::to_string(size) + " MPI ranks (" + std::to_string(workers) +
                         (workers == 1 ? " runs" : " run") + " cases, rank 0 stores)";
  std::cout << BatchStartLine(*plan, runners) << std::flush;
  std::vector<std::string> errors;
  Progress progress(static_cast<int>(plan->todo.size()), plan->progress_mode);
  batch::OutcomeStore store(
      *plan->db, [&progress](int stored, int failed) { progress.Update(stored, failed); });
  const auto start = std::chrono::steady_clock::now();
  try {
    if (workers == 0) {
      for (const batch::StudyCase* c : plan->todo)
        store.Store(batch::RunCase(plan->study, *c, 0, 1));
    } else {
      Coordinate(*plan, size, store, errors);
    }
  } catch (const std::exception& e) {
    Abort(0, e.what());  // the workers are mid-run: end them all
  }
  progress.Finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  code = RunReportingErrors("pmbc-mpi", [&] {
    if (errors.empty()) return ReportBatch(*plan, wall);
    for (const std::string& e : errors) std::cerr << "pmbc-mpi: error: " << e << "\n";
    std::cout << "pmbc batch: stopped after " << store.stored() << " of " << plan->todo.size()
              << " cases; rerun to resume once every rank reads the same study\n";
    return static_cast<int>(kExitUsage);
  });
  std::cout << std::flush;
  return BroadcastCode(code);
}

int RunWorker(const BatchConfig& cfg, int rank, int size) {
  // Read the study while rank 0 reads it and the db.
  std::optional<batch::Study> st;
  std::string error;
  try {
    st = batch::LoadStudyFile(cfg.study_input.path);
  } catch (const std::exception& e) {
    error = e.what();
  }
  const int code = BroadcastCode(kRun);
  if (code != kRun) return code;
  std::string identity;
  BroadcastString(identity);
  if (error.empty() && Identity(st->hash) != identity) {
    error = "it read study '" + st->name + "' (hash " + Identity(st->hash) + "), rank 0 has " +
            identity +
            ": the study file or its scenario files differ between nodes, or the pmbc-mpi builds "
            "do";
  }
  if (error.empty()) {
    Send(std::string(), 0, kTagReady);
  } else {
    Send("rank " + std::to_string(rank) + " on " + ProcessorName() + ": " + error +
             " (every rank reads the study and its scenario files: put them where every node sees "
             "the same)",
         0,
         kTagError);
  }
  // Results go out without waiting for rank 0 to take them (it may be storing another), so
  // the worker goes straight on to the next case in hand; a send's bytes live until it is done.
  std::deque<std::string> sending;
  std::deque<MPI_Request> requests;
  auto forget_sent = [&](bool wait) {
    while (!requests.empty()) {
      int done = 1;
      if (wait)
        MPI_Wait(&requests.front(), MPI_STATUS_IGNORE);
      else
        MPI_Test(&requests.front(), &done, MPI_STATUS_IGNORE);
      if (!done) break;
      requests.pop_front();
      sending.pop_front();
    }
  };
  try {
    for (;;) {
      const Message m = Receive(0);
      if (m.tag == kTagStop) break;
      if (m.tag != kTagWork || !st) {
        throw std::runtime_error("rank 0 sent a message with tag " + std::to_string(m.tag));
      }
      const std::uint64_t k = DecodePosition(m.bytes);
      if (k >= st->cases.size())
        throw std::runtime_error("rank 0 sent case " + std::to_string(k) + " of " +
                                 std::to_string(st->cases.size()));
      sending.push_back(batch::EncodeOutcome(batch::RunCase(*st, st->cases[k], rank, size - 1)));
      requests.push_back(MPI_REQUEST_NULL);
      MPI_Isend(sending.back().data(),
                static_cast<int>(sending.back().size()),
                MPI_BYTE,
                0,
                kTagResult,
                MPI_COMM_WORLD,
                &requests.back());
      forget_sent(false);
    }
    forget_sent(true);  // rank 0 stops a worker once it has every result: these are done
  } catch (const std::exception& e) {
    Abort(rank, e.what());
  }
  return BroadcastCode(kExitOk);
}

}  // namespace
}  // namespace pmbc::app

int main(int argc, char** argv) {
  using namespace pmbc::app;
  MpiSession mpi(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);

  CLI::App app{"pmbc-mpi " PMBC_VERSION
               ": pmbc batch over MPI ranks (mpirun -np N pmbc-mpi batch STUDY.toml --db FILE).\n"
               "Exit codes: 0 ok, 1 some cases failed, 2 usage or input error, 3 --compare found a "
               "moved number."};
  app.require_subcommand(1);
  app.set_version_flag("--version", pmbc::io::VersionText("pmbc-mpi"));
  BatchConfig cfg;
  auto* sub = app.add_subcommand("batch",
                                 "Run every case of a study over the MPI ranks: rank 0 reads the "
                                 "study and the results db, hands out\n"
                                 "the cases the db does not hold and stores each result; ranks 1 "
                                 "to N-1 run cases. The same flags and\n"
                                 "results as pmbc batch (docs/batch.md), without --jobs.");
  AddBatchFlags(*sub, cfg, /*threads=*/false);
  try {
    app.parse(argc, argv);
    FinishBatchFlags(*sub, cfg);
  } catch (const CLI::ParseError& e) {
    // Every rank parses the same command line; only rank 0 speaks.
    std::ostream quiet(nullptr);
    const int code = rank == 0 ? app.exit(e) : app.exit(e, quiet, quiet);
    return code == 0 ? kExitOk : kExitUsage;
  }
  return rank == 0 ? RunRank0(cfg, size) : RunWorker(cfg, rank, size);
}
