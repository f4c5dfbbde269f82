#include "reproduction_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "stats.hpp"
#include "thesis_values.hpp"

namespace pmbc::app::detail {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

//! "No practical difference" (W89 6.7: "only slight variations"; 6.9: "practically no
//! deviation"): the paired difference's 95 % interval lies within +-5 % of the baseline's mean.
constexpr double kSlightBand = 0.05;
//! "Inconsequential" errors (W89 6.5, "only a 4 % decrease"): within +-10 % of the baseline's mean.
constexpr double kInconsequentialBand = 0.10;

std::vector<double> ValuesOf(const SeedValues& m) {
  std::vector<double> v;
  for (const auto& [s, x] : m) v.push_back(x);
  return v;
}

SampleStats StatsOf(const SeedValues& m) { return Describe(ValuesOf(m)); }

//! b - a over the seeds both have (common random numbers).
SeedValues Paired(const SeedValues& a, const SeedValues& b) {
  SeedValues d;
  for (const auto& [s, x] : b) {
    const auto it = a.find(s);
    if (it != a.end()) d[s] = x - it->second;
  }
  return d;
}

SeedValues Restrict(const SeedValues& m, const std::vector<std::int64_t>& seeds) {
  if (seeds.empty()) return m;
  SeedValues out;
  for (std::int64_t s : seeds) {
    const auto it = m.find(s);
    if (it != m.end()) out[s] = it->second;
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Numbers and verdicts

std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos && s.front() == '-')
    s.erase(s.begin());  // no "-0.0"
  return s;
}

std::string Signed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  std::string s = Fixed(v, decimals);
  if (s.front() != '-' && s.find_first_not_of("0.") != std::string::npos) s = "+" + s;
  return s;
}

int Decimals(const std::string& measure) {
  if (measure.rfind("iae", 0) == 0 || measure == "blender_iae_true") return 1;
  if (measure.find("ph_") != std::string::npos) return 2;
  if (measure.rfind("time", 0) == 0 || measure.find("time_") != std::string::npos) return 0;
  return 3;
}

//! "586.1 (561.2 to 611.0)"; one value: "586.1"; none: "-".
std::string MeanCi(const SampleStats& s, int dec) {
  if (s.n == 0) return "-";
  if (s.n == 1 || !std::isfinite(s.half_width)) return Fixed(s.mean, dec);
  return Fixed(s.mean, dec) + " (" + Fixed(s.low(), dec) + " to " + Fixed(s.high(), dec) + ")";
}

std::string DiffCi(const SampleStats& s,
                   int dec,
                   double scale = 1.0,
                   const std::string& unit = "") {
  if (s.n == 0) return "-";
  if (s.n == 1 || !std::isfinite(s.half_width)) return Signed(s.mean * scale, dec) + unit;
  return Signed(s.mean * scale, dec) + unit + " (" + Signed(s.low() * scale, dec) + " to " +
         Signed(s.high() * scale, dec) + ")";
}

double Mean(const std::vector<double>& v) {
  double sum = 0.0;
  int n = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      sum += x;
      ++n;
    }
  }
  return n ? sum / n : kNaN;
}

std::vector<double> Finite(const std::vector<double>& v) {
  std::vector<double> out;
  for (double x : v) {
    if (std::isfinite(x)) out.push_back(x);
  }
  return out;
}

//! Is the thesis's level consistent with pmbc's? With two or more thesis runs: Welch's 95 %
//! interval of the difference of the means; with one: is it inside pmbc's 95 % prediction
//! interval of one run (mean +- t sd sqrt(1 + 1/n)).
std::string LevelVerdict(const std::vector<double>& thesis_values, const SampleStats& p) {
  const std::vector<double> t = Finite(thesis_values);
  if (t.empty() || p.n < 2) return "";
  const SampleStats ts = Describe(t);
  const double rel = 100.0 * (p.mean / ts.mean - 1.0);
  bool inside = false;
  if (t.size() == 1) {
    const double half = StudentTQuantile(0.975, p.n - 1) * p.sd * std::sqrt(1.0 + 1.0 / p.n);
    inside = std::abs(t[0] - p.mean) <= half;
  } else {
    const double va = ts.sd * ts.sd / ts.n, vb = p.sd * p.sd / p.n;
    const double df = (va + vb) * (va + vb) / (va * va / (ts.n - 1) + vb * vb / (p.n - 1));
    const double half = StudentTQuantile(0.975, df) * std::sqrt(va + vb);
    inside = std::abs(p.mean - ts.mean) <= half;
  }
  if (inside) return "consistent (" + Signed(rel, 0) + " %)";
  return std::string(p.mean > ts.mean ? "pmbc higher" : "pmbc lower") + " (" + Signed(rel, 0) +
         " %)";
}

//! What the thesis says of b - a.
enum class Claim {
  kHigher,  //!< b is higher than a
  kLower,   //!< b is lower than a
  kSlight,  //!< no practical difference: within +-band of a's mean
};

//! agrees / disagrees / unresolved, from the 95 % interval of the paired differences.
std::string TrendVerdict(const SampleStats& d, Claim claim, double base_mean, double band) {
  if (d.n < 2 || !std::isfinite(d.half_width)) return "-";
  if (claim == Claim::kSlight) {
    const double b = band * std::abs(base_mean);
    if (d.low() >= -b && d.high() <= b) return "agrees";
    if (d.low() > b || d.high() < -b) return "disagrees";
    return "unresolved";
  }
  const bool up = d.low() > 0.0, down = d.high() < 0.0;
  if (!up && !down) return "unresolved";
  return (up == (claim == Claim::kHigher)) ? "agrees" : "disagrees";
}

std::string Bold(const std::string& verdict) {
  if (verdict == "agrees" || verdict == "disagrees") return "**" + verdict + "**";
  return verdict;
}

std::string Plural(int n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string JoinNumbers(const std::vector<double>& v, int dec) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k)
    s += (k ? ", " : "") + (std::isfinite(v[k]) ? Fixed(v[k], dec) : "?");
  return s;
}

std::string EscapeCell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else
      out += c;
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// The page

//! One verdict of the summary.
struct SummaryLine {
  std::string section;
  std::string claim;
  std::string thesis;
  std::vector<std::string> verdicts;  //!< per column
  bool summarize = true;              //!< listed in the summary
};

class Page {
 public:
  Page(const Results& r, const ReproduceOptions& o) : r_(r), o_(o) {
    columns_.push_back({Variant::kThesisSeeds, "thesis"});
    for (const std::string& e : o.engines) columns_.push_back({Variant::kPcg64, e});
  }

  std::string ColumnName(const Column& c) const {
    if (c.variant == Variant::kThesisSeeds) {
      return "pmbc, thesis's seeds (QB, thesis engine)";
    }
    return "pmbc, " + std::to_string(o_.seeds) + " PCG64 seeds, " + c.engine + " engine";
  }
  //! The column in a sentence: "the thesis's seeds" or "50 PCG64 seeds (thesis engine)".
  std::string Phrase(const Column& c) const {
    if (c.variant == Variant::kThesisSeeds) return "the thesis's seeds";
    return std::to_string(o_.seeds) + " PCG64 seeds (" + c.engine + " engine)";
  }
  std::string ShortName(const Column& c) const {
    return c.variant == Variant::kThesisSeeds ? "QB seeds" : "PCG64, " + c.engine + " engine";
  }
  const std::vector<Column>& columns() const { return columns_; }
  const Results& results() const { return r_; }
  const std::vector<SummaryLine>& summary() const { return summary_; }
  //! One level comparison: its section, label and verdict per column.
  struct LevelLine {
    std::string section;
    std::string label;
    std::vector<std::string> verdicts;
  };
  const std::vector<LevelLine>& levels() const { return levels_; }
  //! The level verdict of `label` in `section` for column `col` ("" when absent).
  std::string LevelOf(const std::string& section, const std::string& label, std::size_t col) const {
    for (const LevelLine& l : levels_) {
      if (l.section == section && l.label == label) return l.verdicts[col];
    }
    return "";
  }

  //! One row of a level table.
  struct Level {
    std::string label;
    std::vector<double> thesis;  //!< the thesis's runs (NaN: unreadable)
    Side side;
    std::int64_t seed = -1;   //!< only this seed (in every column)
    std::string thesis_text;  //!< "" = the values joined
    bool summarize = true;    //!< count it in the summary
  };

  std::string LevelTable(const std::string& section, const std::vector<Level>& rows) {
    std::ostringstream os;
    os << "| | thesis | thesis mean |";
    for (const Column& c : columns_) os << " " << ShortName(c) << " |";
    os << "\n|---|---|---:|";
    for (std::size_t k = 0; k < columns_.size(); ++k) os << "---|";
    os << "\n";
    for (const Level& l : rows) {
      const int dec = Decimals(l.side.measure);
      const std::vector<double> fin = Finite(l.thesis);
      os << "| " << l.label << " | "
         << (l.thesis_text.empty() ? JoinNumbers(l.thesis, dec) : l.thesis_text) << " | "
         << (fin.empty() ? "-"
                         : Fixed(Mean(fin), dec) +
                               (fin.size() > 1 ? " (" + std::to_string(fin.size()) + ")" : ""))
         << " |";
      LevelLine line{section, l.label, {}};
      for (const Column& c : columns_) {
        const SampleStats s = StatsOf(r_.Values(c, l.side, l.seed));
        const std::string v = l.thesis.empty() ? "" : LevelVerdict(l.thesis, s);
        os << " " << MeanCi(s, dec) << (v.empty() ? "" : "<br>" + v) << " |";
        line.verdicts.push_back(v.substr(0, v.find(" (")));
      }
      if (l.summarize) levels_.push_back(line);
      os << "\n";
    }
    return os.str();
  }

  //! One row of a trend table: b - a (paired by seed).
  struct Trend {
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

