#include "reproduction/verdicts.hpp"

#include <cmath>
#include <vector>

namespace pmbc::reproduction {

Interval WelchInterval(const batch::SampleStats& a, const batch::SampleStats& b, double level) {
  Interval out;
  out.center = b.mean - a.mean;
  if (a.n < 2 || b.n < 2) return out;
  const double va = a.sd * a.sd / a.n, vb = b.sd * b.sd / b.n;
  out.df = (va + vb) * (va + vb) / (va * va / (a.n - 1) + vb * vb / (b.n - 1));
  out.half_width = batch::StudentTQuantile(0.5 * (1.0 + level), out.df) * std::sqrt(va + vb);
  return out;
}

Interval PredictionInterval(const batch::SampleStats& s, double level) {
  Interval out;
  out.center = s.mean;
  if (s.n < 2) return out;
  out.df = s.n - 1;
  out.half_width =
      batch::StudentTQuantile(0.5 * (1.0 + level), out.df) * s.sd * std::sqrt(1.0 + 1.0 / s.n);
  return out;
}

std::string_view ToString(LevelVerdict v) {
  switch (v) {
    case LevelVerdict::kNone:
      return "";
    case LevelVerdict::kConsistent:
      return "consistent";
    case LevelVerdict::kPmbcHigher:
      return "pmbc higher";
    case LevelVerdict::kPmbcLower:
      return "pmbc lower";
  }
  return "";
}

LevelComparison CompareLevel(std::span<const double> thesis, const batch::SampleStats& pmbc) {
  std::vector<double> t;
  for (double x : thesis) {
    if (std::isfinite(x)) t.push_back(x);
  }
  LevelComparison out;
  if (t.empty() || pmbc.n < 2) return out;
  const batch::SampleStats ts = batch::Describe(t);
  out.relative_percent = 100.0 * (pmbc.mean / ts.mean - 1.0);
  // One thesis run: is it a plausible run of pmbc's? More: are the means the same?
  const bool inside = t.size() == 1 ? PredictionInterval(pmbc).Contains(t[0])
                                    : WelchInterval(ts, pmbc).Contains(0.0);
  out.verdict = inside                ? LevelVerdict::kConsistent
                : pmbc.mean > ts.mean ? LevelVerdict::kPmbcHigher
                                      : LevelVerdict::kPmbcLower;
  return out;
}

BandPosition InBand(const batch::SampleStats& d, double base_mean, double band) {
  if (d.n < 2 || !std::isfinite(d.half_width)) return BandPosition::kUnknown;
  const double b = band * std::abs(base_mean);
  if (d.low() >= -b && d.high() <= b) return BandPosition::kInside;
  if (d.low() > b || d.high() < -b) return BandPosition::kOutside;
  return BandPosition::kAcross;
}

Claim ThesisClaim(double change, double base) {
  if (std::abs(change) <= kSlightBand * std::abs(base)) return Claim::kSlight;
  return change > 0 ? Claim::kHigher : Claim::kLower;
}

std::string_view ToString(TrendVerdict v) {
  switch (v) {
    case TrendVerdict::kNone:
      return "-";
    case TrendVerdict::kAgrees:
      return "agrees";
    case TrendVerdict::kDisagrees:
      return "disagrees";
    case TrendVerdict::kUnresolved:
      return "unresolved";
  }
  return "-";
}

TrendVerdict JudgeTrend(const batch::SampleStats& d, Claim claim, double base_mean, double band) {
  if (d.n < 2 || !std::isfinite(d.half_width)) return TrendVerdict::kNone;
  if (claim == Claim::kSlight) {
    switch (InBand(d, base_mean, band)) {
      case BandPosition::kInside:
        return TrendVerdict::kAgrees;
      case BandPosition::kOutside:
        return TrendVerdict::kDisagrees;
      case BandPosition::kAcross:
      case BandPosition::kUnknown:
        return TrendVerdict::kUnresolved;
    }
  }
  const bool up = d.low() > 0.0, down = d.high() < 0.0;
  if (!up && !down) return TrendVerdict::kUnresolved;
  return up == (claim == Claim::kHigher) ? TrendVerdict::kAgrees : TrendVerdict::kDisagrees;
}

}  // namespace pmbc::reproduction
