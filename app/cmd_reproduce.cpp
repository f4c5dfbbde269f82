// `pmbc reproduce`: run the shipped studies over the thesis's seeds and over PCG64 seeds with
// a list of engines, and write docs/reproduction.md: the thesis's numbers beside pmbc's, with
// 95 % intervals and verdicts. [docs/reproduction.md, docs/cli.md]
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli_error.hpp"
#include "commands.hpp"
#include "io/interrupt.hpp"
#include "io/output_files.hpp"
#include "io/paths.hpp"
#include "progress.hpp"
#include "reproduction/reproduction.hpp"

namespace pmbc::app {
namespace {

struct ReproduceConfig {
  reproduction::ReproduceOptions options;
  std::string engines = "thesis,exact";
  std::string thesis_seeds;
  std::string progress = "auto";
  std::string out;
};

std::vector<std::string> SplitComma(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

int RunReproduce(ReproduceConfig cfg) {
  io::InstallInterruptHandlers();  // checked before every case
  reproduction::ReproduceOptions& o = cfg.options;
  o.engines = SplitComma(cfg.engines);
  for (const std::string& s : SplitComma(cfg.thesis_seeds)) {
    try {
      std::size_t used = 0;
      const long long v = std::stoll(s, &used);
      if (used != s.size() || v < 0) throw std::invalid_argument(s);
      o.thesis_seeds.push_back(v);
    } catch (const std::exception&) {
      throw io::InputError("--thesis-seeds '" + s + "': expected whole numbers >= 0, e.g. 747,137");
    }
  }
  const ProgressMode progress = ParseProgressMode(cfg.progress);
  if (progress != ProgressMode::kNone) {
    o.progress = [progress](int total) {
      return ProgressCallbackFor(total, progress, QuietOffTerminal("pmbc reproduce", "cases"));
    };
  }
  // The command as the page states it: the options that differ from the defaults.
  const reproduction::ReproduceOptions defaults;
  std::string cmd = "pmbc reproduce";
  if (!cfg.out.empty()) cmd += " --out " + cfg.out;
  if (o.studies_dir != defaults.studies_dir) cmd += " --studies " + o.studies_dir;
  if (o.seeds != defaults.seeds) cmd += " --seeds " + std::to_string(o.seeds);
  if (o.master != defaults.master) cmd += " --master " + std::to_string(o.master);
  if (cfg.engines != "thesis,exact") cmd += " --engines " + cfg.engines;
  if (!cfg.thesis_seeds.empty()) cmd += " --thesis-seeds " + cfg.thesis_seeds;
  cmd += " --jobs " + std::to_string(o.jobs);
  o.command = cmd;
  // Every path before the work (a whole reproduction takes minutes): the studies are readable
  // files, --db-dir a folder that can be written, --out a file that can be written and none
  // of the studies or of the dbs kept in --db-dir.
  const bool to_stdout = cfg.out.empty() || cfg.out == "-";
  // The dbs in --db-dir are outputs too (made or resumed), so --out may be none of them.
  std::vector<io::NamedPath> inputs;
  std::vector<io::NamedPath> paths_out = {{"--out", to_stdout ? std::string() : cfg.out}};
  for (const std::string& name : reproduction::ReproductionStudies()) {
    inputs.push_back(
        {"--studies", (std::filesystem::path(o.studies_dir) / (name + ".toml")).string()});
    if (!o.db_dir.empty()) {
      for (const char* suffix : {".sqlite", "-pcg64.sqlite"}) {
        paths_out.push_back(
            {"--db-dir", (std::filesystem::path(o.db_dir) / (name + suffix)).string()});
      }
    }
  }
  io::CheckOutputFolder({"--db-dir", o.db_dir});
  if (!o.db_dir.empty()) {
    std::error_code ec;
    if (!std::filesystem::exists(o.db_dir, ec)) {
      // Its dbs' folder is made by the work; until then they are checked by name only.
      for (std::size_t i = 1; i < paths_out.size(); ++i) {
        if (io::SameFile(paths_out[0].path, paths_out[i].path)) {
          throw io::InputError("--out '" + cfg.out + "' is the same file as --db-dir's db '" +
                               paths_out[i].path + "'; each output needs its own path");
        }
      }
      paths_out.resize(1);
    }
  }
  io::CheckPaths(inputs, paths_out);
  io::OutputFiles outputs;
  std::ostream* page = to_stdout ? &std::cout : &outputs.Open({"--out", cfg.out});
  const reproduction::Reproduction r = reproduction::Reproduce(o, std::cerr);
  *page << r.page;
  outputs.Commit();
  std::cerr << "pmbc reproduce: " << r.cases << " cases (" << r.ran << " run now, " << r.failed
            << " failed) in " << static_cast<long long>(r.wall_s + 0.5) << " s"
            << (cfg.out.empty() ? "" : "; wrote " + cfg.out) << "\n";
  return kExitOk;
}

}  // namespace

void AddReproduceCommand(CLI::App& app, CommandAction& action) {
  auto cfg = std::make_shared<ReproduceConfig>();
  auto* sub = app.add_subcommand("reproduce",
                                 "Run the shipped studies (the thesis's seeds with QuickBASIC's "
                                 "stream, and PCG64 seeds over a list of\n"
                                 "engines) and write the thesis's numbers beside pmbc's, with 95 % "
                                 "intervals and verdicts (Markdown).\n"
                                 "docs/reproduction.md");
  sub->add_option("--out", cfg->out, "write the page here (atomically) instead of standard output")
      ->type_name("FILE")
      ->default_str("(stdout)");
  sub->add_option("--studies", cfg->options.studies_dir, "folder of the shipped studies")
      ->type_name("DIR")
      ->capture_default_str();
  sub->add_option("--seeds", cfg->options.seeds, "PCG64 seeds per study")
      ->type_name("INTEGER")
      ->capture_default_str();
  sub->add_option("--master", cfg->options.master, "SplitMix64 master of the PCG64 seeds")
      ->type_name("INTEGER")
      ->capture_default_str();
  sub->add_option("--engines",
                  cfg->engines,
                  "engines of the PCG64 part, comma-separated (thesis, exact, ...)")
      ->type_name("LIST")
      ->capture_default_str();
  sub->add_option(
         "--thesis-seeds",
         cfg->thesis_seeds,
         "QuickBASIC seeds instead of the studies' own (747,137,274,3117), comma-separated")
      ->type_name("LIST")
      ->default_str("(the studies' own)");
  sub->add_option("--jobs,-j", cfg->options.jobs, "threads running cases")
      ->type_name("INTEGER")
      ->capture_default_str();
  sub->add_option("--db-dir",
                  cfg->options.db_dir,
                  "keep the results dbs in this folder (and resume from them)")
      ->type_name("DIR")
      ->default_str("(memory)");
  sub->add_flag("--allow-mixed-revisions",
                cfg->options.allow_mixed_revisions,
                "resume --db-dir dbs holding results of another code revision");
  AddProgressOption(*sub, cfg->progress, ProgressMode::kNone);
  sub->callback([cfg, &action] { action = [cfg] { return RunReproduce(*cfg); }; });
}

}  // namespace pmbc::app