  std::string TrendTable(const std::string& section, const std::vector<Trend>& rows) {
    std::ostringstream os;
    os << "| claim (b - a) | thesis |";
    for (const Column& c : columns_) os << " " << ShortName(c) << " |";
    os << "\n|---|---:|";
    for (std::size_t k = 0; k < columns_.size(); ++k) os << "---|";
    os << "\n";
    for (const Trend& t : rows) {
      const int dec = t.percent ? 1 : Decimals(t.a.measure);
      const std::string unit = t.percent ? " %" : "";
      const std::string thesis =
          t.thesis_text.empty() ? Signed(t.thesis, dec) + unit : t.thesis_text;
      os << "| " << EscapeCell(t.claim) << " | " << thesis << " |";
      SummaryLine line{section, t.claim, thesis, {}, t.summarize};
      for (const Column& c : columns_) {
        SeedValues a = r_.Values(c, t.a), b = r_.Values(c, t.b);
        if (c.variant == Variant::kThesisSeeds) {
          a = Restrict(a, t.qb_seeds);
          b = Restrict(b, t.qb_seeds);
        }
        const SampleStats d = StatsOf(Paired(a, b));
        const double base = StatsOf(a).mean;
        const double scale = t.percent ? 100.0 / base : 1.0;
        const std::string v = TrendVerdict(d, t.direction, base, t.band);
        os << " " << DiffCi(d, dec, scale, unit) << "<br>" << Bold(v) << " |";
        line.verdicts.push_back(v);
      }
      os << "\n";
      summary_.push_back(line);
    }
    return os.str();
  }

  //! Seeds that lose control (true effluent outside set point +- 1 for more than 600 s).
  std::string LostTable(const std::vector<std::pair<std::string, Side>>& rows) const {
    std::ostringstream os;
    os << "| | ";
    for (const Column& c : columns_) os << ShortName(c) << " | ";
    os << "\n|---|";
    for (std::size_t k = 0; k < columns_.size(); ++k) os << "---:|";
    os << "\n";
    for (const auto& [label, side] : rows) {
      os << "| " << label << " |";
      for (const Column& c : columns_) {
        const auto [lost, n] = r_.LostControl(c, side);
        os << " " << lost << " of " << n << " |";
      }
      os << "\n";
    }
    return os.str();
  }

  //! A table of one measure's mean (interval) per row and column.
  std::string MeasureTable(const std::vector<std::pair<std::string, Side>>& rows) const {
    std::ostringstream os;
    os << "| | ";
    for (const Column& c : columns_) os << ShortName(c) << " | ";
    os << "\n|---|";
    for (std::size_t k = 0; k < columns_.size(); ++k) os << "---|";
    os << "\n";
    for (const auto& [label, side] : rows) {
      os << "| " << label << " |";
      for (const Column& c : columns_)
        os << " " << MeanCi(StatsOf(r_.Values(c, side)), Decimals(side.measure)) << " |";
      os << "\n";
    }
    return os.str();
  }

  //! "k of n" seeds where `measure` < threshold (> with `above`), per column.
  std::string CountCells(const Side& side, double threshold, bool above = false) const {
    std::ostringstream os;
    for (const Column& c : columns_) {
      const auto [k, n] = r_.Count(c, side, threshold, above);
      os << " " << k << " of " << n << " |";
    }
    return os.str();
  }

  //! The verdict of the summary line with this claim, for column `col`.
  std::string VerdictOf(const std::string& claim, std::size_t col) const {
    for (const SummaryLine& l : summary_) {
      if (l.claim == claim) return l.verdicts[col];
    }
    return "-";
  }

  //! The column index of the PCG64 engine `e`, or of the thesis seeds when absent.
  std::size_t ColumnOf(Variant v, const std::string& e) const {
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      if (columns_[k].variant == v && (v == Variant::kThesisSeeds || columns_[k].engine == e))
        return k;
    }
    return 0;
  }
  //! The main column: PCG64 with the thesis engine (the reading of the listing, many seeds).
  std::size_t MainColumn() const { return ColumnOf(Variant::kPcg64, "thesis"); }

  SampleStats Stats(const Column& c, const Side& s) const { return StatsOf(r_.Values(c, s)); }
  SampleStats PairedStats(const Column& c, const Side& a, const Side& b) const {
    return StatsOf(Paired(r_.Values(c, a), r_.Values(c, b)));
  }

 private:
  const Results& r_;
  const ReproduceOptions& o_;
  std::vector<Column> columns_;
  std::vector<SummaryLine> summary_;
  std::vector<LevelLine> levels_;
};

using Level = Page::Level;
using Trend = Page::Trend;

Level FromThesis(const std::string& id, const std::string& label, Select select = {}) {
  const ThesisValue& v = FindThesisValue(id);
  Level l;
  l.label = label;
  l.thesis = v.values;
  l.side = {v.study, select.empty() ? v.select : select, v.measure};
  l.seed = v.seed;
  l.thesis_text = v.printed.find('^') != std::string::npos ? v.printed : "";
  return l;
}

const std::vector<double>& TV(const std::string& id) { return FindThesisValue(id).values; }
double TV1(const std::string& id) { return TV(id).at(0); }

//! Mean of the thesis's paired differences b - a (position by position, NaN pairs left out).
double ThesisPaired(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) {
    if (std::isfinite(a[k]) && std::isfinite(b[k])) d.push_back(b[k] - a[k]);
  }
  return Mean(d);
}

Side S(const std::string& study, Select sel, const std::string& measure) {
  return {study, std::move(sel), measure};
}

// A thesis claim's kind from the thesis's own change b - a: within +-5 % of a's level it is
// "slight", else its direction.
Claim ThesisClaim(double change, double base) {
  if (std::abs(change) <= kSlightBand * std::abs(base)) return Claim::kSlight;
  return change > 0 ? Claim::kHigher : Claim::kLower;
}

std::string ClaimWords(Claim c, double band) {
  switch (c) {
    case Claim::kHigher:
      return "b higher";
    case Claim::kLower:
      return "b lower";
    case Claim::kSlight:
      return "within +-" + Fixed(100 * band, 0) + " %";
  }
  return "";
}

std::vector<double> Concat(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> v = a;
  v.insert(v.end(), b.begin(), b.end());
  return v;
}

//! A trend whose claim follows the thesis's own paired change (ThesisClaim).
Trend ThesisTrend(const std::string& claim,
                  Side a,
                  Side b,
                  const std::vector<double>& thesis_a,
                  const std::vector<double>& thesis_b,
                  const std::string& pairs_note = "") {
  Trend t;
  t.a = std::move(a);
  t.b = std::move(b);
  t.thesis = ThesisPaired(thesis_a, thesis_b);
  t.direction = ThesisClaim(t.thesis, Mean(thesis_a));
  t.claim = claim + " [" + ClaimWords(t.direction, kSlightBand) + "]";
  const int dec = Decimals(t.a.measure);
  t.thesis_text = Signed(t.thesis, dec) + (pairs_note.empty() ? "" : " " + pairs_note);
  return t;
}

std::string Verdicts(const Page& p, const std::string& claim) {
  std::string s;
  for (std::size_t k = 0; k < p.columns().size(); ++k) {
    s += (k ? "; " : "") + p.ShortName(p.columns()[k]) + ": " + p.VerdictOf(claim, k);
  }
  return s;
}

// --- Table 6.4 -------------------------------------------------------------------------

