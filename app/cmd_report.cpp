// `pmbc report`: tables of a results db made by `pmbc batch`. [docs/batch.md]
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "batch/report.hpp"
#include "batch/results_db.hpp"
#include "cli_error.hpp"
#include "commands.hpp"
#include "io/output_files.hpp"
#include "io/paths.hpp"
#include "scenario/measures.hpp"

namespace pmbc::app {
namespace {

struct ReportConfig {
  std::string db;
  std::string by;
  bool by_given = false;
  std::string measures;
  std::string baseline;
  bool csv = false;
  bool per_case = false;
  std::string out;
};

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find(',', pos), text.size());
    std::string item = text.substr(pos, end - pos);
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    if (!item.empty()) out.push_back(item);
    pos = end + 1;
  }
  return out;
}

int RunReport(const ReportConfig& cfg) {
  // The db opened first (read only; its own message says how to make one), then every path
  // checked before any output: --out must not be the db.
  std::error_code exists_ec;
  if (std::filesystem::exists(cfg.db, exists_ec)) io::CheckInputFile({"db", cfg.db});  // no FIFO
  const std::unique_ptr<batch::ResultsDb> db = batch::ResultsDb::OpenExisting(cfg.db);
  const bool to_stdout = cfg.out.empty() || cfg.out == "-";
  io::CheckPaths({{"db", cfg.db}}, {{"--out", to_stdout ? std::string() : cfg.out}});
  const auto study = db->ReadStudy();
  if (!study)
    throw io::InputError(cfg.db + ": holds no study yet; run pmbc batch STUDY.toml --db " + cfg.db);
  const batch::ReportDesign design = batch::ParseDesign(*study);
  batch::ReportOptions o;
  o.csv = cfg.csv;
  o.per_case = cfg.per_case;
  o.by = cfg.by_given ? SplitList(cfg.by) : design.coordinates;
  if (cfg.by_given && (cfg.by == "none" || cfg.by.empty())) o.by.clear();
  o.measures = cfg.measures.empty() ? design.measures : SplitList(cfg.measures);
  if (cfg.measures == "all") {
    o.measures.clear();
    for (const scenario::Measure& m : scenario::Measures()) o.measures.push_back(m.name);
  }
  if (!cfg.baseline.empty()) {
    const auto eq = cfg.baseline.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw io::InputError("--baseline '" + cfg.baseline +
                           "': expected AXIS=VALUE, e.g. split.fixed=0.6");
    }
    o.baseline = std::make_pair(cfg.baseline.substr(0, eq), cfg.baseline.substr(eq + 1));
    if (cfg.per_case) throw io::InputError("--baseline does not apply to --per-case");
  }
  batch::CheckReportOptions(design, o);
  const std::string text = batch::Report(design, db->ReadResults(), o);
  if (to_stdout) {
    std::cout << text;
  } else {
    io::WriteOutput({"--out", cfg.out}, [&text](std::ostream& os) { os << text; });
  }
  return kExitOk;
}

}  // namespace

void AddReportCommand(CLI::App& app, CommandAction& action) {
  auto cfg = std::make_shared<ReportConfig>();
  auto* sub = app.add_subcommand("report",
                                 "Tables of a results db made by pmbc batch: per group of settings "
                                 "the mean, sd and 95 % t interval\n"
                                 "over seeds of each measure, paired differences against a "
                                 "baseline; Markdown or CSV. docs/batch.md");
  sub->add_option("db", cfg->db, "the results db (SQLite) of pmbc batch")->required();
  auto* by = sub->add_option(
      "--by",
      cfg->by,
      "comma-separated axes to group by (default: every axis of the study; none: one group)");
  sub->add_option("--measures",
                  cfg->measures,
                  "comma-separated measures (default: the study's; all: every one)");
  sub->add_option("--baseline",
                  cfg->baseline,
                  "AXIS=VALUE: paired differences against that setting (same seed and other axes)");
  sub->add_flag("--csv", cfg->csv, "CSV instead of Markdown");
  sub->add_flag("--per-case", cfg->per_case, "one row per case (case id, axes, seed, measures)");
  sub->add_option("--out", cfg->out, "write to this file (atomically) instead of standard output");
  sub->callback([cfg, by, &action] {
    cfg->by_given = by->count() > 0;
    action = [cfg] { return RunReport(*cfg); };
  });
}

}  // namespace pmbc::app
