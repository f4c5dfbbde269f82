// How docs/reproduction.md writes numbers, intervals and verdicts (internal to
// src/reproduction): fixed decimals without "-0.0", signed differences, "mean (low to high)",
// bold verdicts, escaped table cells.
#pragma once

#include <string>
#include <vector>

#include "batch/stats.hpp"
#include "reproduction/verdicts.hpp"

namespace pmbc::reproduction::detail {

//! `v` with `decimals` decimals ("-" when not finite; never "-0.0").
std::string Fixed(double v, int decimals);

//! `v` with a sign: "+1.5", "-1.5", "0.0" ("-" when not finite).
std::string Signed(double v, int decimals);

//! The decimals a measure is printed with: IAE 1, pH 2, times 0, the rest 3.
int Decimals(const std::string& measure);

//! "586.1 (561.2 to 611.0)"; one value: "586.1"; none: "-".
std::string MeanCi(const batch::SampleStats& s, int decimals);

//! A difference: "+4.1 % (+3.0 to +5.2)", each number times `scale` and followed by `unit`.
std::string DiffCi(const batch::SampleStats& s,
                   int decimals,
                   double scale = 1.0,
                   const std::string& unit = "");

//! The verdict's words, bold when it agrees or disagrees.
std::string Bold(TrendVerdict v);

//! "1 job", "2 jobs".
std::string Plural(int n, const std::string& one, const std::string& many);

//! "1.0, 2.0, ?" (? where a value is not finite).
std::string JoinNumbers(const std::vector<double>& v, int decimals);

//! A table cell's text with '|' escaped.
std::string EscapeCell(const std::string& s);

//! "a", "a and b", "a, b and c".
std::string JoinAnd(const std::vector<std::string>& items);

}  // namespace pmbc::reproduction::detail