std::string Table64(Page& p) {
  const std::string t = "table-6-4", rd = "table-6-4-readings", m = "iae_0_1700";
  auto row = [&](const std::string& key) {
    return Concat(TV("t6.4/" + key + "/+"), TV("t6.4/" + key + "/-"));
  };
  std::ostringstream os;
  os << "## Table 6.4: modelling and calibration errors (step upsets)\n\n"
     << "**The thesis** (6.5, Table 6.4): the base-case controller on the step upsets of 6.2 with "
        "errors added one after the other: the real titrant 0.1093 M and the real mixers 0.0221 L "
        "against the model's 0.1 M and 0.02 L, then a bias of +-0.67 on the effluent pH the "
        "controller reads, then a flow-meter bias of +-0.095 L/min (the table says the base flow "
        "meter, the text the wastewater flow meter). Three runs per column (\"3 different random "
        "number seeds\", not named). The average IAE \"for the time interval of 0 through 1700 "
        "seconds\" rises from 586.1 with no errors to 609.6 with every error, + and -: \"only a 4 "
        "% decrease in controller performance\"; \"reasonable calibration and modeling errors are "
        "inconsequential\", and \"there are no visual differences between the controller effluent "
        "pH responses with or without the errors\".\n\n"
     << "**pmbc**: `studies/table-6-4.toml` (each row a case) and "
        "`studies/table-6-4-readings.toml` (each error alone; other readings of the bias). The IAE "
        "is `iae_0_1700`, the text's window 0-1700 s; it counts the first 200 s, which the "
        "listing's own `iae` (200 s to the end) leaves out.\n\n"
     << "**The thesis's columns are six different runs.** Rows 1-3 carry no sign-dependent error, "
        "yet their \"+\" and \"-\" columns differ (no errors: 666.3, 625.3, 563.2 against 587.8, "
        "594.8, 479.4): the thesis ran different seeds (or different runs) for the two columns, so "
        "its \"+\" and \"-\" cannot be paired with each other. Down a column the numbers move "
        "together (666.3 -> 655.1 -> 675.1), as if each column kept its three seeds from row to "
        "row: the thesis's changes below pair them so, position by position. pmbc runs every row "
        "on the same seeds, so its rows 1-3 are one set of runs for both signs.\n\n";

  os << "### Level\n\n"
     << p.LevelTable("Table 6.4",
                     {
                         {"no errors",
                          row("none"),
                          S(t, {{"case", "none"}}, m),
                          -1,
                          "666.3, 625.3, 563.2 / 587.8, 594.8, 479.4"},
                         {"+ base concentration",
                          row("base"),
                          S(t, {{"case", "base"}}, m),
                          -1,
                          "655.1, 620.9, 572.9 / 597.7, 590.4, 475.7"},
                         {"+ mixer volume",
                          row("volume"),
                          S(t, {{"case", "volume"}}, m),
                          -1,
                          "675.1, 634.6, 573.3 / 606.2, 587.3, 480.3"},
                         {"+ pH bias +0.67 (\"+\")",
                          TV("t6.4/ph-bias/+"),
                          S(t, {{"case", "ph-bias-plus"}}, m),
                          -1,
                          "631.0, 577.9, 50?.1"},
                         {"+ pH bias -0.67 (\"-\")",
                          TV("t6.4/ph-bias/-"),
                          S(t, {{"case", "ph-bias-minus"}}, m),
                          -1,
                          ""},
                         {"+ base-meter bias +0.095 (\"+\"; the table's meter)",
                          TV("t6.4/flow-bias/+"),
                          S(t, {{"case", "flow-bias-plus"}}, m),
                          -1,
                          ""},
                         {"+ base-meter bias -0.095 (\"-\")",
                          TV("t6.4/flow-bias/-"),
                          S(t, {{"case", "flow-bias-minus"}}, m),
                          -1,
                          ""},
                         {"+ wastewater-meter bias +0.095 (\"+\"; the text's meter)",
                          TV("t6.4/flow-bias/+"),
                          S(t, {{"case", "af-bias-plus"}}, m),
                          -1,
                          "",
                          false},
                         {"+ wastewater-meter bias -0.095 (\"-\")",
                          TV("t6.4/flow-bias/-"),
                          S(t, {{"case", "af-bias-minus"}}, m),
                          -1,
                          "",
                          false},
                         {"every error, + and - (base meter): the text's 609.6",
                          row("flow-bias"),
                          S(t, {{"case", "flow-bias-plus|flow-bias-minus"}}, m),
                          -1,
                          "609.6 (mean of 6)"},
                         {"every error, + and - (wastewater meter)",
                          row("flow-bias"),
                          S(t, {{"case", "af-bias-plus|af-bias-minus"}}, m),
                          -1,
                          "609.6 (mean of 6)",
                          false},
                     })
     << "\n";

  os << "### Trends\n\n"
     << "\"Every error\" is the mean of the \"+\" and \"-\" runs of the last row on each seed, "
        "against no errors (the text's 609.6 / 586.1 = +4.0 %), as a percentage of the no-error "
        "mean; the claim tested is the text's \"inconsequential\": within +-10 %. Each row's own "
        "step is tested against what the thesis's columns show for it (their paired change, both "
        "columns: a change within +-5 % is \"slight\", a larger one a direction). The second "
        "window, `iae` (200 s to the end), shows what the first 200 s contribute.\n\n";
  Trend every;
  every.claim = "every error against none, % of none (base meter) [within +-10 %]";
  every.a = S(t, {{"case", "none"}}, m);
  every.b = S(t, {{"case", "flow-bias-plus|flow-bias-minus"}}, m);
  every.thesis = 100.0 * (TV1("s6.5/mean-errors") / TV1("s6.5/mean-none") - 1.0);
  every.direction = Claim::kSlight;
  every.band = kInconsequentialBand;
  every.percent = true;
  Trend every_text = every;
  every_text.claim = "every error against none, % of none (wastewater meter) [within +-10 %]";
  every_text.b = S(t, {{"case", "af-bias-plus|af-bias-minus"}}, m);
  const std::string iae = "iae";
  std::vector<Trend> rows = {
      every,
      every_text,
      ThesisTrend("+ base concentration - none",
                  S(t, {{"case", "none"}}, m),
                  S(t, {{"case", "base"}}, m),
                  row("none"),
                  row("base"),
                  "(6 pairs)"),
      ThesisTrend("+ base concentration - none, iae 200-1800 s",
                  S(t, {{"case", "none"}}, iae),
                  S(t, {{"case", "base"}}, iae),
                  row("none"),
                  row("base"),
                  "(0-1700 s)"),
      ThesisTrend("+ mixer volume - base concentration",
                  S(t, {{"case", "base"}}, m),
                  S(t, {{"case", "volume"}}, m),
                  row("base"),
                  row("volume"),
                  "(6 pairs)"),
      ThesisTrend("+ pH bias +0.67 - mixer volume",
                  S(t, {{"case", "volume"}}, m),
                  S(t, {{"case", "ph-bias-plus"}}, m),
                  TV("t6.4/volume/+"),
                  TV("t6.4/ph-bias/+"),
                  "(\"+\", 2 pairs)"),
      ThesisTrend("+ pH bias -0.67 - mixer volume",
                  S(t, {{"case", "volume"}}, m),
                  S(t, {{"case", "ph-bias-minus"}}, m),
                  TV("t6.4/volume/-"),
                  TV("t6.4/ph-bias/-"),
                  "(\"-\", 3 pairs)"),
      ThesisTrend("+ base-meter bias +0.095 - pH bias +0.67",
                  S(t, {{"case", "ph-bias-plus"}}, m),
                  S(t, {{"case", "flow-bias-plus"}}, m),
                  TV("t6.4/ph-bias/+"),
                  TV("t6.4/flow-bias/+"),
                  "(\"+\", 2 pairs)"),
      ThesisTrend("+ base-meter bias -0.095 - pH bias -0.67",
                  S(t, {{"case", "ph-bias-minus"}}, m),
                  S(t, {{"case", "flow-bias-minus"}}, m),
                  TV("t6.4/ph-bias/-"),
                  TV("t6.4/flow-bias/-"),
                  "(\"-\", 3 pairs)"),
      ThesisTrend("+ wastewater-meter bias +0.095 - pH bias +0.67",
                  S(t, {{"case", "ph-bias-plus"}}, m),
                  S(t, {{"case", "af-bias-plus"}}, m),
                  TV("t6.4/ph-bias/+"),
                  TV("t6.4/flow-bias/+"),
                  "(\"+\", 2 pairs)"),
      ThesisTrend("+ wastewater-meter bias -0.095 - pH bias -0.67",
                  S(t, {{"case", "ph-bias-minus"}}, m),
                  S(t, {{"case", "af-bias-minus"}}, m),
                  TV("t6.4/ph-bias/-"),
                  TV("t6.4/flow-bias/-"),
                  "(\"-\", 3 pairs)"),
  };
  rows[3].summarize = false;
  // Once pmbc has lost the step (rows 4 and 5, below), a row's step compares broken runs:
  // shown, not counted in the summary.
  const std::size_t main = p.MainColumn();
  const Column& mc = p.columns()[main];
  const bool lost_rows_4_5 =
      p.results().LostControl(mc, S(t, {{"case", "ph-bias-plus"}}, m)).first > 0 ||
      p.results().LostControl(mc, S(t, {{"case", "ph-bias-minus"}}, m)).first > 0;
  if (lost_rows_4_5) {
    for (std::size_t k = 5; k < rows.size(); ++k) {
      rows[k].summarize = false;
      rows[k].claim += " (not in the summary: pmbc has lost control here)";
    }
  }
  os << p.TrendTable("Table 6.4", rows) << "\n";

  const SampleStats every_pct = p.PairedStats(mc, every.a, every.b);
  const double none_mean = p.Stats(mc, every.a).mean;
  os << "In pmbc's reading of the listing (" << p.ShortName(mc) << ") every error costs "
     << DiffCi(every_pct, 0, 100.0 / none_mean, " %")
     << " of the no-error IAE, against the thesis's +4 %: "
     << (p.VerdictOf(every.claim, main) == "agrees"
             ? "the thesis's conclusion holds."
             : "**the thesis's \"inconsequential\" does not hold**.")
     << "\n\n";

  os << "### Does the controller keep control?\n\n"
     << "Seeds whose true effluent pH is outside set point +- 1 for more than "
     << Fixed(kLostControlOutsideS, 0)
     << " s of the 1800 s (\"loses control\"; the base case spends about 100-200 s outside after "
        "its two upsets):\n\n"
     << p.LostTable(
            {{"no errors", S(t, {{"case", "none"}}, m)},
             {"+ base concentration", S(t, {{"case", "base"}}, m)},
             {"+ mixer volume", S(t, {{"case", "volume"}}, m)},
             {"+ pH bias +0.67", S(t, {{"case", "ph-bias-plus"}}, m)},
             {"+ pH bias -0.67", S(t, {{"case", "ph-bias-minus"}}, m)},
             {"+ base-meter bias +0.095", S(t, {{"case", "flow-bias-plus"}}, m)},
             {"+ base-meter bias -0.095", S(t, {{"case", "flow-bias-minus"}}, m)},
             {"+ wastewater-meter bias +0.095", S(t, {{"case", "af-bias-plus"}}, m)},
             {"+ wastewater-meter bias -0.095", S(t, {{"case", "af-bias-minus"}}, m)},
             {"alone: base concentration", S(rd, {{"case", "alone-base"}}, m)},
             {"alone: mixer volume", S(rd, {{"case", "alone-volume"}}, m)},
             {"alone: pH bias +0.67", S(rd, {{"case", "alone-ph-bias-plus"}}, m)},
             {"alone: pH bias -0.67", S(rd, {{"case", "alone-ph-bias-minus"}}, m)},
             {"alone: base-meter bias +0.095", S(rd, {{"case", "alone-bf-bias-plus"}}, m)},
             {"alone: base-meter bias -0.095", S(rd, {{"case", "alone-bf-bias-minus"}}, m)},
             {"alone: wastewater-meter bias +0.095", S(rd, {{"case", "alone-af-bias-plus"}}, m)},
             {"alone: wastewater-meter bias -0.095", S(rd, {{"case", "alone-af-bias-minus"}}, m)}})
     << "\n";

  os << "**How pmbc's controller loses the step.** With +0.67 in the effluent reading, AdaptPar "
        "fits the fictitious acid to an effluent point that is 0.67 pH off the base CalBase says "
        "is there; at the 400 s upset it returns a negative Af (or ends on its bound dGf = 0), "
        "SSINV's base flow for it is negative and is clipped to 0 L/min, and since the listing's "
        "trigger compares SSINV's result *before* clipping with the set point in force (SPEC 1.7), "
        "the change of set point stays above 0.01 L/min at every instant and the model is not "
        "fitted again while the base stays off. Traced run by run on the thesis's four seeds: with "
        "-0.67 the 400 s upset is survived; after the 1200 s upset all three points lie low on the "
        "curve and the fits end on their bound dGf = 0 (a strong acid), which leaves the base near "
        "zero and the effluent near pH 2.5-3 to the end (as 6.8 describes for its bad weights). A "
        "bias on the base flow meter makes CalBase's base estimates 8.6 % wrong and loses control "
        "within the first seconds. The counts (seeds in which the model's Af went below zero; "
        "seeds with a fit on the bound dGf = 0; time with the base set point at 0 L/min):\n\n";
  {
    std::vector<std::pair<std::string, Side>> cases = {
        {"no errors", S(t, {{"case", "none"}}, "af_fict_min")},
        {"+ pH bias +0.67", S(t, {{"case", "ph-bias-plus"}}, "af_fict_min")},
        {"+ pH bias -0.67", S(t, {{"case", "ph-bias-minus"}}, "af_fict_min")},
        {"+ base-meter bias +0.095", S(t, {{"case", "flow-bias-plus"}}, "af_fict_min")},
        {"+ base-meter bias -0.095", S(t, {{"case", "flow-bias-minus"}}, "af_fict_min")},
        {"alone: pH bias +0.67", S(rd, {{"case", "alone-ph-bias-plus"}}, "af_fict_min")},
        {"alone: pH bias -0.67", S(rd, {{"case", "alone-ph-bias-minus"}}, "af_fict_min")},
        {"alone: base-meter bias +0.095", S(rd, {{"case", "alone-bf-bias-plus"}}, "af_fict_min")},
        {"alone: base-meter bias -0.095", S(rd, {{"case", "alone-bf-bias-minus"}}, "af_fict_min")}};
    os << "| | ";
    for (const Column& c : p.columns()) os << "Af < 0, " << p.ShortName(c) << " | ";
    for (const Column& c : p.columns()) os << "dGf = 0, " << p.ShortName(c) << " | ";
    for (const Column& c : p.columns()) os << "set point 0 [s], " << p.ShortName(c) << " | ";
    os << "\n|---|";
    for (std::size_t k = 0; k < 3 * p.columns().size(); ++k) os << "---:|";
    os << "\n";
    for (const auto& [label, side] : cases) {
      Side bound = side, zero = side;
      bound.measure = "fits_on_bound";
      zero.measure = "time_setpoint_zero_s";
      os << "| " << label << " |" << p.CountCells(side, 0.0) << p.CountCells(bound, 0.5, true);
      for (const Column& c : p.columns()) os << " " << MeanCi(p.Stats(c, zero), 0) << " |";
      os << "\n";
    }
  }
  os << "\n";

  os << "### Other readings of the bias\n\n"
     << "The thesis says only that \"the effluent pH value read by the controller had a continuous "
        "bias of 0.67 pH units added (or subtracted ...) to the measurable value\". pmbc adds it "
        "to the effluent reading wherever the listing uses it (the GMC law, the trigger, the IAE "
        "and, filtered, AdaptPar). Other readings (`studies/table-6-4-readings.toml`):\n\n"
     << "- *control law only* (`instruments.ph_bias_scope = \"control-law\"`): the bias is in the "
        "unfiltered reading of the GMC law, the trigger and the IAE, not in the filtered readings "
        "AdaptPar fits. The model stays right, but the GMC law has no integral left to remove the "
        "offset (trigger 1 zeroes it at every steady instant), so the reading can stay off the set "
        "point by up to bias / K1 = 0.54 and the IAE grows (below);\n"
     << "- *all three probes* biased alike (one calibration shared by the probes): the fit sees a "
        "consistent shift;\n"
     << "- *the IAE of the unbiased reading* (the bias only in what the controller reads, the "
        "thesis's IAE of the true reading): a controller that held the biased reading at 7 would "
        "leave the true pH 0.67 off, adding 0.67 x 1700 s = 1139 pH s to the 0-1700 s IAE, twice "
        "the thesis's whole figure; so the thesis's IAE must be of the biased reading, as pmbc's "
        "is;\n"
     << "- *the sign convention* (the thesis's \"+\" being pmbc's \"-\"): the level table shows "
        "both signs; pmbc's two signs are alike in kind (both lose control), so swapping them does "
        "not bring the thesis's numbers back.\n\n";
  bool any_reading_holds = false;
  {
    auto pct = [&](const std::string& label, const std::string& study, const std::string& cases) {
      Trend tr;
      tr.claim = label;
      tr.a = S(t, {{"case", "none"}}, m);
      tr.b = S(study, {{"case", cases}}, m);
      tr.thesis = every.thesis;
      tr.direction = Claim::kSlight;
      tr.band = kInconsequentialBand;
      tr.percent = true;
      tr.summarize = false;
      return tr;
    };
    const std::vector<Trend> readings = {
        pct("as shipped, base meter", t, "flow-bias-plus|flow-bias-minus"),
        pct("as shipped, wastewater meter", t, "af-bias-plus|af-bias-minus"),
        pct("control law only, base meter",
            rd,
            "flow-bias-plus-control-law|flow-bias-minus-control-law"),
        pct("control law only, wastewater meter",
            rd,
            "af-bias-plus-control-law|af-bias-minus-control-law"),
        pct("all three probes, wastewater meter",
            rd,
            "af-bias-plus-all-probes|af-bias-minus-all-probes"),
        pct("pH bias alone (+ and -)", rd, "alone-ph-bias-plus|alone-ph-bias-minus"),
        pct("wastewater-meter bias alone (+ and -)", rd, "alone-af-bias-plus|alone-af-bias-minus"),
        pct("base concentration alone", rd, "alone-base"),
        pct("mixer volume alone", rd, "alone-volume")};
    os << "Every error (+ and -) against no errors, % of the no-error IAE, under each reading "
          "[within +-10 %]:\n\n"
       << p.TrendTable("Table 6.4 readings", readings) << "\n";
    for (std::size_t k = 2; k < 5; ++k)
      any_reading_holds |= p.VerdictOf(readings[k].claim, main) == "agrees";
    os << p.LostTable(
              {{"control law only: pH bias +0.67",
                S(rd, {{"case", "ph-bias-plus-control-law"}}, m)},
               {"control law only: pH bias -0.67",
                S(rd, {{"case", "ph-bias-minus-control-law"}}, m)},
               {"control law only: + wastewater meter +0.095",
                S(rd, {{"case", "af-bias-plus-control-law"}}, m)},
               {"control law only: + wastewater meter -0.095",
                S(rd, {{"case", "af-bias-minus-control-law"}}, m)},
               {"control law only: + base meter +0.095",
                S(rd, {{"case", "flow-bias-plus-control-law"}}, m)},
               {"control law only: + base meter -0.095",
                S(rd, {{"case", "flow-bias-minus-control-law"}}, m)},
               {"all probes: pH bias +0.67", S(rd, {{"case", "ph-bias-plus-all-probes"}}, m)},
               {"all probes: pH bias -0.67", S(rd, {{"case", "ph-bias-minus-all-probes"}}, m)}})
       << "\n";
  }
  const std::string none_level = p.LevelOf("Table 6.4", "no errors", main);
  int lost_4_5 = 0, runs_4_5 = 0;
  for (const char* c : {"ph-bias-plus",
                        "ph-bias-minus",
                        "flow-bias-plus",
                        "flow-bias-minus",
                        "af-bias-plus",
                        "af-bias-minus"}) {
    const auto [lost, n] = p.results().LostControl(mc, S(t, {{"case", c}}, m));
    lost_4_5 += lost;
    runs_4_5 += n;
  }
  os << "**Verdict.** The level of the error-free runs "
     << (none_level == "consistent" ? "is the thesis's"
                                    : "differs from the thesis's (" + none_level + ")")
     << "; the errors' cost "
     << (p.VerdictOf(every.claim, main) == "agrees" ? "is the thesis's too" : "is not")
     << ": every error, + and -, raises pmbc's IAE by "
     << DiffCi(every_pct, 0, 100.0 / none_mean, " %") << " over " << p.Phrase(mc)
     << ", against the thesis's +4 %; with the pH bias (rows 4-5) pmbc loses the step in "
     << lost_4_5 << " of " << runs_4_5 << " runs."
     << (any_reading_holds
             ? " One of the other readings of the bias gives the thesis's few per cent (above)."
             : " No reading of the bias tried here gives the thesis's few per cent.")
     << " In pmbc, with the bias in the fit the controller loses the step, with the bias in the "
        "control law only it keeps control but carries a steady offset in the reading, and a bias "
        "on the base flow meter (the table's reading of row 5) breaks the loop in either reading. "
        "What in the thesis could explain it: the bias's reach (not stated), a controller with an "
        "integral that survives re-parameterization (chapter 7 proposes one), a trigger that tests "
        "the clipped set point (the listing tests the unclipped one), or errors smaller than "
        "stated. The first 200 s matter too: the listing's initial state is the steady state for "
        "the model's 0.1 M titrant, so the real 0.1093 M gives a start-up transient that the "
        "0-1700 s window counts and the 200-1800 s window does not (the second base-concentration "
        "row above), while the thesis's rows 1-3 show no such cost.\n\n";
  return os.str();
}

