// The comparisons the sections compute, and their tables.
#include "reproduction/sections.hpp"

#include <cmath>
#include <sstream>

#include "reproduction/markdown.hpp"
#include "reproduction/thesis_values.hpp"

namespace pmbc::reproduction::detail {

// --- Samples ---------------------------------------------------------------------------

batch::SampleStats StatsOf(const SeedValues& m) {
  std::vector<double> v;
  for (const auto& [s, x] : m) v.push_back(x);
  return batch::Describe(v);
}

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

double MeanOfFinite(const std::vector<double>& v) {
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

double ThesisPaired(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d;
  for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) {
    if (std::isfinite(a[k]) && std::isfinite(b[k])) d.push_back(b[k] - a[k]);
  }
  return MeanOfFinite(d);
}

std::vector<double> Concat(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> v = a;
  v.insert(v.end(), b.begin(), b.end());
  return v;
}

const std::vector<double>& TV(const std::string& id) { return FindThesisValue(id).values; }
double TV1(const std::string& id) { return TV(id).at(0); }

// --- The columns -------------------------------------------------------------------------

Context::Context(const Results& r, const ReproduceOptions& o) : r_(r), o_(o) {
  columns_.push_back({Variant::kThesisSeeds, "thesis"});
  for (const std::string& e : o.engines) columns_.push_back({Variant::kPcg64, e});
}

std::string Context::Phrase(const Column& c) const {
  if (c.variant == Variant::kThesisSeeds) return "the thesis's seeds";
  return std::to_string(o_.seeds) + " PCG64 seeds (" + c.engine + " engine)";
}

std::string Context::ShortName(const Column& c) const {
  return c.variant == Variant::kThesisSeeds ? "QB seeds" : "PCG64, " + c.engine + " engine";
}

std::size_t Context::MainColumn() const {
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    if (columns_[k].variant == Variant::kPcg64 && columns_[k].engine == "thesis") return k;
  }
  return 0;
}

batch::SampleStats Context::Stats(const Column& c, const Side& s) const {
  return StatsOf(r_.Values(c, s));
}

batch::SampleStats Context::PairedStats(const Column& c, const Side& a, const Side& b) const {
  return StatsOf(Paired(r_.Values(c, a), r_.Values(c, b)));
}

// --- Levels --------------------------------------------------------------------------------

LevelSpec FromThesis(const std::string& id, const std::string& label, Select select) {
  const ThesisValue& v = FindThesisValue(id);
  LevelSpec l;
  l.label = label;
  l.thesis = v.values;
  l.side = {v.study, select.empty() ? v.select : select, v.measure};
  l.seed = v.seed;
  l.thesis_text = v.printed.find('^') != std::string::npos ? v.printed : "";
  return l;
}

