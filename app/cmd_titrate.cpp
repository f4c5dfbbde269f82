// `pmbc titrate`: the titration curve of a wastewater with strong base, and the process
// gain along it [W89 Fig. 2.3]. [docs/cli.md]
//
// CSV columns: base_mol_per_l [mol/L], ph [-], gain = dpH/d(base) [pH units per mol/L].
// With --out FILE the CSV goes to FILE (written whole or not at all) and a short summary to
// standard output; without it the CSV goes to standard output, alone, and a one-line
// summary to standard error.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "cli_error.hpp"
#include "commands.hpp"
#include "flag_values.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/output_files.hpp"
#include "io/paths.hpp"
#include "model/composition.hpp"
#include "model/equilibrium.hpp"
#include "model/influent.hpp"
#include "model/titration.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::app {
namespace {

//! Most points a titration may ask for [-]: about 60 MB of CSV.
constexpr int kMaxPoints = 1'000'000;
//! The pH the summary reports the base for [-]: the thesis's setpoint. [SPEC 1.5]
constexpr double kSummaryPh = 7.0;

// The flags are kept as text and read with ParseNumberText (std::from_chars), as the CSV
// cells are, rather than by CLI11 (strtold: locale-dependent, accepts "nan" and hex).
struct TitrateArgs {
  std::string weak_acid = io::FormatDouble(model::kBaseCaseComposition.weak_acid);
  std::string strong_acid = io::FormatDouble(model::kBaseCaseComposition.strong_acid);
  std::string salt = io::FormatDouble(model::kBaseCaseComposition.salt);
  std::string dg = io::FormatDouble(model::kBaseCaseDgCalPerMol);
  std::string temperature = io::FormatDouble(model::kBaseCaseTemperatureK);
  std::string base_min = io::FormatDouble(model::TitrationOptions{}.base_min);
  std::string base_max = io::FormatDouble(model::TitrationOptions{}.base_max);
  std::string points = std::to_string(model::TitrationOptions{}.points);
  std::string out_path;  // empty or "-": standard output
  bool allow_extrapolation = false;
};

double FlagConcentration(std::string_view flag, const std::string& text) {
  const double value = FlagNumber(flag, text);
  if (value < 0.0) {
    throw io::InputError(std::string(flag) + ": \"" + text +
                         "\" is negative; concentrations must be >= 0 mol/L");
  }
  return FlagNumberIn(
      flag, text, 0.0, kMaxConcentrationMolPerL, "mol/L", "the influent levels' range");
}

// "%.*g" of a double, for human summaries (the CSV uses FormatDouble).
std::string Sig(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

//! Base [mol/L] at which the curve crosses pH `ph` [-], by linear interpolation between
//! the two points around it; nullopt when the curve does not reach it.
std::optional<double> BaseAtPh(const std::vector<model::TitrationPoint>& curve, double ph) {
  for (std::size_t i = 0; i + 1 < curve.size(); ++i) {
    const model::TitrationPoint& a = curve[i];
    const model::TitrationPoint& b = curve[i + 1];
    if (a.ph <= ph && ph <= b.ph) {
      if (b.ph == a.ph) return a.base;
      //   base = base_a + (pH - pH_a) (base_b - base_a) / (pH_b - pH_a)
      return a.base + (ph - a.ph) * (b.base - a.base) / (b.ph - a.ph);
    }
  }
  return std::nullopt;
}

int RunTitrate(const TitrateArgs& args) {
  // Check everything before any output.
  const bool to_stdout = args.out_path.empty() || args.out_path == "-";
  io::CheckPaths({}, {{"--out", to_stdout ? std::string() : args.out_path}});
  model::Composition acid;
  acid.weak_acid = FlagConcentration("--weak-acid", args.weak_acid);
  acid.strong_acid = FlagConcentration("--strong-acid", args.strong_acid);
  acid.salt = FlagConcentration("--salt", args.salt);
  const double dg =
      FlagNumberIn("--dg", args.dg, -kMaxDgCalPerMol, kMaxDgCalPerMol, "cal/mol", "pKa -73 to 73");
  const double temperature = FlagNumber("--temperature", args.temperature);
  if (!(temperature > 0.0)) {
    throw io::InputError("--temperature: \"" + args.temperature +
                         "\" is not a temperature; it must be > 0 K (absolute)");
  }
  if (args.allow_extrapolation) {
    (void)FlagNumberIn("--temperature",
                       args.temperature,
                       kMinTemperatureK,
                       kMaxTemperatureK,
                       "K",
                       "the scenario temperatures' range, even with --allow-extrapolation");
  }
  if (!args.allow_extrapolation && !model::InsideWaterFitRange(temperature)) {
    throw io::InputError("--temperature: " + io::FormatDouble(temperature) +
                         " K is outside 273-333 K, the range Kw(T) was fitted on [W89 App. A]; "
                         "pass --allow-extrapolation to use it anyway");
  }
  if (!std::isfinite(model::DissociationConstant(dg, temperature))) {
    throw io::InputError("--dg: " + io::FormatDouble(dg) +
                         " cal/mol makes Ka = exp(-dG/(R T)) overflow at " +
                         io::FormatDouble(temperature) + " K");
  }
  const double kw = model::WaterIonProduct(temperature);
  if (!(kw > 0.0) || !std::isfinite(kw)) {
    throw io::InputError("--temperature: Kw(T) is not a positive finite number at " +
                         io::FormatDouble(temperature) + " K [W89 App. A]");
  }
  model::TitrationOptions options;
  options.base_min = FlagConcentration("--base-min", args.base_min);
  options.base_max = FlagConcentration("--base-max", args.base_max);
  if (!(options.base_max > options.base_min)) {
    throw io::InputError("--base-max: " + io::FormatDouble(options.base_max) +
                         " mol/L must be above --base-min (" + io::FormatDouble(options.base_min) +
                         " mol/L)");
  }
  options.points = static_cast<int>(FlagInteger("--points", args.points, 2, kMaxPoints));

  const std::vector<model::TitrationPoint> curve =
      model::TitrationCurve(acid, dg, temperature, options);
  const double ph_zero_base = model::SolveSpeciation(acid, dg, temperature).ph;
  const std::optional<double> base_at_7 = BaseAtPh(curve, kSummaryPh);

  const auto write_csv = [&curve](std::ostream& out) {
    io::WriteCsvRow(out, {"base_mol_per_l", "ph", "gain"});
    for (const model::TitrationPoint& p : curve) {
      io::WriteCsvRow(out,
                      {io::FormatDouble(p.base), io::FormatDouble(p.ph), io::FormatDouble(p.gain)});
    }
  };
  const std::string range_text =
      "base " + Sig(options.base_min, 6) + " to " + Sig(options.base_max, 6) + " mol/L";
  const std::string ph7_text = base_at_7
                                   ? Sig(*base_at_7, 6) + " mol/L"
                                   : "not reached (pH " + Sig(curve.front().ph, 5) + " to " +
                                         Sig(curve.back().ph, 5) + " over " + range_text + ")";

  if (to_stdout) {
    write_csv(std::cout);
    std::cout.flush();
    if (!std::cout) throw std::runtime_error("writing the CSV to standard output failed");
    std::cerr << "pmbc titrate: pH " << Sig(ph_zero_base, 5)
              << " at zero base; base at pH 7: " << ph7_text << (base_at_7 ? " (interpolated)" : "")
              << "\n";
    return kExitOk;
  }

  io::WriteOutput({"--out", args.out_path}, write_csv);
  const model::TitrationPoint* steepest = &curve.front();
  for (const model::TitrationPoint& p : curve) {
    if (p.gain > steepest->gain) steepest = &p;
  }
  std::cout << "pmbc titrate: " << curve.size() << " points, " << range_text << ", written to "
            << args.out_path << "\n"
            << "  wastewater:         weak acid " << Sig(acid.weak_acid, 6) << ", strong acid "
            << Sig(acid.strong_acid, 6) << ", salt " << Sig(acid.salt, 6) << " mol/L; dG "
            << Sig(dg, 6) << " cal/mol; T " << Sig(temperature, 6) << " K\n"
            << "  pH at zero base:    " << Sig(ph_zero_base, 5) << "\n"
            << "  base at pH 7:       " << ph7_text
            << (base_at_7 ? " (linear interpolation between points)" : "") << "\n"
            << "  largest gain:       " << Sig(steepest->gain, 4) << " pH per mol/L at base "
            << Sig(steepest->base, 6) << " mol/L (pH " << Sig(steepest->ph, 4) << ")\n";
  return kExitOk;
}

}  // namespace

void AddTitrateCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<TitrateArgs>();
  auto* sub = app.add_subcommand(
      "titrate", "Titration curve of a wastewater with strong base, and the gain dpH/d(base)");
  sub->footer(
      "Defaults: the thesis's base wastewater (SPEC 1.5). CSV columns: base_mol_per_l "
      "[mol/L], ph, gain [pH per mol/L] [W89 Fig. 2.3].\n"
      "With --out FILE, a summary goes to standard output; without it, the CSV alone goes "
      "to standard output and a one-line summary to standard error. See docs/cli.md.");
  sub->add_option("--weak-acid", args->weak_acid, "Weak acid HW, beta [mol/L]")
      ->capture_default_str()
      ->type_name("NUMBER");
  sub->add_option("--strong-acid", args->strong_acid, "Strong acid HS, alpha [mol/L]")
      ->capture_default_str()
      ->type_name("NUMBER");
  sub->add_option("--salt", args->salt, "Common-ion salt MW, gamma [mol/L]")
      ->capture_default_str()
      ->type_name("NUMBER");
  sub->add_option("--dg", args->dg, "Weak-acid Gibbs energy of dissociation dG [cal/mol]")
      ->capture_default_str()
      ->type_name("NUMBER");
  sub->add_option("--temperature", args->temperature, "Temperature T [K], 273-333 K")
      ->capture_default_str()
      ->type_name("NUMBER");
  sub->add_option("--base-min", args->base_min, "First base concentration eps [mol/L]")
      ->capture_default_str()
      ->type_name("NUMBER");
  sub->add_option("--base-max", args->base_max, "Last base concentration eps [mol/L]")
      ->capture_default_str()
      ->type_name("NUMBER");
  sub->add_option("--points", args->points, "Number of points, evenly spaced in base, 2 to 1000000")
      ->capture_default_str()
      ->type_name("INTEGER");
  sub->add_option("--out",
                  args->out_path,
                  "Output CSV file (written whole or not at all); (stdout) or '-': standard "
                  "output, with the summary on standard error")
      ->type_name("FILE")
      ->default_str("(stdout)");
  sub->add_flag("--allow-extrapolation",
                args->allow_extrapolation,
                "Accept temperatures outside 273-333 K, the range Kw(T) was fitted on "
                "[W89 App. A]");
  sub->callback([&action, args] { action = [args] { return RunTitrate(*args); }; });
}

}  // namespace pmbc::app