// --- 6.2 and 6.4 -----------------------------------------------------------------------

std::string Section62(Page& p) {
  std::ostringstream os;
  os << "## Section 6.2: the step upsets' levels\n\n"
     << "**The thesis**: after the 400 s upset the effluent \"begins to level at 12.3 pH units\" "
        "(offset 5.3) until the model is re-parameterized; after the 1200 s upset \"at 4.5 pH "
        "units\" (offset 2.5). pmbc: the highest and lowest true effluent pH of the step run "
        "(`studies/section-6-4.toml`, case step), one run's figure against pmbc's 95 % prediction "
        "interval of one run.\n\n"
     << p.LevelTable("6.2",
                     {FromThesis("s6.2/peak", "highest effluent pH (after 400 s)"),
                      FromThesis("s6.2/trough", "lowest effluent pH (after 1200 s)")})
     << "\n";
  const Column& mc = p.columns()[p.MainColumn()];
  const SampleStats peak = p.Stats(mc, S("section-6-4", {{"case", "step"}}, "ph_out_max"));
  const SampleStats trough = p.Stats(mc, S("section-6-4", {{"case", "step"}}, "ph_out_min"));
  os << "**Verdict.** Over " << p.Phrase(mc) << " the effluent peaks at " << MeanCi(peak, 2)
     << " after the 400 s upset (the thesis: 12.3) and falls to " << MeanCi(trough, 2)
     << " after the 1200 s upset (4.5); the run loses control in "
     << p.results().LostControl(mc, S("section-6-4", {{"case", "step"}}, "ph_out_max")).first
     << " of " << peak.n
     << " seeds. The thesis's levels are read off its figure, so a few tenths are within the "
        "reading.\n\n";
  return os.str();
}

