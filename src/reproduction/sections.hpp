// The sections of docs/reproduction.md (internal to src/reproduction): the columns of the
// page, the comparisons a section computes (levels and trends, with their intervals and
// verdicts) before it writes them, and one function per `## ` section of the page
// (section_*.cpp). The summaries are made from the sections' computed rows (section_summary.cpp).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "batch/stats.hpp"
#include "reproduction/reproduction.hpp"
#include "reproduction/results.hpp"
#include "reproduction/verdicts.hpp"

namespace pmbc::reproduction::detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// --- Samples ---------------------------------------------------------------------------

//! The statistics of the values of `m` (seed order).
batch::SampleStats StatsOf(const SeedValues& m);
//! b - a over the seeds both have (common random numbers).
SeedValues Paired(const SeedValues& a, const SeedValues& b);
//! Only the seeds in `seeds` (all of them when `seeds` is empty).
SeedValues Restrict(const SeedValues& m, const std::vector<std::int64_t>& seeds);
//! The mean of the finite values (NaN when none).
double MeanOfFinite(const std::vector<double>& v);
//! Mean of the thesis's paired differences b - a (position by position, NaN pairs left out).
double ThesisPaired(const std::vector<double>& a, const std::vector<double>& b);
std::vector<double> Concat(const std::vector<double>& a, const std::vector<double>& b);

inline Side S(const std::string& study, Select sel, const std::string& measure) {
  return {study, std::move(sel), measure};
}
//! The thesis's numbers with `id` (thesis_values.hpp), and the first of them.
const std::vector<double>& TV(const std::string& id);
double TV1(const std::string& id);

// --- The columns -------------------------------------------------------------------------

//! The page's columns (the thesis's seeds, then PCG64 seeds per engine) over the results.
class Context {
 public:
  Context(const Results& r, const ReproduceOptions& o);
  const std::vector<Column>& columns() const { return columns_; }
  const Results& results() const { return r_; }
  const ReproduceOptions& options() const { return o_; }
  //! The column in a sentence: "the thesis's seeds" or "50 PCG64 seeds (thesis engine)".
  std::string Phrase(const Column& c) const;
  //! The column's heading: "QB seeds" or "PCG64, thesis engine".
  std::string ShortName(const Column& c) const;
  //! The main column: PCG64 with the thesis engine (the reading of the listing, many seeds);
  //! the thesis's seeds when the thesis engine is not among the engines.
  std::size_t MainColumn() const;
  const Column& Main() const { return columns_[MainColumn()]; }
  batch::SampleStats Stats(const Column& c, const Side& s) const;
  batch::SampleStats PairedStats(const Column& c, const Side& a, const Side& b) const;
  //! Seeds of `s` in column `c` that lose control, of how many.
  std::pair<int, int> LostControl(const Column& c, const Side& s) const {
    return r_.LostControl(c, s);
  }

 private:
  const Results& r_;
  const ReproduceOptions& o_;
  std::vector<Column> columns_;
};

// --- Levels: the thesis's figure against pmbc's mean --------------------------------------

//! A level comparison to make.
struct LevelSpec {
  std::string label;
  std::vector<double> thesis;  //!< the thesis's runs (NaN: unreadable)
  Side side;
  std::int64_t seed = -1;   //!< only this seed (in every column)
  std::string thesis_text;  //!< "" = the values joined
  bool summarize = true;    //!< count it in the summary
};

//! The level of thesis value `id` (its study, cases, seed and measure), labelled `label`;
//! `select` replaces its cases when given.
LevelSpec FromThesis(const std::string& id, const std::string& label, Select select = {});

//! A level comparison made: pmbc's statistics and the verdict, per column.
struct LevelRow {
  std::string section;  //!< the summary's section ("Table 6.4", "6.2")
  LevelSpec spec;
  std::vector<batch::SampleStats> pmbc;   //!< per column
  std::vector<LevelComparison> verdicts;  //!< per column
};

std::vector<LevelRow> CompareLevels(const Context& ctx,
                                    const std::string& section,
                                    std::vector<LevelSpec> specs);
std::string LevelTable(const Context& ctx, const std::vector<LevelRow>& rows);

// --- Trends: the thesis's change b - a against pmbc's paired difference ---------------------

