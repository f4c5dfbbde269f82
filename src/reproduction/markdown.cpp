#include "reproduction/markdown.hpp"

#include <cmath>
#include <cstdio>

namespace pmbc::reproduction::detail {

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

std::string MeanCi(const batch::SampleStats& s, int dec) {
  if (s.n == 0) return "-";
  if (s.n == 1 || !std::isfinite(s.half_width)) return Fixed(s.mean, dec);
  return Fixed(s.mean, dec) + " (" + Fixed(s.low(), dec) + " to " + Fixed(s.high(), dec) + ")";
}

std::string DiffCi(const batch::SampleStats& s, int dec, double scale, const std::string& unit) {
  if (s.n == 0) return "-";
  if (s.n == 1 || !std::isfinite(s.half_width)) return Signed(s.mean * scale, dec) + unit;
  return Signed(s.mean * scale, dec) + unit + " (" + Signed(s.low() * scale, dec) + " to " +
         Signed(s.high() * scale, dec) + ")";
}

std::string Bold(TrendVerdict v) {
  const std::string words(ToString(v));
  if (v == TrendVerdict::kAgrees || v == TrendVerdict::kDisagrees) return "**" + words + "**";
  return words;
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

std::string EscapeCell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else
      out += c;
  }
  return out;
}

std::string JoinAnd(const std::vector<std::string>& items) {
  std::string s;
  for (std::size_t k = 0; k < items.size(); ++k) {
    if (k) s += k + 1 == items.size() ? " and " : ", ";
    s += items[k];
  }
  return s;
}

}  // namespace pmbc::reproduction::detail
