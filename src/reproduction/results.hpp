// The results `pmbc reproduce` works from (internal to reproduction*.cpp): each shipped study's
// rows, in two parts (the thesis's seeds; PCG64 seeds over engines), and how to select the
// rows of some cases and one measure, seed by seed.
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "batch/report.hpp"
#include "batch/results_db.hpp"
#include "scenario/measures.hpp"

namespace pmbc::reproduction::detail {

//! A run "loses control" when its true effluent pH is outside set point +- 1 for longer
//! than this in total (a third of the 1800 s run). The base case on the step spends about
//! 100-200 s outside after its two upsets; a run that loses control spends most of the
//! time after an upset outside [s].
constexpr double kLostControlOutsideS = 600.0;

//! The two parts of a reproduction: the studies as shipped (the thesis's seeds, QuickBASIC's
//! stream, the thesis engine), and re-seeded with PCG64 seeds over a list of engines.
enum class Variant { kThesisSeeds, kPcg64 };

//! One study's results.
struct StudyData {
  batch::ReportDesign design;
  std::vector<batch::ResultRow> rows;
  std::vector<std::vector<std::string>> coords;  //!< per row, in design.coordinates order
  std::map<std::string, double> cpu_s;           //!< per case id: CPU time [s]
  std::string study_text;                        //!< the text the study ran from
};

//! (coordinate, label) pairs; a label "a|b" takes either value.
using Select = std::vector<std::pair<std::string, std::string>>;

//! One side of a comparison: a study's cases and a measure.
struct Side {
  std::string study;
  Select select;
  std::string measure;
};

//! A column of pmbc figures: the thesis's seeds (QuickBASIC stream, thesis engine), or the
//! PCG64 seeds with one engine.
struct Column {
  Variant variant = Variant::kThesisSeeds;
  std::string engine = "thesis";
};

inline std::vector<std::string> SplitBar(const std::string& s) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  for (;;) {
    const std::size_t bar = s.find('|', pos);
    out.push_back(s.substr(pos, bar == std::string::npos ? std::string::npos : bar - pos));
    if (bar == std::string::npos) return out;
    pos = bar + 1;
  }
}

inline std::size_t MeasureColumn(const std::string& name) {
  const auto& ms = scenario::Measures();
  for (std::size_t k = 0; k < ms.size(); ++k) {
    if (ms[k].name == name) return k;
  }
  throw std::logic_error("reproduction: unknown measure " + name);
}

//! Per seed: the value of a measure (the mean over alternatives a|b, when every one of them
//! is there).
using SeedValues = std::map<std::int64_t, double>;

class Results {
 public:
  void Add(const std::string& study, Variant v, StudyData d) { data_[{study, v}] = std::move(d); }
  [[nodiscard]] bool Has(const std::string& study, Variant v) const {
    return data_.count({study, v}) > 0;
  }
  const StudyData& Get(const std::string& study, Variant v) const {
    const auto it = data_.find({study, v});
    if (it == data_.end()) throw std::logic_error("reproduction: no results of " + study);
    return it->second;
  }

  //! The rows of `side` for column `c` (and one seed, when seed >= 0).
  std::vector<std::size_t> Rows(const Column& c, const Side& side, std::int64_t seed = -1) const {
    const StudyData& d = Get(side.study, c.variant);
    std::vector<int> idx;
    std::vector<std::vector<std::string>> alternatives;
    for (const auto& [coord, label] : side.select) {
      const auto it = std::find(d.design.coordinates.begin(), d.design.coordinates.end(), coord);
      if (it == d.design.coordinates.end()) {
        throw std::logic_error("reproduction: study " + side.study + " has no coordinate " + coord);
      }
      idx.push_back(static_cast<int>(it - d.design.coordinates.begin()));
      alternatives.push_back(SplitBar(label));
    }
    const auto eng = std::find(d.design.coordinates.begin(), d.design.coordinates.end(), "engine");
    const int engine_idx = eng == d.design.coordinates.end()
                               ? -1
                               : static_cast<int>(eng - d.design.coordinates.begin());
    std::vector<std::size_t> out;
    for (std::size_t r = 0; r < d.rows.size(); ++r) {
      if (seed >= 0 && d.rows[r].seed != seed) continue;
      if (engine_idx >= 0 && d.coords[r][static_cast<std::size_t>(engine_idx)] != c.engine)
        continue;
      bool match = true;
      for (std::size_t k = 0; k < idx.size() && match; ++k) {
        const std::string& have = d.coords[r][static_cast<std::size_t>(idx[k])];
        match = std::find(alternatives[k].begin(), alternatives[k].end(), have) !=
                alternatives[k].end();
      }
      if (match) out.push_back(r);
    }
    return out;
  }

  SeedValues Values(const Column& c, const Side& side, std::int64_t seed = -1) const {
    const StudyData& d = Get(side.study, c.variant);
    std::size_t want = 1;
    for (const auto& sel : side.select) want *= SplitBar(sel.second).size();
    const std::size_t m = MeasureColumn(side.measure);
    std::map<std::int64_t, std::vector<double>> by_seed;
    std::set<std::int64_t> broken;
    for (std::size_t r : Rows(c, side, seed)) {
      const batch::ResultRow& row = d.rows[r];
      if (!row.ok || !row.measures[m]) {
        broken.insert(row.seed);
        continue;
      }
      by_seed[row.seed].push_back(*row.measures[m]);
    }
    SeedValues out;
    for (const auto& [s, v] : by_seed) {
      if (broken.count(s) || v.size() != want) continue;
      double sum = 0.0;
      for (double x : v) sum += x;
      out[s] = sum / static_cast<double>(v.size());
    }
    return out;
  }

  //! How many seeds of `side` (for column c) lose control, of how many.
  std::pair<int, int> LostControl(const Column& c, const Side& side) const {
    const SeedValues outside = Values(c, {side.study, side.select, "time_outside_setpoint_1_s"});
    int lost = 0;
    for (const auto& [s, v] : outside) lost += v > kLostControlOutsideS ? 1 : 0;
    return {lost, static_cast<int>(outside.size())};
  }

  //! Seeds whose `measure` is below `threshold` (above, with `above`), of how many.
  std::pair<int, int> Count(const Column& c, const Side& side, double threshold, bool above) const {
    const SeedValues v = Values(c, side);
    int k = 0;
    for (const auto& [s, x] : v) k += (above ? x > threshold : x < threshold) ? 1 : 0;
    return {k, static_cast<int>(v.size())};
  }

 private:
  std::map<std::pair<std::string, Variant>, StudyData> data_;
};

}  // namespace pmbc::reproduction::detail
