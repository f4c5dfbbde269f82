// `pmbc batch`: run every case of a study (studies/*.toml) in parallel threads, store one
// row per case in an SQLite results db, resume after an interruption, and optionally
// compare the results with a golden file. [docs/batch.md]
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "atomic_file.hpp"
#include "batch_runner.hpp"
#include "cli_error.hpp"
#include "commands.hpp"
#include "control/closed_loop.hpp"
#include "golden.hpp"
#include "measures.hpp"
#include "model/random.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "results_db.hpp"
#include "run_config.hpp"
#include "study.hpp"

namespace pmbc::app {
namespace {

constexpr int kMaxJobs = 256;
constexpr std::size_t kFailuresListed = 10;

struct BatchConfig {
  std::string study;
  std::string db;
  int jobs = 1;
  std::string progress = "auto";
  bool retry_failed = false;
  bool list = false;
  std::string compare;
  std::string tolerance = "default=rel:1e-9";
  bool tolerance_given = false;
};

int RunBatch(const BatchConfig& cfg) {
  if (cfg.jobs < 1 || cfg.jobs > kMaxJobs) {
    throw InputError("--jobs " + std::to_string(cfg.jobs) + ": choose 1 to " + std::to_string(kMaxJobs));
  }
  const ProgressMode progress_mode = ParseProgressMode(cfg.progress);
  if (cfg.tolerance_given && cfg.compare.empty()) {
    throw InputError("--tolerance applies only with --compare GOLDEN.csv");
  }
  const Tolerances tolerances = ParseTolerances(cfg.tolerance);
  const Study st = LoadStudyFile(cfg.study);
  std::optional<CsvTable> golden;
  if (!cfg.compare.empty()) golden = ReadCsvFile(cfg.compare);  // read before the work, to fail early

  if (cfg.list) {
    std::ostringstream os;
    std::vector<std::string> header = {"case_id", "case_index"};
    for (const std::string& c : st.CoordinateNames()) header.push_back(c);
    for (const char* c : {"seed_index", "seed", "rng"}) header.push_back(c);
    WriteCsvRow(os, header);
    for (const StudyCase& c : st.cases) {
      std::vector<std::string> cells = {c.id, std::to_string(c.index)};
      for (const auto& [name, label] : st.points[static_cast<std::size_t>(c.point)].coordinates) cells.push_back(label);
      cells.push_back(std::to_string(c.seed_index));
      cells.push_back(std::to_string(st.seeds[static_cast<std::size_t>(c.seed_index)]));
      cells.push_back(model::ToString(st.rng));
      WriteCsvRow(os, cells);
    }
    std::cout << os.str();
    return kExitOk;
  }

  const std::string db_path = cfg.db.empty() ? ":memory:" : cfg.db;
  const std::string db_name = cfg.db.empty() ? "memory (no --db)" : cfg.db;
  ResultsDb db(db_path);
  StudyRecord record{.name = st.name,
                     .hash = st.hash,
                     .pmbc_version = PMBC_VERSION,
                     .case_count = static_cast<std::int64_t>(st.cases.size()),
                     .design = st.Design().dump(),
                     .study_file = cfg.study,
                     .study_text = st.text};
  if (const auto stored = db.ReadStudy()) {
    if (stored->hash != st.hash) {
      throw InputError(cfg.db + " holds the results of study '" + stored->name + "' (" +
                       std::to_string(stored->case_count) + " cases, hash " + stored->hash + ", from " +
                       stored->study_file + "), not of this study '" + st.name + "' (" +
                       std::to_string(st.cases.size()) + " cases, hash " + st.hash +
                       "): its cases or settings differ; give a new --db to start afresh");
    }
    if (stored->pmbc_version != PMBC_VERSION) {
      throw InputError(cfg.db + " was made by pmbc " + stored->pmbc_version + ", this is pmbc " PMBC_VERSION
                       "; results of two versions are not mixed: give a new --db");
    }
  } else {
    db.WriteStudy(record);
  }
  int retried = 0;
  if (cfg.retry_failed) retried = db.DeleteFailed();
  const std::set<std::string> have = db.CaseIds();
  std::vector<const StudyCase*> todo;
  for (const StudyCase& c : st.cases) {
    if (!have.count(c.id)) todo.push_back(&c);
  }
  std::string seeds;
  for (std::size_t k = 0; k < st.seeds.size() && k < 6; ++k) seeds += (k ? ", " : "") + std::to_string(st.seeds[k]);
  if (st.seeds.size() > 6) seeds += ", ... (" + std::to_string(st.seeds.size()) + " seeds)";
  std::cout << "pmbc batch: study " << st.name << ": " << st.cases.size() << " cases (" << st.points.size()
            << " settings x seeds " << seeds << ", " << model::ToString(st.rng) << "); "
            << (st.cases.size() - todo.size()) << " already in " << db_name
            << (retried ? " (" + std::to_string(retried) + " failed cases dropped to retry)" : std::string()) << ", "
            << todo.size() << " to run with " << cfg.jobs << (cfg.jobs == 1 ? " job" : " jobs") << "\n"
            << std::flush;

  Progress progress(static_cast<int>(todo.size()), progress_mode);
  const auto start = std::chrono::steady_clock::now();
  (void)RunStudyCases(st, todo, cfg.jobs, db, progress);  // the failures are counted from the db below
  progress.Finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::vector<ResultRow> rows = db.ReadResults();
  int ok = 0, failed = 0;
  std::vector<const ResultRow*> failures;
  for (const ResultRow& r : rows) {
    if (r.ok) {
      ++ok;
    } else {
      ++failed;
      failures.push_back(&r);
    }
  }
  char rate[64];
  std::snprintf(rate, sizeof rate, "%.3g s (%.3g cases/s)", wall, wall > 0 ? todo.size() / wall : 0.0);
  std::cout << "pmbc batch: ran " << todo.size() << " cases in " << rate << "; " << db_name << " holds "
            << rows.size() << " of " << st.cases.size() << " cases: " << ok << " ok, " << failed << " failed\n";
  const ReportDesign design = ParseDesign(record);
  for (std::size_t k = 0; k < failures.size() && k < kFailuresListed; ++k) {
    std::string where;
    const auto coords = RowCoordinates(design, *failures[k]);
    for (std::size_t c = 0; c < coords.size(); ++c) where += design.coordinates[c] + "=" + coords[c] + " ";
    std::cerr << "pmbc batch: case " << failures[k]->case_id << " (" << where << "seed=" << failures[k]->seed
              << ") failed: " << failures[k]->error << "\n";
  }
  if (failures.size() > kFailuresListed) {
    std::cerr << "pmbc batch: ... and " << failures.size() - kFailuresListed
              << " more failed cases (pmbc report DB --per-case lists them)\n";
  }

  if (golden) {
    const Comparison cmp = CompareGolden(design, rows, *golden, tolerances);
    std::cout << "pmbc batch: compared " << cmp.golden_cases << " golden cases (" << cmp.compared_numbers
              << " values) from " << cfg.compare << " within " << tolerances.Text() << ": " << cmp.moved.size()
              << (cmp.moved.size() == 1 ? " moved" : " moved");
    if (cmp.not_in_golden > 0) std::cout << "; " << cmp.not_in_golden << " cases of the study are not in it";
    if (todo.size() < st.cases.size()) {
      std::cout << "; " << st.cases.size() - todo.size() << " results were stored in " << db_name
                << " before this run (give a new --db to rerun them all)";
    }
    std::cout << "\n";
    if (!cmp.moved.empty()) {
      std::cout << MovedTable(cmp);
      return kExitRegression;
    }
  }
  return failed > 0 ? kExitFailed : kExitOk;
}

}  // namespace

void AddBatchCommand(CLI::App& app, CommandAction& action) {
  auto cfg = std::make_shared<BatchConfig>();
  auto* sub = app.add_subcommand(
      "batch",
      "Run every case of a study (seeds x settings, studies/*.toml) in parallel threads and store one\n"
      "row per case in an SQLite results db; rerun to resume. Exit 0 ok, 1 some cases failed, 2 input\n"
      "error, 3 --compare found a moved number. docs/batch.md");
  sub->add_option("study", cfg->study, "the study file (TOML, docs/batch.md)")->required();
  sub->add_option("--db", cfg->db, "results db (SQLite; created, or resumed when it holds this study); "
                                   "without it the results are kept in memory only");
  sub->add_option("--jobs,-j", cfg->jobs, "threads running cases")->capture_default_str();
  sub->add_option("--progress", cfg->progress,
                  "auto (a bar when stderr is a terminal, else a line per 10 %), bar, lines or none")
      ->capture_default_str();
  sub->add_flag("--retry-failed", cfg->retry_failed, "drop the failed cases stored in --db and run them again");
  sub->add_flag("--list", cfg->list, "print the study's cases as CSV (id, coordinates, seed) and run nothing");
  sub->add_option("--compare", cfg->compare,
                  "golden CSV (pmbc report --per-case --csv) to compare with; exit 3 when a number moved");
  auto* tol = sub->add_option("--tolerance", cfg->tolerance,
                              "per-measure tolerances, e.g. iae=abs:1e-3,default=rel:1e-9")
                  ->capture_default_str();
  sub->callback([cfg, sub, tol, &action] {
    (void)sub;
    cfg->tolerance_given = tol->count() > 0;
    action = [cfg] { return RunBatch(*cfg); };
  });
}

}  // namespace pmbc::app