std::string Section64(Page& p) {
  const std::string st = "section-6-4";
  std::ostringstream os;
  os << "## Section 6.4: the finishing blender\n\n"
     << "**The thesis** (Figure 6.12; no numbers): a blender of about 100 s residence time after "
        "the effluent damps the pH deviations; \"the effluent blending tank reduced both the total "
        "amount of time that the effluent pH was out of specification and the magnitude of the "
        "excursion\" (also the conclusions, 7.1).\n\n"
     << "**pmbc**: `studies/section-6-4.toml` (the step with a 5.2 L blender, "
        "`scenarios/blender.toml`). The controller still reads mixer 2's effluent, so the effluent "
        "is the step run's; each seed compares the blender's outlet with the effluent of the same "
        "run (b = blender, a = effluent), on the true pH.\n\n";
  auto tr = [&](const std::string& claim,
                const std::string& a,
                const std::string& b,
                Claim c,
                bool sum = true) {
    Trend t;
    t.claim = claim;
    t.a = S(st, {{"case", "blender"}}, a);
    t.b = S(st, {{"case", "blender"}}, b);
    t.direction = c;
    t.thesis_text = c == Claim::kLower ? "lower" : "higher";
    t.summarize = sum;
    return t;
  };
  os << p.MeasureTable(
            {{"effluent: highest pH", S(st, {{"case", "blender"}}, "ph_out_max")},
             {"blender: highest pH", S(st, {{"case", "blender"}}, "blender_ph_max")},
             {"effluent: lowest pH", S(st, {{"case", "blender"}}, "ph_out_min")},
             {"blender: lowest pH", S(st, {{"case", "blender"}}, "blender_ph_min")},
             {"effluent: time outside 7 +- 0.5 [s]",
              S(st, {{"case", "blender"}}, "time_outside_setpoint_0_5_s")},
             {"blender: time outside 7 +- 0.5 [s]",
              S(st, {{"case", "blender"}}, "blender_time_outside_setpoint_0_5_s")},
             {"effluent: time outside 7 +- 1 [s]",
              S(st, {{"case", "blender"}}, "time_outside_setpoint_1_s")},
             {"blender: time outside 7 +- 1 [s]",
              S(st, {{"case", "blender"}}, "blender_time_outside_setpoint_1_s")},
             {"effluent: IAE of the true pH, 200-1800 s", S(st, {{"case", "blender"}}, "iae_true")},
             {"blender: IAE of the true pH, 200-1800 s",
              S(st, {{"case", "blender"}}, "blender_iae_true")}})
     << "\n"
     << p.TrendTable(
            "6.4",
            {tr("blender - effluent: highest pH (the excursion's magnitude)",
                "ph_out_max",
                "blender_ph_max",
                Claim::kLower),
             tr("blender - effluent: lowest pH (the excursion's magnitude)",
                "ph_out_min",
                "blender_ph_min",
                Claim::kHigher),
             tr("blender - effluent: time outside 7 +- 0.5 [s] (time out of specification)",
                "time_outside_setpoint_0_5_s",
                "blender_time_outside_setpoint_0_5_s",
                Claim::kLower),
             tr("blender - effluent: time outside 7 +- 1 [s] (time out of specification)",
                "time_outside_setpoint_1_s",
                "blender_time_outside_setpoint_1_s",
                Claim::kLower),
             tr("blender - effluent: IAE of the true pH (not claimed)",
                "iae_true",
                "blender_iae_true",
                Claim::kLower,
                false)})
     << "\n";
  const std::size_t main = p.MainColumn();
  os << "**Verdict.** The blender cuts the excursions' peaks ("
     << Verdicts(p, "blender - effluent: highest pH (the excursion's magnitude)")
     << ") as the thesis says; the time out of specification goes the other way: a 100 s "
        "first-order lag spreads each excursion over several residence times, so the blender's "
        "outlet stays outside +- 0.5 and +- 1 "
     << (p.VerdictOf("blender - effluent: time outside 7 +- 1 [s] (time out of specification)",
                     main) == "disagrees"
             ? "longer, not shorter"
             : "about as long")
     << " than the effluent it blends. The thesis's claim holds for the magnitude, not for the "
        "time. What could explain it: the thesis judged from Figure 6.12, where the damping is "
        "what the eye sees; a first-order blender trades the height of an excursion for its "
        "length.\n\n";
  return os.str();
}

// --- Table 6.5 -------------------------------------------------------------------------

std::string Table65(Page& p) {
  const std::string st = "table-6-5";
  const std::vector<std::string> splits = {"0.6", "0.7", "0.75", "0.8", "0.85"};
  const std::vector<std::string> names = {"60/40", "70/30", "75/25", "80/20", "85/15"};
  const std::vector<std::int64_t> seeds = {137, 747, 274, 3117};
  auto tv = [&](std::int64_t seed, const std::string& s) {
    return TV1("t6.5/" + std::to_string(seed) + "/" + s);
  };
  auto column = [&](const std::string& s) {
    std::vector<double> v;
    for (std::int64_t seed : seeds) v.push_back(tv(seed, s));
    return v;
  };
  std::ostringstream os;
  os << "## Table 6.5: the base split (ramp upset)\n\n"
     << "**The thesis** (6.6): the base-case controller on the ramp of 6.3 with fixed splits of "
        "the base between the mixers, over seeds 137 (\"the nonstationary process compositions "
        "varied strongly\") and 747, 274, 3117 (\"varied weakly\"); from \"the lowest response "
        "IAE's\" it bounds the split between 60/40 and 80/20, and 6.7 recommends 75/25. In its "
        "table the IAE rises with the split for the three weakly varying seeds (60/40 lowest), "
        "while seed 137 is lowest at 75/25.\n\n"
     << "**pmbc**: `studies/table-6-5.toml`, `iae` (the listing's window; the thesis does not "
        "state one for this table). The ramp is Table 6.3's with the weak acid's end read as 0.041 "
        "(docs/thesis-decisions.md 10).\n\n";
  const Column qb{Variant::kThesisSeeds, "thesis"};
  os << "### Seed by seed: thesis / pmbc (thesis's seeds, QuickBASIC stream)\n\n| seed |";
  for (const std::string& n : names) os << " " << n << " |";
  os << "\n|---|";
  for (std::size_t k = 0; k < names.size(); ++k) os << "---:|";
  os << "\n";
  std::map<std::int64_t, double> pmbc_6040;
  for (std::int64_t seed : seeds) {
    os << "| " << seed << " |";
    for (const std::string& s : splits) {
      const SeedValues v = p.results().Values(qb, S(st, {{"split.fixed", s}}, "iae"), seed);
      const std::string pm = v.empty() ? "-" : Fixed(v.begin()->second, 1);
      if (s == "0.6" && !v.empty()) pmbc_6040[seed] = v.begin()->second;
      os << " " << Fixed(tv(seed, s), 1) << " / " << pm << " |";
    }
    os << "\n";
  }
  os << "\n";
  if (pmbc_6040.size() > 1) {
    const auto hardest =
        std::max_element(pmbc_6040.begin(), pmbc_6040.end(), [](const auto& a, const auto& b) {
          return a.second < b.second;
        });
    os << "The thesis's hardest seed is 137 (its 60/40 IAE 827.9 against 556.7-578.2); pmbc's, "
          "with the same seeds through QuickBASIC's RANDOMIZE and RND, is "
       << hardest->first << " (" << Fixed(hardest->second, 1) << ")"
       << (hardest->first == 137
               ? ", the same."
               : ": the seeds do not give the thesis's disturbances, so the thesis's "
                 "random stream (or its use) was not the one SPEC 1.6 describes.")
       << " Per-seed numbers cannot be compared digit for digit; the means and the paired trends "
          "can.\n\n";
  }
  os << "### Level (mean over seeds)\n\n";
  std::vector<Level> levels;
  for (std::size_t k = 0; k < splits.size(); ++k) {
    levels.push_back(
        {names[k], column(splits[k]), S(st, {{"split.fixed", splits[k]}}, "iae"), -1, ""});
  }
  os << p.LevelTable("Table 6.5", levels) << "\n";
  os << "### Trends (each split against 60/40, paired by seed)\n\n";
  std::vector<Trend> trends;
  for (std::size_t k = 1; k < splits.size(); ++k) {
    trends.push_back(ThesisTrend(names[k] + " - 60/40",
                                 S(st, {{"split.fixed", "0.6"}}, "iae"),
                                 S(st, {{"split.fixed", splits[k]}}, "iae"),
                                 column("0.6"),
                                 column(splits[k]),
                                 "(4 seeds)"));
  }
  {
    const std::vector<std::int64_t> weak = {747, 274, 3117};
    std::vector<double> a, b;
    for (std::int64_t s : weak) {
      a.push_back(tv(s, "0.6"));
      b.push_back(tv(s, "0.85"));
    }
    Trend w =
        ThesisTrend("85/15 - 60/40, weakly varying seeds (QB column: 747, 274, 3117; PCG64: all)",
                    S(st, {{"split.fixed", "0.6"}}, "iae"),
                    S(st, {{"split.fixed", "0.85"}}, "iae"),
                    a,
                    b,
                    "(3 seeds)");
    w.qb_seeds = weak;
    trends.push_back(w);
  }
  os << p.TrendTable("Table 6.5", trends) << "\n";
  os << "Best split by mean IAE: thesis (4 seeds) ";
  {
    double best = 1e300;
    std::string which;
    for (std::size_t k = 0; k < splits.size(); ++k) {
      const double mean = Mean(column(splits[k]));
      if (mean < best) {
        best = mean;
        which = names[k];
      }
    }
    os << which;
  }
  for (const Column& c : p.columns()) {
    double best = 1e300;
    std::string which;
    for (std::size_t k = 0; k < splits.size(); ++k) {
      const double mean = p.Stats(c, S(st, {{"split.fixed", splits[k]}}, "iae")).mean;
      if (mean < best) {
        best = mean;
        which = names[k];
      }
    }
    os << "; " << p.ShortName(c) << " " << which;
  }
  const Column& mc = p.columns()[p.MainColumn()];
  const SampleStats d85 = p.PairedStats(
      mc, S(st, {{"split.fixed", "0.6"}}, "iae"), S(st, {{"split.fixed", "0.85"}}, "iae"));
  const double m60 = p.Stats(mc, S(st, {{"split.fixed", "0.6"}}, "iae")).mean;
  const std::string how = d85.n < 2        ? "cannot be told"
                          : d85.high() < 0 ? "falls slightly as more base goes to mixer 1"
                          : d85.low() > 0  ? "rises with the split"
                                           : "does not change measurably";
  os << ".\n\n"
     << "**Verdict.** The thesis's split trend (IAE rising with the split on the weakly varying "
        "seeds) is "
     << (p.VerdictOf(trends.back().claim, p.MainColumn()) == "agrees" ? "reproduced"
                                                                      : "**not reproduced**")
     << ": over " << p.Phrase(mc) << " the IAE " << how << " (85/15 - 60/40: " << DiffCi(d85, 1)
     << ", " << DiffCi(d85, 1, 100.0 / m60, " %") << " of 60/40's mean). pmbc's level at 60/40 is "
     << Signed(100.0 * (m60 / Mean(column("0.6")) - 1.0), 0)
     << " % against the thesis's mean (its seed 137 alone is 827.9). What in the thesis could "
        "explain it: the ramp's end values (Table 6.3's OCR reads the weak acid's end as 0.01, "
        "pmbc reads 0.041; `ramp_reading`), the split in the controller's own model (pmbc uses the "
        "plant's split in CalBase and AdaptPar, SPEC 1.5; a controller that kept 0.6 while the "
        "plant's split changed would see a model error growing with the split), and the random "
        "stream, whose seeds do not give the thesis's hardest seed.\n\n";
  return os.str();
}

