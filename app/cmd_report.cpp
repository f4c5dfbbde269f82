// `pmbc report`: tables of a results db made by `pmbc batch`. [docs/batch.md]
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "batch/report.hpp"
#include "batch/results_db.hpp"
#include "cli.hpp"
#include "cli_error.hpp"
#include "commands.hpp"
#include "io/output_files.hpp"
#include "io/paths.hpp"
#include "scenario/measures.hpp"

namespace pmbc::app {
namespace {

struct ReportConfig {
  InputFile db_input;  //!< the argument or --in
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
  if (std::filesystem::exists(cfg.db_input.path, exists_ec))
    io::CheckInputFile(cfg.db_input.Named());  // no FIFO
  const std::unique_ptr<batch::ResultsDb> db = batch::ResultsDb::OpenExisting(cfg.db_input.path);
  const bool to_stdout = cfg.out.empty() || cfg.out == "-";
  io::CheckPaths({cfg.db_input.Named()}, {{"--out", to_stdout ? std::string() : cfg.out}});
  const auto study = db->ReadStudy();
  if (!study)
    throw io::InputError(cfg.db_input.path +
                         ": holds no study yet; run pmbc batch STUDY.toml --db " +
                         cfg.db_input.path);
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
  AddInputFile(*sub, cfg->db_input, "db", "the results db (SQLite) of pmbc batch");
  auto* by = sub->add_option("--by", cfg->by, "comma-separated axes to group by (none: one group)")
                 ->type_name("LIST")
                 ->default_str("(every axis of the study)");
  sub->add_option("--measures", cfg->measures, "comma-separated measures (all: every one)")
      ->type_name("LIST")
      ->default_str("(the study's)");
  sub->add_option("--baseline",
                  cfg->baseline,
                  "paired differences against that setting (same seed and other axes)")
      ->type_name("AXIS=VALUE")
      ->default_str("(none)");
  sub->add_flag("--csv", cfg->csv, "CSV instead of Markdown");
  sub->add_flag("--per-case", cfg->per_case, "one row per case (case id, axes, seed, measures)");
  sub->add_option("--out", cfg->out, "write to this file (atomically) instead of standard output")
      ->type_name("FILE")
      ->default_str("(stdout)");
  sub->callback([cfg, by, &action] {
    FinishInputFile(cfg->db_input);
    cfg->by_given = by->count() > 0;
    action = [cfg] { return RunReport(*cfg); };
  });
}

}  // namespace pmbc::app
