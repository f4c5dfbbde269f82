#include "flag_values.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "cli_error.hpp"
#include "io/atomic_file.hpp"

namespace pmbc::app {
namespace {

//! " mol/L", or "" for no unit. (Appended, not "" + ...: GCC 12's -Wrestrict misfires on it.)
std::string UnitSuffix(std::string_view unit) {
  std::string u;
  if (!unit.empty()) {
    u.push_back(' ');
    u.append(unit);
  }
  return u;
}

}  // namespace

double FlagNumber(std::string_view flag, const std::string& text) {
  const io::ParsedNumber parsed = io::ParseNumberText(text);
  if (parsed.problem != io::NumberProblem::kNone) {
    throw io::InputError(std::string(flag) + ": " +
                         io::DescribeNumberProblem(text, parsed.problem));
  }
  return parsed.value;
}

double FlagNumberIn(std::string_view flag,
                    const std::string& text,
                    double min,
                    double max,
                    std::string_view unit,
                    std::string_view why) {
  const double value = FlagNumber(flag, text);
  if (value < min || value > max) {
    const std::string u = UnitSuffix(unit);
    throw io::InputError(std::string(flag) + ": " + io::FormatDouble(value) + u + " is outside " +
                         io::FormatDouble(min) + " to " + io::FormatDouble(max) + u + " (" +
                         std::string(why) + ")");
  }
  return value;
}

double FlagNumberAtMost(std::string_view flag,
                        const std::string& text,
                        double max,
                        std::string_view unit,
                        std::string_view why) {
  const double value = FlagNumber(flag, text);
  if (value > max) {
    const std::string u = UnitSuffix(unit);
    throw io::InputError(std::string(flag) + ": " + io::FormatDouble(value) + u + " is above " +
                         io::FormatDouble(max) + u + " (" + std::string(why) + ")");
  }
  return value;
}

long long FlagInteger(std::string_view flag,
                      const std::string& text,
                      long long min,
                      long long max) {
  long long value = 0;
  const char* const first = text.data();
  const char* const last = first + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last || value < min || value > max) {
    throw io::InputError(std::string(flag) + ": \"" + text + "\" is not a whole number from " +
                         std::to_string(min) + " to " + std::to_string(max));
  }
  return value;
}

std::array<double, 3> ParseWeightSet(std::string_view flag, std::string_view text, char sep) {
  std::array<double, 3> w{};
  std::size_t start = 0;
  double sum = 0.0;
  const std::string sep_text(1, sep);
  for (std::size_t i = 0; i < 3; ++i) {
    const std::size_t end = i < 2 ? text.find(sep, start) : text.size();
    if (end == std::string_view::npos ||
        (i == 2 && text.find(sep, start) != std::string_view::npos)) {
      throw io::InputError(std::string(flag) + ": \"" + std::string(text) +
                           "\" is not three weights a" + sep_text + "b" + sep_text +
                           "c (influent, midpoint, effluent)");
    }
    const std::string cell(text.substr(start, end - start));
    const io::ParsedNumber p = io::ParseNumberText(cell);
    if (p.problem != io::NumberProblem::kNone) {
      throw io::InputError(std::string(flag) + ": weight " + std::to_string(i + 1) + ": " +
                           io::DescribeNumberProblem(cell, p.problem));
    }
    if (p.value < 0.0) {
      throw io::InputError(std::string(flag) + ": weight \"" + cell +
                           "\" is negative; weights must be >= 0");
    }
    w[i] = p.value;
    sum += p.value;
    start = end + 1;
  }
  if (!(sum > 0.0)) {
    throw io::InputError(std::string(flag) + ": \"" + std::string(text) +
                         "\": at least one weight must be > 0");
  }
  return w;
}

}  // namespace pmbc::app