// --- 6.7 -------------------------------------------------------------------------------

std::string Section67(Page& p) {
  const std::string st = "section-6-7";
  std::ostringstream os;
  os << "## Section 6.7: fixed against computed split (ramp upset, and the step)\n\n"
     << "**The thesis**: the split calculator (Appendix G: the base for a midpoint pH of 5.0 "
        "divided by the base for pH 7, clipped to 60/40-80/20, filtered with 0.99 in the text, 0.6 "
        "in the code) against the fixed 60/40: \"no visual differences (and only slight variations "
        "in IAE; 594.8 for the base case controller versus 612.3 for this variable ratio "
        "controller)\"; the split \"seems to add little to control performance\" (7.1).\n\n"
     << "**pmbc**: `studies/section-6-7.toml`, `iae`. The thesis's 594.8 is none of Table 6.5's "
        "60/40 ramp runs (827.9, 556.7, 578.2, 560.2; mean 630.7) but equals Table 6.4's no-error "
        "\"-\" run 2 (a step run): either another ramp run or a number carried over; one run's "
        "figure, it is compared with pmbc's prediction interval of one run.\n\n"
     << p.LevelTable("6.7",
                     {FromThesis("s6.7/fixed", "fixed 60/40"),
                      FromThesis("s6.7/computed", "computed, filter 0.6 (code)"),
                      FromThesis("s6.7/computed",
                                 "computed, filter 0.99 (text)",
                                 {{"case", "computed-filter-0.99"}})})
     << "\n";
  Trend a;
  a.claim = "computed (filter 0.6) - fixed 60/40 [within +-5 %]";
  a.a = S(st, {{"case", "fixed-60-40"}}, "iae");
  a.b = S(st, {{"case", "computed"}}, "iae");
  a.thesis = TV1("s6.7/computed") - TV1("s6.7/fixed");
  a.direction = Claim::kSlight;
  Trend b = a;
  b.claim = "computed (filter 0.99) - fixed 60/40 [within +-5 %]";
  b.b = S(st, {{"case", "computed-filter-0.99"}}, "iae");
  os << p.TrendTable("6.7", {a, b}) << "\n"
     << p.LostTable(
            {{"fixed 60/40", a.a}, {"computed, filter 0.6", a.b}, {"computed, filter 0.99", b.b}})
     << "\n";
  std::ostringstream verdict;
  verdict
      << "**Verdict.** On the ramp the split calculator (the code's filter 0.6) changes the IAE by "
      << DiffCi(p.PairedStats(p.columns()[p.MainColumn()], a.a, a.b),
                1,
                100.0 / p.Stats(p.columns()[p.MainColumn()], a.a).mean,
                " %")
      << " over " << p.Phrase(p.columns()[p.MainColumn()]) << ": "
      << (p.VerdictOf(a.claim, p.MainColumn()) == "agrees" ? "slightly, as the thesis says"
          : p.VerdictOf(a.claim, p.MainColumn()) == "disagrees"
              ? "more than the +-5 % a \"slight\" variation allows"
              : "a few per cent, not resolved against the +-5 % band")
      << "; with the text's slower filter 0.99 (a time constant of about 100 control instants), "
      << DiffCi(p.PairedStats(p.columns()[p.MainColumn()], b.a, b.b),
                1,
                100.0 / p.Stats(p.columns()[p.MainColumn()], b.a).mean,
                " %")
      << " (verdicts, code's filter: " << Verdicts(p, a.claim)
      << "). On the ramp the calculator loses control in "
      << p.results().LostControl(p.columns()[p.MainColumn()], a.b).first << " of "
      << p.results().LostControl(p.columns()[p.MainColumn()], a.b).second << " seeds.";

  // On the step.
  const std::string ss = "section-6-7-step";
  const Column& mc = p.columns()[p.MainColumn()];
  std::vector<double> none = TV("t6.4/none/+");
  for (double x : TV("t6.4/none/-")) none.push_back(x);
  os << "### On the step\n\n"
     << "The thesis compares the two splits only on the ramp; on the step its figures are Table "
        "6.4's no-error runs (fixed 60/40, 0-1700 s: mean 586.1) and Table 6.6's row 1 (the "
        "calculator, target 5.0: 603.1, +2.9 %, window not stated). pmbc: "
        "`studies/section-6-7-step.toml`, with fixed 70/30 to 80/20 as well: the calculator's "
        "split runs to its 0.8 clip before the 400 s upset.\n\n"
     << p.LevelTable("6.7",
                     {{"fixed 60/40 (Table 6.4, no errors; 0-1700 s)",
                       none,
                       S(ss, {{"case", "fixed-60-40"}}, "iae_0_1700"),
                       -1,
                       "586.1 (mean of 6)"},
                      {"computed, filter 0.6 (Table 6.6, row 1)",
                       TV("t6.6/row1"),
                       S(ss, {{"case", "computed"}}, "iae"),
                       -1,
                       ""}})
     << "\n";
  Trend on_step = ThesisTrend("computed (filter 0.6) - fixed 60/40, step",
                              S(ss, {{"case", "fixed-60-40"}}, "iae"),
                              S(ss, {{"case", "computed"}}, "iae"),
                              {TV1("s6.5/mean-none")},
                              TV("t6.6/row1"),
                              "(603.1 - 586.1)");
  os << p.TrendTable("6.7", {on_step}) << "\n"
     << "Seeds that lose control on the step:\n\n"
     << p.LostTable(
            {{"fixed 60/40", S(ss, {{"case", "fixed-60-40"}}, "iae")},
             {"fixed 70/30", S(ss, {{"case", "fixed-70-30"}}, "iae")},
             {"fixed 75/25 (the thesis's recommendation)", S(ss, {{"case", "fixed-75-25"}}, "iae")},
             {"fixed 80/20", S(ss, {{"case", "fixed-80-20"}}, "iae")},
             {"computed, filter 0.6", S(ss, {{"case", "computed"}}, "iae")},
             {"computed, filter 0.99", S(ss, {{"case", "computed-filter-0.99"}}, "iae")}})
     << "\n";
  const auto [l80, n80] = p.results().LostControl(mc, S(ss, {{"case", "fixed-80-20"}}, "iae"));
  const auto [l75, n75] = p.results().LostControl(mc, S(ss, {{"case", "fixed-75-25"}}, "iae"));
  const auto [lc, nc] = p.results().LostControl(mc, S(ss, {{"case", "computed"}}, "iae"));
  const auto [l60, n60] = p.results().LostControl(mc, S(ss, {{"case", "fixed-60-40"}}, "iae"));
  os << verdict.str() << " On the step the calculator loses control in " << lc << " of " << nc
     << " seeds (" << p.ShortName(mc)
     << "), and a fixed 80/20 split, the split the calculator reaches, in " << l80 << " of " << n80
     << "; 75/25, the split the thesis recommends, in " << l75 << " of " << n75 << ", 60/40 in "
     << l60 << " of " << n60
     << ". The loss belongs to the high split on the step, not to the calculator as such: the "
        "thesis's \"inconsequential effect\" of the calculator and its recommendation of 75/25 "
        "rest on the ramp alone.\n\n";
  return os.str();
}

// --- 6.8 -------------------------------------------------------------------------------

std::string Section68(Page& p) {
  const std::string st = "section-6-8";
  const std::string eq = "0.333333/0.333333/0.333333", w25 = "0.25/0.25/0.5", w10 = "0.1/0.4/0.5";
  std::ostringstream os;
  os << "## Section 6.8: weights in the least squares (step upsets)\n\n"
     << "**The thesis** (Figure 6.14, no IAE): with weights 0.1, 0.4, 0.5 the controller \"shows "
        "adequate control over the entire time region\"; with 0.25, 0.25, 0.5 only from 100 to "
        "1200 s: after the 1200 s upset all three pH points lie low on the titration curve, the "
        "model is fitted on insufficient data and the effluent stays about 2.5 pH units off, "
        "recovering slowly.\n\n"
     << "**pmbc**: `studies/section-6-8.toml`, with the fixed 60/40 split of the base case and "
        "with the split calculator (the thesis does not say which split the figure ran; Table "
        "6.6's rows with these weights use the calculator). Windows: `iae` is 1200-1800 s there, "
        "`iae_0_1700` 0-1200 s.\n\n";
  auto side = [&](const std::string& split, const std::string& w, const std::string& m) {
    return S(st, {{"split", split}, {"weights", w}}, m);
  };
  std::vector<std::pair<std::string, Side>> rows;
  for (const std::string& sp : {std::string("0.6"), std::string("computed")}) {
    for (const auto& [w, name] : {std::pair{eq, "0.33 each"},
                                  std::pair{w25, "0.25, 0.25, 0.5"},
                                  std::pair{w10, "0.1, 0.4, 0.5"}}) {
      rows.push_back(
          {std::string(sp == "0.6" ? "fixed 60/40" : "computed split") + ", weights " + name,
           side(sp, w, "iae")});
    }
  }
  os << "IAE after the 1200 s upset (1200-1800 s):\n\n" << p.MeasureTable(rows) << "\n";
  std::vector<std::pair<std::string, Side>> before = rows;
  for (auto& r : before) r.second.measure = "iae_0_1700";
  os << "IAE before it (0-1200 s):\n\n" << p.MeasureTable(before) << "\n";
  std::vector<std::pair<std::string, Side>> trough = rows;
  for (auto& r : trough) r.second.measure = "ph_out_min";
  os << "Lowest true effluent pH (the thesis: about 4.5 with 0.25, 0.25, 0.5):\n\n"
     << p.MeasureTable(trough) << "\n"
     << "Seeds that lose control:\n\n"
     << p.LostTable(rows) << "\n";
  Trend f;
  f.claim = "weights 0.25,0.25,0.5 - 0.1,0.4,0.5, IAE 1200-1800 s, fixed 60/40";
  f.a = side("0.6", w10, "iae");
  f.b = side("0.6", w25, "iae");
  f.direction = Claim::kHigher;
  f.thesis_text = "higher (2.5 pH off)";
  Trend c = f;
  c.claim = "weights 0.25,0.25,0.5 - 0.1,0.4,0.5, IAE 1200-1800 s, computed split";
  c.a = side("computed", w10, "iae");
  c.b = side("computed", w25, "iae");
  os << p.TrendTable("6.8", {f, c}) << "\n";
  const Column& mc = p.columns()[p.MainColumn()];
  const auto [lost10, n10] = p.results().LostControl(mc, side("0.6", w10, "iae"));
  const auto [lostc10, nc10] = p.results().LostControl(mc, side("computed", w10, "iae"));
  const auto [lost25, n25] = p.results().LostControl(mc, side("0.6", w25, "iae"));
  const std::string vf = p.VerdictOf(f.claim, p.MainColumn());
  os << "**Verdict.** With the fixed split, weights 0.1, 0.4, 0.5 keep control in "
     << (n10 - lost10) << " of " << n10 << " seeds (" << p.ShortName(mc)
     << "), and 0.25, 0.25, 0.5 in " << (n25 - lost25) << " of " << n25
     << "; after 1200 s the latter are "
     << (vf == "agrees"      ? "worse, the thesis's ordering"
         : vf == "disagrees" ? "better, against the thesis"
                             : "not measurably worse")
     << " (" << Verdicts(p, f.claim)
     << "). With the split calculator, 0.1, 0.4, 0.5 keep control in " << (nc10 - lostc10) << " of "
     << nc10
     << " seeds: the calculator itself loses the step (Table 6.6, row 1), whatever the weights. "
        "The thesis's 2.5-unit offset after 1200 s appears in pmbc as the seeds whose model is "
        "fitted on the low part of the curve and stays there (the lowest pH in the table of this "
        "section).\n\n";
  return os.str();
}

