#include "reproduction/reproduction.hpp"

#include <toml++/toml.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "batch/report.hpp"
#include "batch/results_db.hpp"
#include "batch/resume.hpp"
#include "batch/runner.hpp"
#include "batch/study.hpp"
#include "io/input_error.hpp"
#include "io/version.hpp"
#include "model/plant_engine.hpp"
#include "reproduction/page.hpp"
#include "reproduction/results.hpp"

namespace pmbc::reproduction {
namespace {

// ---------------------------------------------------------------------------------------
// Study texts

toml::table ParseToml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw io::InputError(source + ": malformed TOML: " + std::string(e.description()));
  }
}

toml::table& StudyHead(toml::table& root, const std::string& source) {
  toml::table* head = root["study"].as_table();
  if (!head) throw io::InputError(source + ": missing [study] table");
  return *head;
}

std::string TomlOut(const toml::table& root) {
  std::ostringstream os;
  os << root << "\n";
  return os.str();
}

}  // namespace

const std::vector<std::string>& ReproductionStudies() {
  static const std::vector<std::string> studies = {"table-6-4",
                                                   "table-6-4-readings",
                                                   "section-6-4",
                                                   "table-6-5",
                                                   "section-6-7",
                                                   "section-6-7-step",
                                                   "section-6-8",
                                                   "table-6-6",
                                                   "section-6-9"};
  return studies;
}

std::string Pcg64StudyText(const std::string& text,
                           const std::string& source,
                           int seeds,
                           std::uint64_t master,
                           const std::vector<std::string>& engines) {
  toml::table root = ParseToml(text, source);
  toml::table& head = StudyHead(root, source);
  const std::string name = head.get("name") && head.get("name")->as_string()
                               ? head.get("name")->as_string()->get()
                               : std::filesystem::path(source).stem().string();
  head.insert_or_assign("name", name + "-pcg64");
  head.insert_or_assign("seeds",
                        toml::table{{"count", static_cast<std::int64_t>(seeds)},
                                    {"master", static_cast<std::int64_t>(master)}});
  head.insert_or_assign("rng", "pcg64");
  toml::array values;
  for (const std::string& e : engines) values.push_back(e);
  if (!root.get("axis")) root.insert("axis", toml::array{});
  toml::array* axes = root["axis"].as_array();
  if (!axes) throw io::InputError(source + ": 'axis' must be [[axis]] tables");
  axes->push_back(toml::table{{"key", "engine"}, {"values", values}});
  return TomlOut(root);
}

std::string SeedsStudyText(const std::string& text,
                           const std::string& source,
                           const std::vector<std::int64_t>& seeds) {
  toml::table root = ParseToml(text, source);
  toml::table& head = StudyHead(root, source);
  toml::array list;
  for (std::int64_t s : seeds) list.push_back(s);
  head.insert_or_assign("seeds", list);
  return TomlOut(root);
}

namespace {

// ---------------------------------------------------------------------------------------
// Running the studies

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw io::InputError("cannot read study file '" + path +
                         "' (give --studies DIR, the folder of the shipped studies)");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

detail::StudyData RunStudy(const std::string& text,
                           const std::string& source,
                           const std::string& folder,
                           const std::string& db_path,
                           const ReproduceOptions& o,
                           std::ostream& log,
                           int& ran,
                           int& failed) {
  const batch::Study st = batch::ParseStudy(text, source, folder);
  batch::ResultsDb db(db_path.empty() ? ":memory:" : db_path);
  const std::vector<const batch::StudyCase*> todo =
      batch::ResumeStudy(db,
                         st,
                         db_path,
                         source,
                         batch::ResumeOptions{.allow_mixed_revisions = o.allow_mixed_revisions,
                                              .remedy = "remove it or give another --db-dir"})
          .todo;
  log << "pmbc reproduce: " << st.name << ": " << st.cases.size() << " cases, " << todo.size()
      << " to run\n"
      << std::flush;
  batch::RunStudyCases(
      st,
      todo,
      o.jobs,
      db,
      o.progress ? o.progress(static_cast<int>(todo.size())) : batch::ProgressCallback());
  ran += static_cast<int>(todo.size());

  detail::StudyData d;
  d.design = batch::ParseDesign(*db.ReadStudy());
  d.rows = db.ReadResults();
  for (const batch::ResultRow& r : d.rows) {
    d.coords.push_back(batch::RowCoordinates(d.design, r));
    if (!r.ok) ++failed;
  }
  for (const batch::TimingRow& t : db.ReadTimings()) d.cpu_s[t.case_id] = t.cpu_s;
  d.study_text = text;
  return d;
}

}  // namespace

Reproduction Reproduce(const ReproduceOptions& o, std::ostream& log) {
  if (o.seeds < 2 || o.seeds > 100000) {
    throw io::InputError("--seeds " + std::to_string(o.seeds) +
                         ": choose 2 to 100000 PCG64 seeds (an interval needs two)");
  }
  if (o.engines.empty())
    throw io::InputError("--engines: give at least one engine, e.g. thesis,exact");
  for (const std::string& e : o.engines) {
    try {
      (void)model::ParseEngineKind(e);
    } catch (const std::invalid_argument& err) {
      throw io::InputError("--engines '" + e + "': " + err.what());
    }
  }
  if (o.jobs < 1 || o.jobs > 256)
    throw io::InputError("--jobs " + std::to_string(o.jobs) + ": choose 1 to 256");
  if (!o.db_dir.empty()) std::filesystem::create_directories(o.db_dir);
  const auto start = std::chrono::steady_clock::now();
  detail::Results results;
  Reproduction out;
  for (const std::string& name : ReproductionStudies()) {
    const std::string path = (std::filesystem::path(o.studies_dir) / (name + ".toml")).string();
    const std::string text = ReadFile(path);
    const std::string qb_text =
        o.thesis_seeds.empty() ? text : SeedsStudyText(text, path, o.thesis_seeds);
    const std::string pcg_text = Pcg64StudyText(text, path, o.seeds, o.master, o.engines);
    auto db = [&](const std::string& suffix) {
      return o.db_dir.empty()
                 ? std::string()
                 : (std::filesystem::path(o.db_dir) / (name + suffix + ".sqlite")).string();
    };
    detail::StudyData qb =
        RunStudy(qb_text, path, o.studies_dir, db(""), o, log, out.ran, out.failed);
    detail::StudyData pcg = RunStudy(
        pcg_text, path + " (PCG64)", o.studies_dir, db("-pcg64"), o, log, out.ran, out.failed);
    out.cases += static_cast<int>(qb.rows.size() + pcg.rows.size());
    results.Add(name, detail::Variant::kThesisSeeds, std::move(qb));
    results.Add(name, detail::Variant::kPcg64, std::move(pcg));
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  out.page = detail::ReproductionPage(results, o, out);
  return out;
}
}  // namespace pmbc::reproduction
