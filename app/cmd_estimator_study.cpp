// `pmbc estimator-study`: how well the controller's two parameters are identified.
//   --mode monte-carlo      bias, sd and RMSE of Af, dGf and BF_sp with their Monte Carlo
//                           standard errors, and the coverage of 95 % intervals, per
//                           estimator form and weight set, at one wastewater and operating point
//   --mode identifiability  cond(J'J), corr(Af, dGf) and profile-likelihood intervals over a
//                           map of midpoint and effluent pH positions
//   --mode replay           each fit along a recorded run (pmbc run --out) against the
//                           noise-free fit at that instant
// A CSV (--out) and a Markdown summary on standard output. [docs/cli.md, docs/estimation.md]
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli_error.hpp"
#include "commands.hpp"
#include "common/name_table.hpp"
#include "estimation/estimator_monte_carlo.hpp"
#include "estimation/estimator_replay.hpp"
#include "estimation/estimator_study.hpp"
#include "estimation/estimator_study_summary.hpp"
#include "estimation/identifiability.hpp"
#include "flag_values.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/interrupt.hpp"
#include "io/output_files.hpp"
#include "io/paths.hpp"
#include "progress.hpp"
#include "scenario/estimator_study_csv.hpp"
#include "scenario/run_csv.hpp"

namespace pmbc::app {
namespace {

//! What the study does (--mode). [docs/estimation.md]
enum class StudyMode { kMonteCarlo, kIdentifiability, kReplay };
constexpr NameTable<StudyMode> kStudyModeNames{{{StudyMode::kMonteCarlo, "monte-carlo"},
                                                {StudyMode::kIdentifiability, "identifiability"},
                                                {StudyMode::kReplay, "replay"}}};

using estimation::StudyConfig;

// The flags' defaults: the thesis's base wastewater and start.
constexpr estimation::TrueWastewater kDefaultWastewater{};
constexpr estimation::OperatingPoint kDefaultOperatingPoint{};

struct StudyArgs {
  std::string mode = "monte-carlo";
  std::string progress = "auto";
  std::string out_path;
  std::string summary_path;
  // the wastewater and operating point
  std::string weak_acid = io::FormatDouble(kDefaultWastewater.composition.weak_acid);
  std::string strong_acid = io::FormatDouble(kDefaultWastewater.composition.strong_acid);
  std::string salt = io::FormatDouble(kDefaultWastewater.composition.salt);
  std::string dg = io::FormatDouble(kDefaultWastewater.dg_cal_per_mol);
  std::string temperature = io::FormatDouble(kDefaultWastewater.temperature_k);
  std::string wastewater_flow = io::FormatDouble(kDefaultOperatingPoint.wastewater_flow_lpm);
  std::string base_flow = io::FormatDouble(kDefaultOperatingPoint.base_flow_lpm);
  std::string split = io::FormatDouble(kDefaultOperatingPoint.split);
  std::string base_concentration = io::FormatDouble(kDefaultOperatingPoint.base_concentration);
  std::string setpoint = io::FormatDouble(estimation::StudyFitOptions{}.setpoint_ph);
  std::string forms = "thesis,inverted,ph";
  //! One weight set a,b,c per value (--weight-sets repeated); a value in the old form
  //! a/b/c,a/b/c,... holds several.
  std::vector<std::string> weight_sets = {
      "0.333333,0.333333,0.333333", "0.25,0.25,0.5", "0.1,0.4,0.5"};
  // monte-carlo
  std::string replicates = "2000", seed = "1", noise = "rhinehart", readings = "filtered";
  std::string meter_sd = io::FormatDouble(model::kPhMeterSd), fit_sd;
  std::string fits_out;
  std::string covariance = std::string(
      estimation::kCovarianceScalingNames.Name(estimation::StudyFitOptions{}.covariance));
  bool no_delta = false;
  // identifiability
  std::string mid_ph = "2.5:11.5:0.5", out_ph = "3:12:0.5",
              ph_sd = io::FormatDouble(estimation::kFilteredPhSd);
  // replay
  std::string run_path, from, to, out_of_step;
};

// Which flags belong to which mode (a flag of another mode is an error).
struct ModeFlags {
  std::vector<CLI::Option*> monte_carlo, identifiability, replay, not_replay, not_monte_carlo,
      not_identifiability;
};

std::vector<double> ParsePhList(std::string_view flag, const std::string& text) {
  std::vector<double> v;
  const std::size_t c1 = text.find(':');
  if (c1 != std::string::npos) {
    const std::size_t c2 = text.find(':', c1 + 1);
    if (c2 == std::string::npos) {
      throw io::InputError(std::string(flag) + ": \"" + text +
                           "\" is not FIRST:LAST:STEP or a list a,b,c");
    }
    const double first = FlagNumber(flag, text.substr(0, c1));
    const double last = FlagNumber(flag, text.substr(c1 + 1, c2 - c1 - 1));
    const double step = FlagNumber(flag, text.substr(c2 + 1));
    if (!(step > 0.0) || last < first) {
      throw io::InputError(std::string(flag) + ": \"" + text +
                           "\" needs STEP > 0 and LAST >= FIRST");
    }
    const auto n = static_cast<long long>(std::floor((last - first) / step + 1e-9)) + 1;
    if (n > 1000)
      throw io::InputError(std::string(flag) + ": \"" + text + "\" has more than 1000 positions");
    for (long long i = 0; i < n; ++i) v.push_back(first + static_cast<double>(i) * step);
  } else {
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = text.find(',', start);
      v.push_back(FlagNumber(
          flag,
          text.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  for (double x : v) {
    if (!(x >= 0.0 && x <= 14.0)) {
      throw io::InputError(std::string(flag) + ": pH " + io::FormatDouble(x) + " is outside 0-14");
    }
  }
  return v;
}

std::vector<StudyConfig> ParseConfigs(const StudyArgs& a) {
  std::vector<estimation::StudyForm> forms;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = a.forms.find(',', start);
    const std::string name =
        a.forms.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    try {
      forms.push_back(estimation::ParseStudyForm(name));
    } catch (const std::invalid_argument& e) {
      throw io::InputError(std::string("--forms: ") + e.what());
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::vector<std::array<double, 3>> sets;
  for (const std::string& value : a.weight_sets) {
    if (value.find('/') == std::string::npos) {
      sets.push_back(ParseWeightSet("--weight-sets", value, ','));  // one set a,b,c
      continue;
    }
    // The old form, still accepted: several sets a/b/c,a/b/c in one value.
    start = 0;
    for (;;) {
      const std::size_t comma = value.find(',', start);
      sets.push_back(
          ParseWeightSet("--weight-sets",
                         std::string_view(value).substr(
                             start, comma == std::string::npos ? std::string::npos : comma - start),
                         '/'));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  std::vector<StudyConfig> c;
  for (auto f : forms) {
    for (const auto& w : sets) c.push_back({.form = f, .weights = w});
  }
  return c;
}

estimation::TrueWastewater Wastewater(const StudyArgs& a) {
  estimation::TrueWastewater w;
  w.composition.weak_acid = FlagNumber("--weak-acid", a.weak_acid);
  w.composition.strong_acid = FlagNumber("--strong-acid", a.strong_acid);
  w.composition.salt = FlagNumber("--salt", a.salt);
  w.dg_cal_per_mol =
      FlagNumberIn("--dg", a.dg, -kMaxDgCalPerMol, kMaxDgCalPerMol, "cal/mol", "pKa -73 to 73");
  w.temperature_k = FlagNumber("--temperature", a.temperature);
  for (auto [flag, x] : {std::pair{"--weak-acid", w.composition.weak_acid},
                         std::pair{"--strong-acid", w.composition.strong_acid},
                         std::pair{"--salt", w.composition.salt}}) {
    if (x < 0.0)
      throw io::InputError(std::string(flag) + ": " + io::FormatDouble(x) +
                           " is negative; concentrations must be >= 0 mol/L");
  }
  if (!(w.temperature_k > 0.0)) {
    throw io::InputError("--temperature: " + a.temperature + " must be > 0 K (absolute)");
  }
  for (auto [flag, text] : {std::pair{"--weak-acid", &a.weak_acid},
                            std::pair{"--strong-acid", &a.strong_acid},
                            std::pair{"--salt", &a.salt}}) {
    (void)FlagNumberIn(
        flag, *text, 0.0, kMaxConcentrationMolPerL, "mol/L", "the influent levels' range");
  }
  (void)FlagNumberIn("--temperature",
                     a.temperature,
                     kMinTemperatureK,
                     kMaxTemperatureK,
                     "K",
                     "the scenario temperatures' range");
  return w;
}

estimation::OperatingPoint Operating(const StudyArgs& a) {
  estimation::OperatingPoint op;
  const char* why = "the scenario keys' range";
  // The lower bounds are Validate(op)'s (> 0, >= 0), with its messages; the split's too.
  op.wastewater_flow_lpm =
      FlagNumberAtMost("--wastewater-flow", a.wastewater_flow, kMaxFlowLpm, "L/min", why);
  op.base_flow_lpm = FlagNumberAtMost("--base-flow", a.base_flow, kMaxFlowLpm, "L/min", why);
  op.split = FlagNumber("--split", a.split);
  op.base_concentration = FlagNumberAtMost(
      "--base-concentration", a.base_concentration, kMaxBaseConcentrationMolPerL, "mol/L", why);
  if (auto e = estimation::Validate(op)) throw io::InputError(*e);
  return op;
}

double Setpoint(const StudyArgs& a) {
  const double sp = FlagNumber("--setpoint", a.setpoint);
  if (!(sp >= 0.0 && sp <= 14.0))
    throw io::InputError("--setpoint: " + a.setpoint + " is outside 0-14");
  return sp;
}

//! Prints the Markdown summary, writes it to --summary too, and commits every output.
void WriteSummary(const StudyArgs& a, const std::string& text, io::OutputFiles& outputs) {
  if (!a.summary_path.empty()) outputs.Open({"--summary", a.summary_path}) << text;
  outputs.Commit();
  std::cout << text;
}

// ---- monte-carlo ----------------------------------------------------------------------

int RunMonteCarloMode(const StudyArgs& a) {
  io::InstallInterruptHandlers();  // checked at every fit
  estimation::MonteCarloOptions o;
  o.wastewater = Wastewater(a);
  o.operating_point = Operating(a);
  o.configs = ParseConfigs(a);
  o.replicates = static_cast<int>(FlagInteger("--replicates", a.replicates, 2, 10'000'000));
  o.seed = static_cast<std::uint64_t>(
      FlagInteger("--seed", a.seed, 0, std::numeric_limits<long long>::max()));
  try {
    o.noise.kind = estimation::ParseNoiseKind(a.noise);
    o.noise.readings = estimation::ParseReadingKind(a.readings);
  } catch (const std::invalid_argument& e) {
    throw io::InputError(e.what());
  }
  o.noise.meter_sd =
      FlagNumberAtMost("--meter-sd", a.meter_sd, kMaxPhSd, "pH", "the pH scale's width");
  if (o.noise.meter_sd < 0.0)
    throw io::InputError("--meter-sd: " + a.meter_sd + " must be >= 0 pH");
  if (!a.fit_sd.empty()) {
    o.fit_sd_override =
        FlagNumberAtMost("--fit-sd", a.fit_sd, kMaxPhSd, "pH", "the pH scale's width");
    if (!(*o.fit_sd_override > 0.0))
      throw io::InputError("--fit-sd: " + a.fit_sd + " must be > 0 pH");
  } else if (o.noise.meter_sd == 0.0) {
    throw io::InputError("--meter-sd: with no noise give the fits' sd with --fit-sd");
  }
  o.fit.setpoint_ph = Setpoint(a);
  o.fit.base_concentration = o.operating_point.base_concentration;
  o.fit.delta_method = !a.no_delta;
  o.fit.covariance = estimation::kCovarianceScalingNames.Parse(a.covariance, "--covariance");
  if (auto e = estimation::Validate(o)) throw io::InputError(*e);
  const ProgressMode progress_mode = ParseProgressMode(a.progress);

  io::OutputFiles outputs;
  std::ostream& out = outputs.Open({"--out", a.out_path});
  std::ostream* fits = a.fits_out.empty() ? nullptr : &outputs.Open({"--fits-out", a.fits_out});
  if (fits) *fits << scenario::ReplicateFitsCsvHeader();
  // The replicates done, on standard error only (the outputs do not depend on it).
  Progress progress(
      o.replicates, progress_mode, QuietOffTerminal("pmbc estimator-study", "replicates"));
  // Every replicate's fit streamed to --fits-out; a signal stops the study at the next fit.
  // The fits come replicate by replicate, every config of a replicate in turn.
  const auto observer = [&](const estimation::ReplicateFit& r) {
    io::ThrowIfInterrupted();
    if (fits) *fits << scenario::ReplicateFitCsvLine(r, o.configs[r.config]);
    if (r.config + 1 == o.configs.size()) progress.Update(r.replicate + 1);
  };
  const estimation::MonteCarloResult r = estimation::RunMonteCarlo(o, observer);
  progress.Finish();

  // The statistics CSV: one row per config and quantity, and the joint coverage.
  scenario::WriteMonteCarloCsv(out, r);

  std::ostringstream md;
  md << estimation::MonteCarloMarkdown(o, r);
  md << "\nwritten to " << a.out_path << (a.fits_out.empty() ? "" : " and " + a.fits_out) << "\n";
  WriteSummary(a, md.str(), outputs);
  return kExitOk;
}

// ---- identifiability ------------------------------------------------------------------

int RunIdentifiabilityMode(const StudyArgs& a) {
  estimation::IdentifiabilityOptions o;
  o.wastewater = Wastewater(a);
  o.operating_point = Operating(a);
  o.mid_ph = ParsePhList("--mid-ph", a.mid_ph);
  o.out_ph = ParsePhList("--out-ph", a.out_ph);
  o.weight_sets.clear();
  for (const StudyConfig& c : ParseConfigs(a)) {
    if (c.form != estimation::StudyForm::kPh) continue;
    o.weight_sets.push_back(c.weights);
  }
  o.ph_sd = FlagNumberAtMost("--ph-sd", a.ph_sd, kMaxPhSd, "pH", "the pH scale's width");
  if (!(o.ph_sd > 0.0)) throw io::InputError("--ph-sd: " + a.ph_sd + " must be > 0 pH");
  o.setpoint_ph = Setpoint(a);
  o.base_concentration = o.operating_point.base_concentration;
  if (auto e = estimation::Validate(o)) throw io::InputError(*e);
  const std::vector<estimation::IdentifiabilityCell> cells = estimation::IdentifiabilityMap(o);

  io::OutputFiles outputs;
  scenario::WriteIdentifiabilityCsv(outputs.Open({"--out", a.out_path}), cells);

  std::ostringstream md;
  md << estimation::IdentifiabilityMarkdown(o, cells);
  md << "\nwritten to " << a.out_path << "\n";
  WriteSummary(a, md.str(), outputs);
  return kExitOk;
}

// ---- replay ---------------------------------------------------------------------------

int RunReplayMode(const StudyArgs& a) {
  if (a.run_path.empty())
    throw io::InputError("--mode replay needs --run FILE (a pmbc run --out CSV)");
  const std::vector<StudyConfig> configs = ParseConfigs(a);
  std::optional<double> from, to;
  if (!a.from.empty()) from = FlagNumber("--from", a.from);
  if (!a.to.empty()) to = FlagNumber("--to", a.to);
  estimation::StudyFitOptions fo;
  fo.ph_sd = FlagNumberAtMost("--ph-sd", a.ph_sd, kMaxPhSd, "pH", "the pH scale's width");
  if (!(fo.ph_sd > 0.0)) throw io::InputError("--ph-sd: " + a.ph_sd + " must be > 0 pH");
  fo.setpoint_ph = Setpoint(a);
  fo.base_concentration = FlagNumberAtMost("--base-concentration",
                                           a.base_concentration,
                                           kMaxBaseConcentrationMolPerL,
                                           "mol/L",
                                           "plant.base_concentration's range");
  if (!(fo.base_concentration > 0.0)) {
    throw io::InputError("--base-concentration: " + a.base_concentration + " must be > 0 mol/L");
  }
  fo.delta_method = false;
  const double out_of_step =
      a.out_of_step.empty()
          ? 3.0 * fo.ph_sd
          : FlagNumberIn("--out-of-step", a.out_of_step, 0.0, 14.0, "pH", "the pH scale's width");

  const io::CsvTable table = io::ReadCsvFile(a.run_path);
  const std::vector<scenario::RunCsvRow> rows = scenario::ReadRunCsv(table);
  const std::vector<estimation::ReplayInstant> instants =
      scenario::ReplayInstants(rows, from, to, fo.base_concentration);
  if (instants.empty()) {
    throw io::InputError(a.run_path + ": no pass with adapted = 1" +
                         (from || to ? std::string(" in the window --from/--to") : std::string()));
  }
  const estimation::ReplayFits refits = estimation::FitReplay(instants, configs, fo);
  const std::vector<std::vector<estimation::ReplayFit>>& fits = refits.fits;
  const std::vector<int>& matches = refits.matches;
  const std::vector<estimation::ReplaySummary> sums =
      estimation::SummarizeReplay(configs, instants, fits, out_of_step);

  io::OutputFiles outputs;
  scenario::WriteReplayCsv(outputs.Open({"--out", a.out_path}), configs, instants, fits);

  std::ostringstream md;
  md << estimation::ReplayMarkdown(a.run_path, instants, sums, matches, out_of_step);
  md << "\nwritten to " << a.out_path << "\n";
  WriteSummary(a, md.str(), outputs);
  return kExitOk;
}

int RunStudy(const StudyArgs& a, const ModeFlags& flags) {
  const auto reject = [&a](const std::vector<CLI::Option*>& opts, const char* modes) {
    for (const CLI::Option* o : opts) {
      if (o->count() > 0) {
        throw io::InputError(o->get_name() + " applies to --mode " + modes + " only, not --mode " +
                             a.mode);
      }
    }
  };
  const StudyMode mode = kStudyModeNames.Parse(a.mode, "--mode");
  // Every path before the work (a Monte Carlo takes minutes).
  io::CheckPaths(
      {{"--run", a.run_path}},
      {{"--out", a.out_path}, {"--summary", a.summary_path}, {"--fits-out", a.fits_out}});
  if (mode != StudyMode::kMonteCarlo) reject(flags.monte_carlo, "monte-carlo");
  if (mode != StudyMode::kIdentifiability) reject(flags.identifiability, "identifiability");
  if (mode != StudyMode::kReplay) reject(flags.replay, "replay");
  switch (mode) {
    case StudyMode::kReplay:
      reject(flags.not_replay, "monte-carlo and identifiability");
      return RunReplayMode(a);
    case StudyMode::kMonteCarlo:
      reject(flags.not_monte_carlo, "identifiability and replay");
      return RunMonteCarloMode(a);
    case StudyMode::kIdentifiability:
      for (const CLI::Option* o : flags.not_identifiability) {
        if (o->count() > 0) {
          throw io::InputError(o->get_name() +
                               " does not apply to --mode identifiability: the map uses the pH "
                               "residual (the likelihood) with each of --weight-sets");
        }
      }
      return RunIdentifiabilityMode(a);
  }
  return RunReplayMode(a);
}

}  // namespace

void AddEstimatorStudyCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<StudyArgs>();
  auto flags = std::make_shared<ModeFlags>();
  auto* sub = app.add_subcommand(
      "estimator-study",
      "How well the fictitious acid's (Af, dGf) are identified: Monte Carlo over the pH-meter\n"
      "noise, an identifiability map over midpoint and effluent pH, or refits along a run.");
  sub->footer("Defaults: the thesis's base wastewater and start (" +
              io::FormatDouble(kDefaultWastewater.composition.weak_acid) + "/" +
              io::FormatDouble(kDefaultWastewater.composition.strong_acid) + "/" +
              io::FormatDouble(kDefaultWastewater.composition.salt) + " mol/L, dG " +
              io::FormatDouble(kDefaultWastewater.dg_cal_per_mol) + ", " +
              io::FormatDouble(kDefaultWastewater.temperature_k) + " K, AF " +
              io::FormatDouble(kDefaultOperatingPoint.wastewater_flow_lpm) + ", BF " +
              io::FormatDouble(kDefaultOperatingPoint.base_flow_lpm) + " L/min, split " +
              io::FormatDouble(kDefaultOperatingPoint.split) + ", bc " +
              io::FormatDouble(kDefaultOperatingPoint.base_concentration) +
              "). A CSV (--out) and a Markdown summary "
              "on standard output. See docs/cli.md and docs/estimation.md.");
  sub->add_option("--mode", args->mode, "monte-carlo, identifiability or replay")
      ->type_name("NAME")
      ->check(CLI::IsMember(kStudyModeNames.Names()))
      ->capture_default_str();
  sub->add_option("--out", args->out_path, "output CSV (written whole or not at all)")
      ->required()
      ->type_name("FILE");
  sub->add_option("--summary", args->summary_path, "also write the Markdown summary to FILE")
      ->type_name("FILE")
      ->default_str("(none)");
  // A flag with a value: its type, and the default it captures.
  const auto opt = [&](const char* name, const char* type, std::string& v, const char* help) {
    return sub->add_option(name, v, help)->type_name(type)->capture_default_str();
  };
  flags->not_replay = {
      opt("--weak-acid", "NUMBER", args->weak_acid, "true weak acid HW [mol/L]"),
      opt("--strong-acid", "NUMBER", args->strong_acid, "true strong acid HS [mol/L]"),
      opt("--salt", "NUMBER", args->salt, "true common-ion salt [mol/L]"),
      opt("--dg", "NUMBER", args->dg, "true weak acid's dG [cal/mol]"),
      opt("--temperature", "NUMBER", args->temperature, "influent temperature [K]"),
      opt("--wastewater-flow", "NUMBER", args->wastewater_flow, "AF [L/min]")};
  flags->monte_carlo = {
      opt("--base-flow", "NUMBER", args->base_flow, "monte-carlo: BF [L/min]"),
      opt("--split", "NUMBER", args->split, "monte-carlo: split BF1/BF [-]"),
      opt("--replicates", "INTEGER", args->replicates, "monte-carlo: replicates"),
      opt("--seed", "INTEGER", args->seed, "monte-carlo: seed of PCG64 (stream = replicate)"),
      opt("--noise",
          "NAME",
          args->noise,
          "monte-carlo: rhinehart (the thesis's formula) or box-muller"),
      opt("--readings",
          "NAME",
          args->readings,
          "monte-carlo: filtered (0.6/0.4, the controller's) or raw"),
      opt("--meter-sd", "NUMBER", args->meter_sd, "monte-carlo: pH-meter noise sd [pH]"),
      sub->add_option("--fit-sd", args->fit_sd, "monte-carlo: the pH residual's sd [pH]")
          ->type_name("NUMBER")
          ->default_str("(the readings' sd)"),
      sub->add_option("--fits-out", args->fits_out, "monte-carlo: CSV of every replicate's fit")
          ->type_name("FILE")
          ->default_str("(none)"),
      sub->add_flag("--no-delta", args->no_delta, "monte-carlo: skip the delta-method covariance"),
      sub->add_option("--covariance",
                      args->covariance,
                      "monte-carlo: the Ceres forms' reported covariance (raw, "
                      "residual-variance, propagated or sandwich)")
          ->type_name("NAME")
          ->check(CLI::IsMember(estimation::kCovarianceScalingNames.Names()))
          ->capture_default_str(),
      [&] {
        CLI::Option* o = AddProgressOption(*sub, args->progress, ProgressMode::kNone);
        return o->description("monte-carlo: the replicates done; " + o->get_description());
      }()};
  flags->identifiability = {
      opt("--mid-ph",
          "LIST",
          args->mid_ph,
          "identifiability: midpoint pH positions FIRST:LAST:STEP or a,b,c"),
      opt("--out-ph", "LIST", args->out_ph, "identifiability: effluent pH positions")};
  flags->replay = {
      sub->add_option("--run", args->run_path, "replay: a pmbc run --out CSV (required)")
          ->type_name("FILE")
          ->default_str("(none)"),
      sub->add_option("--from", args->from, "replay: first time [s]")
          ->type_name("NUMBER")
          ->default_str("(first pass)"),
      sub->add_option("--to", args->to, "replay: last time [s]")
          ->type_name("NUMBER")
          ->default_str("(last pass)"),
      sub->add_option("--out-of-step",
                      args->out_of_step,
                      "replay: max |pH_filt - pH_true| beyond which a pass is out of step [pH]")
          ->type_name("NUMBER")
          ->default_str("(3 --ph-sd)")};
  opt("--base-concentration", "NUMBER", args->base_concentration, "titrant bc [mol/L]");
  opt("--setpoint", "NUMBER", args->setpoint, "SSINV's target for BF_sp [pH]");
  flags->not_identifiability = {opt(
      "--forms", "LIST", args->forms, "monte-carlo, replay: estimator forms thesis,inverted,ph")};
  sub->add_option("--weight-sets",
                  args->weight_sets,
                  "weight sets of in,mid,out, one A,B,C per value: repeat the flag "
                  "(or give several, space-separated); the old form a/b/c,a/b/c,... too")
      ->type_name("A,B,C")
      ->default_str("0.333333,0.333333,0.333333 0.25,0.25,0.5 0.1,0.4,0.5");
  flags->not_monte_carlo = {
      opt("--ph-sd", "NUMBER", args->ph_sd, "identifiability, replay: readings' sd [pH]")};
  sub->callback(
      [&action, args, flags] { action = [args, flags] { return RunStudy(*args, *flags); }; });
}

}  // namespace pmbc::app