// --- Table 6.6 -------------------------------------------------------------------------

std::string Table66(Page& p) {
  const std::string st = "table-6-6";
  std::ostringstream os;
  os << "## Table 6.6: tuning, triggers, weights; set points 7 and 5 (step upsets)\n\n"
     << "**The thesis** (6.8-6.9): nine settings of the controller with the split calculator (a "
        "midpoint target), one IAE each (seed and window not stated). At set point 5 the second "
        "trigger (once per steady state) and a larger K2 \"made significant improvements\".\n\n"
     << "**pmbc**: `studies/table-6-6.toml` (`scenarios/table-6-6-row*.toml`), `iae`. A single "
        "thesis figure is compared with pmbc's 95 % prediction interval of one run.\n\n";
  std::vector<Level> levels;
  std::vector<std::pair<std::string, Side>> lost;
  for (int r = 1; r <= 9; ++r) {
    const std::string id = "t6.6/row" + std::to_string(r);
    const ThesisValue& v = FindThesisValue(id);
    const std::string label =
        "row " + std::to_string(r) + ": " + v.what.substr(v.what.find("set point"));
    levels.push_back(FromThesis(id, label));
    lost.push_back({label, levels.back().side});
  }
  os << p.LevelTable("Table 6.6", levels) << "\nSeeds that lose control:\n\n"
     << p.LostTable(lost) << "\n";
  auto tr = [&](int a, int b, const std::string& what) {
    const std::string ia = "t6.6/row" + std::to_string(a), ib = "t6.6/row" + std::to_string(b);
    Trend t =
        ThesisTrend("row " + std::to_string(b) + " - row " + std::to_string(a) + " (" + what + ")",
                    S(st, {{"case", "row" + std::to_string(a)}}, "iae"),
                    S(st, {{"case", "row" + std::to_string(b)}}, "iae"),
                    TV(ia),
                    TV(ib));
    return t;
  };
  std::vector<Trend> trends = {tr(1, 2, "set point 7: target 4.0, weights .25/.25/.5"),
                               tr(1, 3, "set point 7: K2 .04, trigger 2, weights .1/.4/.5"),
                               tr(3, 4, "set point 7: K2 .07 against .04"),
                               tr(5, 6, "set point 5: weights .1/.4/.5 against .33"),
                               tr(6, 7, "set point 5: trigger 2 against 1"),
                               tr(7, 8, "set point 5: K2 .04 against .014"),
                               tr(8, 9, "set point 5: K2 .07 against .04")};
  os << p.TrendTable("Table 6.6", trends) << "\n";
  const Column& mc = p.columns()[p.MainColumn()];
  const auto [lost1, n1] = p.results().LostControl(mc, levels[0].side);
  int sp5_agree = 0, sp5_consistent = 0;
  for (std::size_t k = 4; k < 7; ++k)
    sp5_agree += p.VerdictOf(trends[k].claim, p.MainColumn()) == "agrees";
  for (std::size_t k = 4; k < 9; ++k)
    sp5_consistent += p.LevelOf("Table 6.6", levels[k].label, p.MainColumn()) == "consistent";
  os << "**Verdict.** At set point 5, " << sp5_agree
     << " of the thesis's 3 steps (trigger 2 against 1, then K2 0.04 and 0.07) "
     << (sp5_agree == 1 ? "agrees" : "agree") << " in " << p.ShortName(mc) << ", and "
     << sp5_consistent
     << " of its 5 levels (rows 5-9) are consistent with pmbc's. At set point 7 row 1, the listing "
        "as printed (computed split, target 5.0), loses control in "
     << lost1 << " of " << n1 << " seeds (" << p.ShortName(mc) << ")"
     << (lost1 > 0 ? ", so pmbc's row 1 lies above the thesis's 603.1 and the set-point-7 steps "
                     "measured from it (rows 2 and 3 against row 1) do not show the thesis's rise"
                   : "")
     << ". The thesis's own rows 2-4 (830.1 to 1744.1) lie well above its row 1 and its "
        "fixed-split runs (about 600), as pmbc's do when a run loses control; pmbc's rows 3 and 4 "
        "lose control in "
     << p.results().LostControl(mc, levels[2].side).first << " and "
     << p.results().LostControl(mc, levels[3].side).first << " of " << n1
     << " seeds yet their means sit near the thesis's figures. A seed-dependent loss of control "
        "makes the runs' spread wide, so a single thesis figure is rarely outside pmbc's "
        "prediction interval in these rows. What in the thesis could explain it: SPEC 1.5 notes "
        "that an independent reading of the listing also loses control after the 400 s upset with "
        "the computed split; the thesis's row 1 may not have run the printed calculator (603.1 is "
        "close to its fixed-split runs of Table 6.4). The text's filter 0.99 does not rescue it, "
        "and a fixed 80/20 split loses the step as the calculator does (6.7, on the step): in pmbc "
        "the loss belongs to the high split the calculator runs to.\n\n";
  return os.str();
}

// --- 6.9 -------------------------------------------------------------------------------

std::string Section69(Page& p) {
  const std::string st = "section-6-9";
  std::ostringstream os;
  os << "## Section 6.9: set point 9 (ramp upset)\n\n"
     << "**The thesis**: at set point 9 \"the controller responses showed adequate control with "
        "practically no deviation in the IAE's (882.6 for weighting factors of 0.25, 0.25, 0.5 "
        "versus 889.3 for equal weighting factors of 0.33)\".\n\n"
     << "**pmbc**: `studies/section-6-9.toml`, `iae`.\n\n"
     << p.LevelTable("6.9",
                     {FromThesis("s6.9/equal", "equal weights"),
                      FromThesis("s6.9/weights", "0.25, 0.25, 0.5")})
     << "\n";
  Trend t;
  t.claim = "weights 0.25,0.25,0.5 - equal weights, set point 9 [within +-5 %]";
  t.a = S(st, {{"weights", "0.333333/0.333333/0.333333"}}, "iae");
  t.b = S(st, {{"weights", "0.25/0.25/0.5"}}, "iae");
  t.thesis = TV1("s6.9/weights") - TV1("s6.9/equal");
  t.direction = Claim::kSlight;
  os << p.TrendTable("6.9", {t}) << "\n"
     << p.LostTable({{"equal weights", t.a}, {"0.25, 0.25, 0.5", t.b}}) << "\n"
     << "**Verdict.** The weights change the IAE by "
     << DiffCi(p.PairedStats(p.columns()[p.MainColumn()], t.a, t.b), 2) << " over "
     << p.Phrase(p.columns()[p.MainColumn()]) << ": "
     << (p.VerdictOf(t.claim, p.MainColumn()) == "agrees"
             ? "practically no difference at set point 9, as the thesis says"
             : "more than a slight difference")
     << ". pmbc's fits at set point 9 hardly depend on the weights, where at set point 7 (6.8) "
        "they decide whether the step is kept.\n\n";
  return os.str();
}

// --- The transcription table -------------------------------------------------------------

std::string TranscriptionTable() {
  std::ostringstream os;
  os << "## Appendix: the thesis's numbers as transcribed\n\n"
     << "Every figure above comes from this table (`app/thesis_values.cpp`, checked against SPEC 3 "
        "by `tests/app/reproduction_test.cpp`). \"As printed\" is the OCR's text; `?` marks a "
        "digit the OCR lost.\n\n"
     << "| id | source | what | as printed | values | study | cases | seed | measure |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const ThesisValue& v : ThesisValues()) {
    std::string cases;
    for (const auto& [c, l] : v.select) cases += (cases.empty() ? "" : ", ") + c + " = " + l;
    os << "| `" << v.id << "` | " << v.source << " | " << EscapeCell(v.what) << " | "
       << EscapeCell(v.printed) << " | " << JoinNumbers(v.values, 1) << " | " << v.study << " | "
       << EscapeCell(cases) << " | " << (v.seed >= 0 ? std::to_string(v.seed) : "-") << " | "
       << v.measure << " |\n";
  }
  return os.str() + "\n";
}

// --- Header, summary, headlines ----------------------------------------------------------

double CpuMsPerCase(const Results& r, const Column& c) {
  double sum = 0.0;
  int n = 0;
  for (const std::string& name : ReproductionStudies()) {
    if (!r.Has(name, c.variant)) continue;
    const StudyData& d = r.Get(name, c.variant);
    const auto eng = std::find(d.design.coordinates.begin(), d.design.coordinates.end(), "engine");
    for (std::size_t k = 0; k < d.rows.size(); ++k) {
      if (eng != d.design.coordinates.end() &&
          d.coords[k][static_cast<std::size_t>(eng - d.design.coordinates.begin())] != c.engine) {
        continue;
      }
      const auto it = d.cpu_s.find(d.rows[k].case_id);
      if (it == d.cpu_s.end()) continue;
      sum += it->second;
      ++n;
    }
  }
  return n ? 1000.0 * sum / n : kNaN;
}

std::string JoinSeeds(const std::vector<std::int64_t>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + std::to_string(v[k]);
  return s;
}

