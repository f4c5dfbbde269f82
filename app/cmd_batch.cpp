// `pmbc batch`: run every case of a study (studies/*.toml) in parallel threads, store one
// row per case in an SQLite results db, resume after an interruption, and optionally
// compare the results with a golden file. [docs/batch.md] The MPI runner of the same
// batch is `pmbc-mpi` (batch_mpi.cpp); what the two share is in batch_command.hpp and
// batch_runner.hpp.
#include <chrono>
#include <iostream>
#include <memory>
#include <string>

#include "batch/runner.hpp"
#include "batch_command.hpp"
#include "cli_error.hpp"
#include "commands.hpp"
#include "io/interrupt.hpp"
#include "progress.hpp"

namespace pmbc::app {
namespace {

constexpr int kMaxJobs = 256;

int RunBatch(const BatchConfig& cfg) {
  io::InstallInterruptHandlers();  // checked before every case
  if (cfg.jobs < 1 || cfg.jobs > kMaxJobs) {
    throw io::InputError("--jobs " + std::to_string(cfg.jobs) + ": choose 1 to " +
                         std::to_string(kMaxJobs));
  }
  BatchPlan plan = ReadBatch(cfg);
  if (cfg.list) {
    std::cout << CaseListCsv(plan.study);
    return kExitOk;
  }
  OpenBatchDb(plan);
  std::cout << BatchStartLine(plan, std::to_string(cfg.jobs) + (cfg.jobs == 1 ? " job" : " jobs"))
            << std::flush;
  Progress progress(static_cast<int>(plan.todo.size()), plan.progress_mode);
  const auto start = std::chrono::steady_clock::now();
  // The failures are counted from the db by ReportBatch.
  try {
    (void)batch::RunStudyCases(
        plan.study, plan.todo, cfg.jobs, *plan.db, [&progress](int stored, int failed) {
          progress.Update(stored, failed);
        });
  } catch (const io::Interrupted&) {
    progress.Finish();
    std::cerr << "pmbc batch: stopped; the cases completed so far are in " << plan.db_name
              << (cfg.db.empty() ? " and are lost" : "; rerun the same command to resume") << "\n";
    throw;
  }
  progress.Finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return ReportBatch(plan, wall);
}

}  // namespace

void AddBatchCommand(CLI::App& app, CommandAction& action) {
  auto cfg = std::make_shared<BatchConfig>();
  auto* sub = app.add_subcommand("batch",
                                 "Run every case of a study (seeds x settings, studies/*.toml) in "
                                 "parallel threads and store one\n"
                                 "row per case in an SQLite results db; rerun to resume. Exit 0 "
                                 "ok, 1 some cases failed, 2 input\n"
                                 "error, 3 --compare found a moved number. docs/batch.md");
  AddBatchFlags(*sub, *cfg, /*threads=*/true);
  sub->callback([cfg, sub, &action] {
    FinishBatchFlags(*sub, *cfg);
    action = [cfg] { return RunBatch(*cfg); };
  });
}

}  // namespace pmbc::app