std::vector<LevelRow> CompareLevels(const Context& ctx,
                                    const std::string& section,
                                    std::vector<LevelSpec> specs) {
  std::vector<LevelRow> rows;
  for (LevelSpec& spec : specs) {
    LevelRow row{section, std::move(spec), {}, {}};
    for (const Column& c : ctx.columns()) {
      const batch::SampleStats s = StatsOf(ctx.results().Values(c, row.spec.side, row.spec.seed));
      row.pmbc.push_back(s);
      row.verdicts.push_back(row.spec.thesis.empty() ? LevelComparison{}
                                                     : CompareLevel(row.spec.thesis, s));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string LevelTable(const Context& ctx, const std::vector<LevelRow>& rows) {
  std::ostringstream os;
  os << "| | thesis | thesis mean |";
  for (const Column& c : ctx.columns()) os << " " << ctx.ShortName(c) << " |";
  os << "\n|---|---|---:|";
  for (std::size_t k = 0; k < ctx.columns().size(); ++k) os << "---|";
  os << "\n";
  for (const LevelRow& row : rows) {
    const LevelSpec& l = row.spec;
    const int dec = Decimals(l.side.measure);
    std::vector<double> fin;
    for (double x : l.thesis) {
      if (std::isfinite(x)) fin.push_back(x);
    }
    os << "| " << l.label << " | "
       << (l.thesis_text.empty() ? JoinNumbers(l.thesis, dec) : l.thesis_text) << " | "
       << (fin.empty() ? "-"
                       : Fixed(MeanOfFinite(fin), dec) +
                             (fin.size() > 1 ? " (" + std::to_string(fin.size()) + ")" : ""))
       << " |";
    for (std::size_t k = 0; k < ctx.columns().size(); ++k) {
      const LevelComparison& v = row.verdicts[k];
      os << " " << MeanCi(row.pmbc[k], dec);
      if (v.verdict != LevelVerdict::kNone) {
        os << "<br>" << ToString(v.verdict) << " (" << Signed(v.relative_percent, 0) << " %)";
      }
      os << " |";
    }
    os << "\n";
  }
  return os.str();
}

// --- Trends --------------------------------------------------------------------------------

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

TrendSpec ThesisTrend(const std::string& claim,
                      Side a,
                      Side b,
                      const std::vector<double>& thesis_a,
                      const std::vector<double>& thesis_b,
                      const std::string& pairs_note) {
  TrendSpec t;
  t.a = std::move(a);
  t.b = std::move(b);
  t.thesis = ThesisPaired(thesis_a, thesis_b);
  t.direction = ThesisClaim(t.thesis, MeanOfFinite(thesis_a));
  t.claim = claim + " [" + ClaimWords(t.direction, kSlightBand) + "]";
  const int dec = Decimals(t.a.measure);
  t.thesis_text = Signed(t.thesis, dec) + (pairs_note.empty() ? "" : " " + pairs_note);
  return t;
}

std::vector<TrendRow> CompareTrends(const Context& ctx,
                                    const std::string& section,
                                    std::vector<TrendSpec> specs) {
  std::vector<TrendRow> rows;
  for (TrendSpec& spec : specs) {
    TrendRow row{section, std::move(spec), "", {}};
    const TrendSpec& t = row.spec;
    const int dec = t.percent ? 1 : Decimals(t.a.measure);
    row.thesis =
        t.thesis_text.empty() ? Signed(t.thesis, dec) + (t.percent ? " %" : "") : t.thesis_text;
    for (const Column& c : ctx.columns()) {
      SeedValues a = ctx.results().Values(c, t.a), b = ctx.results().Values(c, t.b);
      if (c.variant == Variant::kThesisSeeds) {
        a = Restrict(a, t.qb_seeds);
        b = Restrict(b, t.qb_seeds);
      }
      TrendCell cell;
      cell.diff = StatsOf(Paired(a, b));
      cell.base_mean = StatsOf(a).mean;
      cell.verdict = JudgeTrend(cell.diff, t.direction, cell.base_mean, t.band);
      row.cells.push_back(cell);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string TrendTable(const Context& ctx, const std::vector<TrendRow>& rows) {
  std::ostringstream os;
  os << "| claim (b - a) | thesis |";
  for (const Column& c : ctx.columns()) os << " " << ctx.ShortName(c) << " |";
  os << "\n|---|---:|";
  for (std::size_t k = 0; k < ctx.columns().size(); ++k) os << "---|";
  os << "\n";
  for (const TrendRow& row : rows) {
    const TrendSpec& t = row.spec;
    const int dec = t.percent ? 1 : Decimals(t.a.measure);
    const std::string unit = t.percent ? " %" : "";
    os << "| " << EscapeCell(t.claim) << " | " << row.thesis << " |";
    for (const TrendCell& cell : row.cells) {
      const double scale = t.percent ? 100.0 / cell.base_mean : 1.0;
      os << " " << DiffCi(cell.diff, dec, scale, unit) << "<br>" << Bold(cell.verdict) << " |";
    }
    os << "\n";
  }
  return os.str();
}

std::string Verdicts(const Context& ctx, const TrendRow& row) {
  std::string s;
  for (std::size_t k = 0; k < ctx.columns().size(); ++k) {
    s += (k ? "; " : "") + ctx.ShortName(ctx.columns()[k]) + ": " +
         std::string(ToString(row.cells[k].verdict));
  }
  return s;
}

// --- Counts and measures -----------------------------------------------------------------

std::string LostTable(const Context& ctx, const Labelled& rows) {
  std::ostringstream os;
  os << "| | ";
  for (const Column& c : ctx.columns()) os << ctx.ShortName(c) << " | ";
  os << "\n|---|";
  for (std::size_t k = 0; k < ctx.columns().size(); ++k) os << "---:|";
  os << "\n";
  for (const auto& [label, side] : rows) {
    os << "| " << label << " |";
    for (const Column& c : ctx.columns()) {
      const auto [lost, n] = ctx.LostControl(c, side);
      os << " " << lost << " of " << n << " |";
    }
    os << "\n";
  }
  return os.str();
}

std::string MeasureTable(const Context& ctx, const Labelled& rows) {
  std::ostringstream os;
  os << "| | ";
  for (const Column& c : ctx.columns()) os << ctx.ShortName(c) << " | ";
  os << "\n|---|";
  for (std::size_t k = 0; k < ctx.columns().size(); ++k) os << "---|";
  os << "\n";
  for (const auto& [label, side] : rows) {
    os << "| " << label << " |";
    for (const Column& c : ctx.columns())
      os << " " << MeanCi(ctx.Stats(c, side), Decimals(side.measure)) << " |";
    os << "\n";
  }
  return os.str();
}

std::string CountCells(const Context& ctx, const Side& side, double threshold, bool above) {
  std::ostringstream os;
  for (const Column& c : ctx.columns()) {
    const auto [k, n] = ctx.results().Count(c, side, threshold, above);
    os << " " << k << " of " << n << " |";
  }
  return os.str();
}

// --- The sections --------------------------------------------------------------------------

std::string Record(const std::vector<LevelRow>& rows, const Context& ctx, SectionResult& out) {
  out.levels.insert(out.levels.end(), rows.begin(), rows.end());
  return LevelTable(ctx, rows);
}

std::string Record(const std::vector<TrendRow>& rows, const Context& ctx, SectionResult& out) {
  out.trends.insert(out.trends.end(), rows.begin(), rows.end());
  return TrendTable(ctx, rows);
}

}  // namespace pmbc::reproduction::detail