std::string Header(const Page& p,
                   const ReproduceOptions& o,
                   const Reproduction& run,
                   const Results& r) {
  std::ostringstream os;
  const std::vector<std::int64_t> qb_seeds = r.Get("table-6-4", Variant::kThesisSeeds).design.seeds;
  os << "# Does the thesis hold up? Its tables reproduced, with their uncertainty\n\n"
     << "<!-- Generated by pmbc reproduce (app/reproduction.cpp); do not edit: rerun the command. "
        "-->\n\n"
     << "Generated by `" << (o.command.empty() ? std::string("pmbc reproduce") : o.command)
     << "` (pmbc " PMBC_VERSION << ") from the shipped studies (`studies/";
  for (std::size_t k = 0; k < ReproductionStudies().size(); ++k) {
    os << (k ? ".toml`, `studies/" : "") << ReproductionStudies()[k];
  }
  os << ".toml`) and the thesis's numbers (`app/thesis_values.cpp`, printed in the appendix). It "
        "ran "
     << run.cases << " closed loops of 1800 s";
  if (run.ran != run.cases) os << " (" << run.ran << " now, the rest stored in `--db-dir`)";
  os << " in " << Fixed(run.wall_s, 0) << " s of wall time with " << Plural(o.jobs, "job", "jobs")
     << "; CPU per run:";
  for (std::size_t k = 0; k < p.columns().size(); ++k) {
    os << (k ? "," : "") << " " << p.ShortName(p.columns()[k]) << " "
       << Fixed(CpuMsPerCase(r, p.columns()[k]), 0) << " ms";
  }
  os << (run.failed
             ? "; " + Plural(run.failed, "case", "cases") + " failed (left out of every figure)"
             : std::string("; no case failed"))
     << ".\n\n";
  if (run.failed) {
    int listed = 0;
    os << "Failed cases:\n\n";
    for (const std::string& name : ReproductionStudies()) {
      for (Variant v : {Variant::kThesisSeeds, Variant::kPcg64}) {
        const StudyData& d = r.Get(name, v);
        for (const ResultRow& row : d.rows) {
          if (row.ok || ++listed > 10) continue;
          os << "- " << d.design.name << " " << row.coordinates << " seed " << row.seed << ": "
             << row.error << "\n";
        }
      }
    }
    if (listed > 10) os << "- ... and " << (listed - 10) << " more\n";
    os << "\n";
  }
  if (std::find(o.engines.begin(), o.engines.end(), "ida") == o.engines.end()) {
    os << "IDA: pending its merge; rerun with `--engines thesis,exact,ida`.\n\n";
  }
  os << "## How to read this page\n\n"
     << "- **thesis**: the thesis's figure, or its runs and their mean; each is transcribed once "
        "(appendix) with its source.\n"
     << "- **QB seeds**: pmbc's thesis engine (PMBC.BAS's explicit Euler and Newton, the listing's "
        "controller) over the thesis's seeds "
     << JoinSeeds(qb_seeds)
     << " with QuickBASIC's RANDOMIZE and RND (SPEC 1.6). Mean and 95 % Student t interval over "
     << qb_seeds.size() << " seeds (t(0.975, 3) = 3.18: wide).\n"
     << "- **PCG64, thesis engine**, **PCG64, exact engine**: the same studies over " << o.seeds
     << " PCG64 seeds (SplitMix64 outputs of master " << o.master
     << ", docs/batch.md), with the thesis engine (the listing's scheme) and the exact engine (the "
        "exact mixer solution with the robust speciation, the accuracy reference). Mean and 95 % t "
        "interval over the seeds. Every setting of a study sees the same draws seed by seed "
        "(common random numbers), so differences between settings are paired.\n"
     << "- **The random stream the thesis ran is not known** (SPEC 1.6; with pmbc's QuickBASIC "
        "stream the thesis's hardest seed of Table 6.5 is not the hardest), so its per-seed "
        "numbers cannot be expected digit for digit: its levels are compared with pmbc's means, "
        "its trends with pmbc's paired differences.\n"
     << "- **Level verdicts** (under each mean): with two or more thesis runs, *consistent* when "
        "Welch's 95 % interval of the difference of the means contains 0, else *pmbc higher* or "
        "*lower*; with one thesis figure, *consistent* when it lies inside pmbc's 95 % prediction "
        "interval of one run (mean +- t sd sqrt(1 + 1/n)). The percentage is pmbc's mean against "
        "the thesis's.\n"
     << "- **Trend verdicts**: b - a paired by seed, mean and 95 % t interval. A claim that b is "
        "higher (or lower) *agrees* when the interval excludes 0 on the thesis's side, *disagrees* "
        "when it excludes 0 on the other, and is *unresolved* otherwise. A claim of no practical "
        "difference (\"slight\", \"practically no deviation\": within +-5 % of a's mean; "
        "\"inconsequential\" errors: within +-10 %) *agrees* when the interval lies inside the "
        "band and *disagrees* when it lies wholly outside. Where the thesis gives only numbers, "
        "the claim is what its numbers show: a change within +-5 % is \"slight\", a larger one a "
        "direction.\n"
     << "- **Loses control**: the true effluent pH is outside set point +- 1 for more than "
     << Fixed(kLostControlOutsideS, 0) << " s of the 1800 s.\n"
     << "- **IAE**: the listing's, the sum of |set point - measured effluent pH| x 1 s over "
        "control instants. Table 6.4's text gives its window, 0-1700 s (`iae_0_1700`); the other "
        "tables and sections state none, so the listing's own, after 200 s to the end (`iae`); 6.8 "
        "sets windows for its claim. `iae_true` is the true effluent's (no noise floor).\n\n";
  os << "## Summary: the thesis's numbers\n\n"
     << "Level verdicts per section (thesis figures consistent with pmbc's / pmbc higher / pmbc "
        "lower; the tables below give each):\n\n| section | figures |";
  for (const Column& c : p.columns()) os << " " << p.ShortName(c) << " |";
  os << "\n|---|---:|";
  for (std::size_t k = 0; k < p.columns().size(); ++k) os << "---|";
  os << "\n";
  std::vector<std::string> sections;
  for (const Page::LevelLine& l : p.levels()) {
    if (std::find(sections.begin(), sections.end(), l.section) == sections.end())
      sections.push_back(l.section);
  }
  for (const std::string& sec : sections) {
    int n = 0;
    for (const Page::LevelLine& l : p.levels()) n += l.section == sec;
    os << "| " << sec << " | " << n << " |";
    for (std::size_t k = 0; k < p.columns().size(); ++k) {
      int c = 0, h = 0, lo = 0;
      for (const Page::LevelLine& l : p.levels()) {
        if (l.section != sec) continue;
        c += l.verdicts[k] == "consistent";
        h += l.verdicts[k] == "pmbc higher";
        lo += l.verdicts[k] == "pmbc lower";
      }
      os << " " << c << " / " << h << " / " << lo << " |";
    }
    os << "\n";
  }
  os << "\n## Summary: the thesis's trends\n\n| section | claim (b - a) | thesis |";
  for (const Column& c : p.columns()) os << " " << p.ShortName(c) << " |";
  os << "\n|---|---|---:|";
  for (std::size_t k = 0; k < p.columns().size(); ++k) os << "---|";
  os << "\n";
  for (const SummaryLine& l : p.summary()) {
    if (!l.summarize) continue;
    os << "| " << l.section << " | " << EscapeCell(l.claim) << " | " << l.thesis << " |";
    for (const std::string& v : l.verdicts) os << " " << Bold(v) << " |";
    os << "\n";
  }
  os << "\nIn all:";
  for (std::size_t k = 0; k < p.columns().size(); ++k) {
    int a = 0, d = 0, u = 0;
    for (const SummaryLine& l : p.summary()) {
      if (!l.summarize) continue;
      const std::string& v = l.verdicts[k];
      if (v == "agrees")
        ++a;
      else if (v == "disagrees")
        ++d;
      else
        ++u;
    }
    os << (k ? ";" : "") << " " << p.ShortName(p.columns()[k]) << " " << a << " agree, " << d
       << " disagree, " << u << " unresolved";
  }
  os << ".\n\n";
  return os.str();
}

//! A bullet of "In short": a section's title and its verdict, up to what could explain it.
std::string InShort(const std::string& section) {
  const std::size_t title = section.find("## ");
  const std::size_t verdict = section.find("**Verdict.** ");
  if (title == std::string::npos || verdict == std::string::npos) return "";
  const std::size_t title_end = section.find('\n', title);
  const std::string name = section.substr(title + 3, title_end - title - 3);
  const std::size_t start = verdict + std::string("**Verdict.** ").size();
  std::size_t end = section.find("\n\n", start);
  for (const char* cut : {" What in the thesis could explain it", " What could explain it"}) {
    end = std::min(end, section.find(cut, start));
  }
  return "- **" + name.substr(0, name.find(':')) + "**: " + section.substr(start, end - start) +
         "\n";
}

std::string LeftOut() {
  return "## What is left out\n\n- The IDA engine (on its own branch): rerun with `--engines "
         "thesis,exact,ida` once it is merged.\n- 6.2's counts of parameterizations (three after "
         "the 400 s upset, four after the 1200 s one) and 6.3's figures (influent pH falls about "
         "0.5, base flow about 17 %; docs/thesis-decisions.md 10 checks them): they are read off "
         "figures, not tables.\n- 6.1 (regulatory control) and the figures' curves: no numbers to "
         "compare.\n- Table 6.5 over 100 seeds is `studies/table-6-5-100-seeds.toml` "
         "(docs/batch.md); this page uses the `--seeds` of the command for every study.\n- Other "
         "readings of the ambiguities named in SPEC (the ramp's end values, the split filter 0.99 "
         "outside 6.7, the text's instrument lags, the correct SSINV denominator) are scenario "
         "options, not run here.\n";
}

}  // namespace

std::string ReproductionPage(const Results& results,
                             const ReproduceOptions& o,
                             const Reproduction& run) {
  Page page(results, o);
  const std::vector<std::string> sections = {Table64(page),
                                             Section62(page),
                                             Section64(page),
                                             Table65(page),
                                             Section67(page),
                                             Section68(page),
                                             Table66(page),
                                             Section69(page)};
  std::string body, in_short = "## In short\n\n";
  for (const std::string& sec : sections) {
    body += sec;
    in_short += InShort(sec);
  }
  // The answers first, then how to read them, the summaries and the tables.
  std::string page_text = Header(page, o, run, results);
  const std::size_t how = page_text.find("## How to read this page");
  page_text.insert(how == std::string::npos ? page_text.size() : how, in_short + "\n");
  page_text += body + LeftOut() + "\n" + TranscriptionTable();
  while (page_text.size() > 1 && page_text.back() == '\n' &&
         page_text[page_text.size() - 2] == '\n')
    page_text.pop_back();
  return page_text;
}

}  // namespace pmbc::app::detail
