#include "batch_command.hpp"

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <set>
#include <sstream>

#include "batch/report.hpp"
#include "batch/resume.hpp"
#include "cli_error.hpp"
#include "io/paths.hpp"
#include "io/version.hpp"
#include "model/random.hpp"

namespace pmbc::app {
namespace {

constexpr std::size_t kFailuresListed = 10;

}  // namespace

void AddBatchFlags(CLI::App& sub, BatchConfig& cfg, bool threads) {
  AddInputFile(sub, cfg.study_input, "study", "the study file (TOML, docs/batch.md)");
  sub.add_option("--db",
                 cfg.db,
                 "results db (SQLite; created, or resumed when it holds this study); "
                 "without it the results are kept in memory only")
      ->type_name("FILE")
      ->default_str("(memory)");
  if (threads)
    sub.add_option("--jobs,-j", cfg.jobs, "threads running cases")
        ->type_name("INTEGER")
        ->capture_default_str();
  AddProgressOption(sub, cfg.progress, ProgressMode::kLines);
  sub.add_flag("--retry-failed",
               cfg.retry_failed,
               "drop the failed cases stored in --db and run them again");
  sub.add_flag("--allow-mixed-revisions",
               cfg.allow_mixed_revisions,
               "resume a --db holding results of another code revision (each row keeps its own)");
  sub.add_flag(
      "--list", cfg.list, "print the study's cases as CSV (id, coordinates, seed) and run nothing");
  sub.add_option(
         "--compare",
         cfg.compare,
         "golden CSV (pmbc report --per-case --csv) to compare with; exit 3 when a number moved")
      ->type_name("FILE")
      ->default_str("(none)");
  sub.add_option(
         "--tolerance", cfg.tolerance, "per-measure tolerances, e.g. iae=abs:1e-3,default=rel:1e-9")
      ->type_name("LIST")
      ->capture_default_str();
}

void FinishBatchFlags(CLI::App& sub, BatchConfig& cfg) {
  FinishInputFile(cfg.study_input);
  cfg.tolerance_given = sub.count("--tolerance") > 0;
}

BatchPlan ReadBatch(const BatchConfig& cfg) {
  // Every path before the work: the study and the golden file are readable files, the db is
  // a file that can be written (a db that exists is resumed) and is neither of them.
  io::CheckPaths({cfg.study_input.Named(), {"--compare", cfg.compare}}, {{"--db", cfg.db}});
  BatchPlan plan;
  plan.cfg = cfg;
  plan.progress_mode = ParseProgressMode(cfg.progress);
  if (cfg.tolerance_given && cfg.compare.empty()) {
    throw io::InputError("--tolerance applies only with --compare GOLDEN.csv");
  }
  plan.tolerances = batch::ParseTolerances(cfg.tolerance);
  plan.study = batch::LoadStudyFile(cfg.study_input.path);
  if (!cfg.compare.empty()) {
    // Read and checked against the study before the db is opened and any case runs: a bad
    // golden file is exit code 2 at once, with no db created or changed.
    io::CheckInputFile({"--compare", cfg.compare});
    plan.golden = io::ReadCsvFile(cfg.compare);
    batch::CheckGolden(batch::ParseDesign(batch::MakeStudyRecord(plan.study, cfg.study_input.path)),
                       *plan.golden);
  }
  return plan;
}

std::string CaseListCsv(const batch::Study& st) {
  std::ostringstream os;
  std::vector<std::string> header = {"case_id", "case_index"};
  for (const std::string& c : st.CoordinateNames()) header.push_back(c);
  for (const char* c : {"seed_index", "seed", "rng"}) header.push_back(c);
  io::WriteCsvRow(os, header);
  for (const batch::StudyCase& c : st.cases) {
    std::vector<std::string> cells = {c.id, std::to_string(c.index)};
    for (const auto& [name, label] : st.points[static_cast<std::size_t>(c.point)].coordinates)
      cells.push_back(label);
    cells.push_back(std::to_string(c.seed_index));
    cells.push_back(std::to_string(st.seeds[static_cast<std::size_t>(c.seed_index)]));
    cells.push_back(model::ToString(st.rng));
    io::WriteCsvRow(os, cells);
  }
  return os.str();
}

void OpenBatchDb(BatchPlan& plan) {
  const BatchConfig& cfg = plan.cfg;
  const batch::Study& st = plan.study;
  plan.db_name = cfg.db.empty() ? "memory (no --db)" : cfg.db;
  plan.db = std::make_unique<batch::ResultsDb>(cfg.db.empty() ? ":memory:" : cfg.db);
  batch::ResumePlan resume =
      batch::ResumeStudy(*plan.db,
                         st,
                         cfg.db,
                         cfg.study_input.path,
                         batch::ResumeOptions{.retry_failed = cfg.retry_failed,
                                              .allow_mixed_revisions = cfg.allow_mixed_revisions});
  plan.record = std::move(resume.record);
  plan.retried = resume.retried;
  plan.todo = std::move(resume.todo);
}

std::string BatchStartLine(const BatchPlan& plan, const std::string& runners) {
  const batch::Study& st = plan.study;
  std::string seeds;
  for (std::size_t k = 0; k < st.seeds.size() && k < 6; ++k)
    seeds += (k ? ", " : "") + std::to_string(st.seeds[k]);
  if (st.seeds.size() > 6) seeds += ", ... (" + std::to_string(st.seeds.size()) + " seeds)";
  std::ostringstream os;
  os << "pmbc batch: study " << st.name << ": " << st.cases.size() << " cases (" << st.points.size()
     << " settings x seeds " << seeds << ", " << model::ToString(st.rng) << "); "
     << (st.cases.size() - plan.todo.size()) << " already in " << plan.db_name
     << (plan.retried ? " (" + std::to_string(plan.retried) + " failed cases dropped to retry)"
                      : std::string())
     << ", " << plan.todo.size() << " to run with " << runners << "\n";
  return os.str();
}

int ReportBatch(BatchPlan& plan, double wall_s) {
  const batch::Study& st = plan.study;
  const std::vector<batch::ResultRow> rows = plan.db->ReadResults();
  int ok = 0, failed = 0;
  std::vector<const batch::ResultRow*> failures;
  for (const batch::ResultRow& r : rows) {
    if (r.ok) {
      ++ok;
    } else {
      ++failed;
      failures.push_back(&r);
    }
  }
  const std::size_t ran = plan.todo.size();
  char rate[64];
  std::snprintf(
      rate, sizeof rate, "%.3g s (%.3g cases/s)", wall_s, wall_s > 0 ? ran / wall_s : 0.0);
  std::cout << "pmbc batch: ran " << ran << " cases in " << rate << "; " << plan.db_name
            << " holds " << rows.size() << " of " << st.cases.size() << " cases: " << ok << " ok, "
            << failed << " failed\n";
  const batch::ReportDesign design = batch::ParseDesign(plan.record);
  for (std::size_t k = 0; k < failures.size() && k < kFailuresListed; ++k) {
    std::string where;
    const auto coords = batch::RowCoordinates(design, *failures[k]);
    for (std::size_t c = 0; c < coords.size(); ++c)
      where += design.coordinates[c] + "=" + coords[c] + " ";
    std::cerr << "pmbc batch: case " << failures[k]->case_id << " (" << where
              << "seed=" << failures[k]->seed << ") failed: " << failures[k]->error << "\n";
  }
  if (failures.size() > kFailuresListed) {
    std::cerr << "pmbc batch: ... and " << failures.size() - kFailuresListed
              << " more failed cases (pmbc report DB --per-case lists them)\n";
  }

  if (plan.golden) {
    const batch::Comparison cmp = batch::CompareGolden(design, rows, *plan.golden, plan.tolerances);
    std::cout << "pmbc batch: compared " << cmp.golden_cases << " golden cases ("
              << cmp.compared_numbers << " values) from " << plan.cfg.compare;
    if (!cmp.golden_revisions.empty()) {
      std::cout << " (made by code "
                << (cmp.golden_revisions.size() == 1 ? "revision " : "revisions ")
                << batch::RevisionsText(cmp.golden_revisions) << ")";
    }
    std::cout << " within " << plan.tolerances.Text() << ": " << cmp.moved.size() << " moved";
    if (cmp.not_in_golden > 0)
      std::cout << "; " << cmp.not_in_golden << " cases of the study are not in it";
    if (ran < st.cases.size()) {
      std::cout << "; " << st.cases.size() - ran << " results were stored in " << plan.db_name
                << " before this run (give a new --db to rerun them all)";
    }
    std::cout << "\n";
    if (!cmp.moved.empty()) {
      std::cout << batch::MovedTable(cmp);
      return kExitRegression;
    }
  }
  return failed > 0 ? kExitFailed : kExitOk;
}

}  // namespace pmbc::app
