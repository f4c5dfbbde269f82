// The decision rules of docs/reproduction.md: is a thesis level consistent with pmbc's runs
// (Welch's interval, or the prediction interval of one run), is a paired difference inside a
// band of the baseline's mean, and does pmbc agree with a trend the thesis claims. Each rule
// returns an enum; the page prints its name (markdown.hpp).
#pragma once

#include <limits>
#include <span>
#include <string_view>

#include "batch/stats.hpp"

namespace pmbc::reproduction {

//! "No practical difference" (W89 6.7: "only slight variations"; 6.9: "practically no
//! deviation"): the paired difference's 95 % interval within +-5 % of the baseline's mean [-].
inline constexpr double kSlightBand = 0.05;
//! "Inconsequential" errors (W89 6.5, "only a 4 % decrease"): within +-10 % of the mean [-].
inline constexpr double kInconsequentialBand = 0.10;

//! A two-sided interval center +- half_width [in the measure's unit]; df is the Student t
//! degrees of freedom it used [-]. NaN fields when it cannot be formed (too few runs).
struct Interval {
  double center = std::numeric_limits<double>::quiet_NaN();
  double half_width = std::numeric_limits<double>::quiet_NaN();
  double df = std::numeric_limits<double>::quiet_NaN();
  [[nodiscard]] double low() const { return center - half_width; }
  [[nodiscard]] double high() const { return center + half_width; }
  //! Whether x is inside [low, high] (false when the interval is NaN).
  [[nodiscard]] bool Contains(double x) const { return low() <= x && x <= high(); }
};

//! Welch's `level` interval of mean(b) - mean(a) from two samples' statistics:
//!   center = mean_b - mean_a,  va = sd_a^2 / n_a,  vb = sd_b^2 / n_b,
//!   df = (va + vb)^2 / (va^2 / (n_a - 1) + vb^2 / (n_b - 1))   (Welch-Satterthwaite),
//!   half_width = t_{(1+level)/2, df} sqrt(va + vb).
//! NaN half_width when either sample has fewer than 2 runs.
Interval WelchInterval(const batch::SampleStats& a,
                       const batch::SampleStats& b,
                       double level = 0.95);

//! The `level` prediction interval of one more run from a sample of n runs:
//!   mean +- t_{(1+level)/2, n-1} sd sqrt(1 + 1/n).
//! NaN half_width when n < 2.
Interval PredictionInterval(const batch::SampleStats& s, double level = 0.95);

//! A thesis level against pmbc's runs.
enum class LevelVerdict {
  kNone,        //!< not judged: no thesis figure, or fewer than 2 pmbc runs
  kConsistent,  //!< the thesis's level is inside the interval
  kPmbcHigher,  //!< outside, pmbc's mean above the thesis's
  kPmbcLower,   //!< outside, pmbc's mean below
};

//! The verdict's words on the page: "", "consistent", "pmbc higher", "pmbc lower".
std::string_view ToString(LevelVerdict v);

//! A level verdict and pmbc's mean against the thesis's: 100 (mean_pmbc / mean_thesis - 1) [%].
struct LevelComparison {
  LevelVerdict verdict = LevelVerdict::kNone;
  double relative_percent = std::numeric_limits<double>::quiet_NaN();
};

//! Compares the thesis's runs (NaN entries, digits the OCR lost, are left out) with pmbc's:
//! with two or more thesis runs, consistent when Welch's 95 % interval of the difference of
//! the means contains 0; with one, when it lies inside pmbc's 95 % prediction interval of one
//! run. kNone when no thesis run is left or pmbc has fewer than 2 runs.
LevelComparison CompareLevel(std::span<const double> thesis, const batch::SampleStats& pmbc);

//! Where an interval lies against a band +-band |base| around 0.
enum class BandPosition {
  kUnknown,  //!< no interval (fewer than 2 runs)
  kInside,   //!< low >= -b and high <= b
  kOutside,  //!< wholly outside: low > b or high < -b
  kAcross,   //!< neither: it crosses an edge of the band
};

//! The interval of a paired difference `d` (mean +- its t half width) against the band
//! +-band |base_mean| (band = kSlightBand or kInconsequentialBand).
BandPosition InBand(const batch::SampleStats& d, double base_mean, double band);

//! What the thesis says of b - a.
enum class Claim {
  kHigher,  //!< b is higher than a
  kLower,   //!< b is lower than a
  kSlight,  //!< no practical difference: within +-band of a's mean
};

//! A thesis claim's kind from the thesis's own change b - a: slight when |change| <=
//! kSlightBand |base|, else its direction.
Claim ThesisClaim(double change, double base);

//! pmbc's paired difference against a claimed trend.
enum class TrendVerdict {
  kNone,        //!< not judged: fewer than 2 paired runs ("-" on the page)
  kAgrees,      //!< the interval excludes 0 on the claim's side, or lies inside the band
  kDisagrees,   //!< excludes 0 on the other side, or lies wholly outside the band
  kUnresolved,  //!< neither
};

//! The verdict's words on the page: "-", "agrees", "disagrees", "unresolved".
std::string_view ToString(TrendVerdict v);

//! Judges the 95 % interval of the paired differences b - a (`d`, from batch::Describe)
//! against `claim`; for kSlight, against the band +-band |base_mean| (InBand).
TrendVerdict JudgeTrend(const batch::SampleStats& d, Claim claim, double base_mean, double band);

}  // namespace pmbc::reproduction