//! A trend comparison to make: b - a (paired by seed).
struct TrendSpec {
  std::string claim;
  Side a, b;
  double thesis = kNaN;     //!< the thesis's b - a
  std::string thesis_text;  //!< how the thesis's figure comes about ("" = the number)
  Claim direction = Claim::kHigher;
  double band = kSlightBand;           //!< kSlight: relative band
  bool percent = false;                //!< show as % of a's mean
  std::vector<std::int64_t> qb_seeds;  //!< restrict the thesis-seed column to these
  bool summarize = true;               //!< list it in the summary
};

//! "b higher", "b lower", "within +-5 %".
std::string ClaimWords(Claim c, double band);

//! A trend whose claim follows the thesis's own paired change (ThesisClaim); `pairs_note`
//! follows the thesis's figure ("(6 pairs)").
TrendSpec ThesisTrend(const std::string& claim,
                      Side a,
                      Side b,
                      const std::vector<double>& thesis_a,
                      const std::vector<double>& thesis_b,
                      const std::string& pairs_note = "");

//! One column of a trend: the paired differences, a's mean, the verdict.
struct TrendCell {
  batch::SampleStats diff;
  double base_mean = kNaN;
  TrendVerdict verdict = TrendVerdict::kNone;
};

//! A trend comparison made.
struct TrendRow {
  std::string section;  //!< the summary's section
  TrendSpec spec;
  std::string thesis;            //!< the thesis's cell
  std::vector<TrendCell> cells;  //!< per column
};

std::vector<TrendRow> CompareTrends(const Context& ctx,
                                    const std::string& section,
                                    std::vector<TrendSpec> specs);
std::string TrendTable(const Context& ctx, const std::vector<TrendRow>& rows);
//! "QB seeds: agrees; PCG64, thesis engine: unresolved; ..."
std::string Verdicts(const Context& ctx, const TrendRow& row);

// --- Counts and measures -----------------------------------------------------------------

using Labelled = std::vector<std::pair<std::string, Side>>;

//! Seeds that lose control (true effluent outside set point +- 1 for more than 600 s), per
//! row and column: "k of n".
std::string LostTable(const Context& ctx, const Labelled& rows);
//! One measure's mean (interval) per row and column.
std::string MeasureTable(const Context& ctx, const Labelled& rows);
//! "k of n" seeds where the measure is below `threshold` (above, with `above`), per column.
std::string CountCells(const Context& ctx, const Side& side, double threshold, bool above = false);

// --- The sections --------------------------------------------------------------------------

//! One `## ` section of the page, with what the summaries take from it.
struct SectionResult {
  std::string title;             //!< the heading's text: "Table 6.4: modelling ..."
  std::string markdown;          //!< the section, from its heading on
  std::vector<LevelRow> levels;  //!< its level comparisons, in page order
  std::vector<TrendRow> trends;  //!< its trend comparisons, in page order
  std::string verdict;           //!< its verdict up to what could explain it ("In short")
  //! The title up to its ':' ("Table 6.4").
  [[nodiscard]] std::string Name() const { return title.substr(0, title.find(':')); }
};

//! Appends rows to a section's record and returns their table.
std::string Record(const std::vector<LevelRow>& rows, const Context& ctx, SectionResult& out);
std::string Record(const std::vector<TrendRow>& rows, const Context& ctx, SectionResult& out);

SectionResult Table64(const Context& ctx);    // section_table_6_4.cpp
SectionResult Section62(const Context& ctx);  // section_6_2.cpp
SectionResult Section64(const Context& ctx);  // section_6_4.cpp
SectionResult Table65(const Context& ctx);    // section_table_6_5.cpp
SectionResult Section67(const Context& ctx);  // section_6_7.cpp
SectionResult Section68(const Context& ctx);  // section_6_8.cpp
SectionResult Table66(const Context& ctx);    // section_table_6_6.cpp
SectionResult Section69(const Context& ctx);  // section_6_9.cpp

//! The title, provenance and failed cases (section_header.cpp).
std::string PageHeader(const Context& ctx, const Reproduction& run);
//! "## How to read this page" (section_header.cpp).
std::string HowToRead(const Context& ctx);
//! "## In short": each section's verdict (section_summary.cpp).
std::string InShort(const std::vector<SectionResult>& sections);
//! "## Summary: the thesis's numbers" and "... trends", from the sections' rows.
std::string Summaries(const Context& ctx, const std::vector<SectionResult>& sections);
//! "## What is left out" (section_left_out.cpp).
std::string LeftOut(const Context& ctx);
//! "## Appendix: the thesis's numbers as transcribed" (section_appendix.cpp).
std::string TranscriptionTable();

}  // namespace pmbc::reproduction::detail
