// Studies: many seeded closed loops over settings (studies/*.toml). A study is a base
// scenario, settings for every case, optional listed [[case]] tables, axes to sweep (any
// scenario key, or a shortcut name) and seeds. Its expansion is the product
//   cases x axis 1 x axis 2 x ... x seeds   (the last factor varies fastest)
// Seeds pair across settings: seed index i gives the same random stream in every case
// (common random numbers), so differences between settings are paired. [docs/batch.md;
// SPEC 1.6]
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "batch/study_seeds.hpp"
#include "model/random.hpp"
#include "scenario/scenario.hpp"

namespace pmbc::batch {

//! The study's rule for random streams: auto takes qbasic up to kMaxQBasicSeeds seeds,
//! pcg64 beyond. [SPEC 1.6: the QuickBASIC stream serves about 20 seeds]
enum class StudyRng { kAuto, kQBasic, kPcg64 };
inline constexpr int kMaxQBasicSeeds = 20;

//! One axis: a scenario key (or shortcut) and the values it sweeps.
struct StudyAxis {
  std::string name;                 //!< the column name in results and reports
  std::string key;                  //!< "section.key", a shortcut, or "scenario"
  std::vector<std::string> values;  //!< each value as TOML text ("0.6", "[0.1, 0.4, 0.5]")
  std::vector<std::string> labels;  //!< each value's label: no commas, unique on the axis
};

//! A point of the design: one setting of every axis (and one listed case), all seeds.
struct StudyPoint {
  std::string case_label;  //!< the [[case]] label, "" when the study lists no cases
  //! (axis name, value label) for "case" (when listed) and every axis, in design order.
  std::vector<std::pair<std::string, std::string>> coordinates;
  std::string base;             //!< the base scenario as written (built-in name or file)
  scenario::Scenario scenario;  //!< every setting; run.seed and run.rng are the case's
  std::string
      settings_key;  //!< scenario::ScenarioSettings without run.seed and run.rng, compact JSON
};

//! One case: a point and a seed.
struct StudyCase {
  int index = 0;       //!< position in the expansion [-]
  int point = 0;       //!< index into Study::points [-]
  int seed_index = 0;  //!< index into Study::seeds [-]
  std::string id;      //!< 16 hex digits: FNV-1a 64 of CaseKey()
};

//! A parsed and expanded study.
struct Study {
  std::string name;
  std::string file;                      //!< the path given
  std::string text;                      //!< the file's text
  std::string base;                      //!< [study] base as written
  std::vector<std::string> case_labels;  //!< [[case]] labels in file order (may be empty)
  std::vector<StudyAxis> axes;
  std::vector<std::int64_t> seeds;  //!< the run seed of each seed index
  model::RandomKind rng = model::RandomKind::kQBasic;
  nlohmann::ordered_json seeds_rule;  //!< as written: the list, or {count, master}
  std::vector<std::string> measures;  //!< the report's and comparison's measures
  std::vector<StudyPoint> points;
  std::vector<StudyCase> cases;
  std::string hash;  //!< 16 hex digits over the name, measures, case ids

  //! Names of the design's coordinates: "case" (when cases are listed), then the axes.
  [[nodiscard]] std::vector<std::string> CoordinateNames() const;
  //! The canonical text a case's id hashes: its coordinates, seed index, seed, rng and
  //! every setting.
  [[nodiscard]] std::string CaseKey(const StudyCase& c) const;
  //! The scenario a case runs: its point's with the case's seed and stream.
  [[nodiscard]] scenario::Scenario CaseScenario(const StudyCase& c) const;
  //! The design as the results db keeps it: axes and their value labels, case labels,
  //! seeds, stream, measures.
  [[nodiscard]] nlohmann::ordered_json Design() const;
};

//! Reads a study file; a base or case scenario file is found relative to the study file's
//! folder. Throws InputError naming the file, line, column and key.
Study LoadStudyFile(const std::string& path);

//! Parses study text; `source` names it in errors; `folder` is where relative scenario
//! paths are found.
Study ParseStudy(const std::string& text, const std::string& source, const std::string& folder);

}  // namespace pmbc::batch
