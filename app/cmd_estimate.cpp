// `pmbc estimate`: batch regression of the fictitious acid (Af, dGf) from logged readings,
// with standard errors, profile-likelihood intervals, an identifiability verdict and the
// fitted titration curve. [docs/cli.md, docs/estimation.md]
//
// Input: a point log (columns point = in|mid|out, ph, base_mol_per_l, temperature_k, and
// optionally time_s, dilution) or a `pmbc run --out` CSV (ph_*_filt, e_*_est, t_in_k and
// t_out_k, the filtered flows and the split, as the controller fitted them).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "cli_error.hpp"
#include "commands.hpp"
#include "common/name_table.hpp"
#include "control/supervisor.hpp"
#include "estimation/batch_estimate.hpp"
#include "estimation/estimator_ceres.hpp"
#include "estimation/estimator_thesis.hpp"
#include "estimation/fictitious_acid.hpp"
#include "estimation/identifiability.hpp"
#include "flag_values.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/interrupt.hpp"
#include "io/output_files.hpp"
#include "io/paths.hpp"
#include "model/water.hpp"
#include "progress.hpp"
#include "scenario/estimate_csv.hpp"
#include "scenario/run_csv.hpp"

namespace pmbc::app {
namespace {

//! A point log without a dilution column: the dilution from the base, or none (--dilution).
enum class Dilution { kFromBase, kNone };
constexpr NameTable<Dilution> kDilutionNames{
    {{Dilution::kFromBase, "from-base"}, {Dilution::kNone, "none"}}};

struct EstimateArgs {
  InputFile input;  //!< the argument or --in
  std::string out_path;
  std::string curve_path;
  std::string from;
  std::string to;
  bool by_time = false;
  bool adapted_only = false;
  bool skip_bad_rows = false;
  bool allow_extrapolation = false;
  std::string estimator = "ceres";
  std::string residual = "ph";
  std::string weights = "0.333333,0.333333,0.333333";
  std::string ph_sd = io::FormatDouble(estimation::kFilteredPhSd);
  std::string covariance;  // empty: the library's default (propagated)
  std::string start = "closed-form";
  std::string base_concentration = "0.1";
  std::string dilution = "from-base";
  std::string curve_points = "201";
  std::string progress = "auto";
  bool ceres_only_given = false;  // --residual, --covariance or --start given
};

// The settings, checked.
struct Settings {
  std::optional<double> from, to;
  bool thesis = false;
  estimation::EstimatorOptions ceres;
  std::array<double, 3> weights{};
  double ph_sd = estimation::kFilteredPhSd;
  double base_concentration = 0.1;
  bool dilution_from_base = true;
  int curve_points = 201;
  ProgressMode progress = ProgressMode::kAuto;
};

Settings CheckSettings(const EstimateArgs& a) {
  Settings s;
  if (!a.from.empty()) s.from = FlagNumber("--from", a.from);
  if (!a.to.empty()) s.to = FlagNumber("--to", a.to);
  if (s.from && s.to && *s.to < *s.from) {
    throw io::InputError("--to: " + a.to + " s is before --from (" + a.from + " s)");
  }
  s.thesis = control::ParseEstimatorKind(a.estimator) == control::EstimatorKind::kThesis;
  if (s.thesis && a.ceres_only_given) {
    throw io::InputError(
        "--residual, --covariance and --start apply to --estimator ceres; AdaptPar minimises "
        "the inverted residual from the controller's previous model");
  }
  s.ceres.residual = estimation::ParseResidualKind(a.residual);
  s.weights = ParseWeightSet("--weights", a.weights, ',');
  s.ceres.weights = s.weights;
  s.ph_sd = FlagNumberAtMost("--ph-sd", a.ph_sd, kMaxPhSd, "pH", "the pH scale's width");
  if (!(s.ph_sd > 0.0)) throw io::InputError("--ph-sd: " + a.ph_sd + " must be > 0 pH");
  s.ceres.ph_sd = s.ph_sd;
  if (!a.covariance.empty()) {
    s.ceres.covariance_scaling =
        estimation::kCovarianceScalingNames.Parse(a.covariance, "--covariance");
  }
  s.ceres.start = estimation::kStartNames.Parse(a.start, "--start");
  s.base_concentration = FlagNumberAtMost("--base-concentration",
                                          a.base_concentration,
                                          kMaxBaseConcentrationMolPerL,
                                          "mol/L",
                                          "plant.base_concentration's range");
  if (!(s.base_concentration > 0.0)) {
    throw io::InputError("--base-concentration: " + a.base_concentration + " must be > 0 mol/L");
  }
  s.dilution_from_base = kDilutionNames.Parse(a.dilution, "--dilution") == Dilution::kFromBase;
  s.curve_points = static_cast<int>(FlagInteger("--curve-points", a.curve_points, 2, 100000));
  s.progress = ParseProgressMode(a.progress);
  return s;
}

scenario::EstimateReadOptions ReadOptions(const Settings& s, const EstimateArgs& a) {
  return {.from = s.from,
          .to = s.to,
          .by_time = a.by_time,
          .adapted_only = a.adapted_only,
          .skip_bad_rows = a.skip_bad_rows,
          .allow_extrapolation = a.allow_extrapolation,
          .dilution_from_base = s.dilution_from_base,
          .base_concentration = s.base_concentration,
          .weights = s.weights,
          .on_skip = [](const std::string& problem) {
            std::cerr << "pmbc estimate: warning: skipped: " << problem << "\n";
          }};
}

std::string Sig(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

int RunEstimate(const EstimateArgs& a) {
  io::InstallInterruptHandlers();  // checked before every fit
  const Settings s = CheckSettings(a);
  // Every path before any work: the outputs are distinct from the input and each other.
  io::CheckPaths({a.input.Named()}, {{"--out", a.out_path}, {"--curve", a.curve_path}});
  const io::CsvTable table = io::ReadCsvFile(a.input.path);
  const bool run_csv = scenario::IsRunCsv(table);
  if (!run_csv && a.adapted_only) {
    throw io::InputError("--adapted-only: " + a.input.path +
                         " is not a pmbc run CSV (no ph_in_filt ... adapted columns)");
  }
  if (!run_csv && s.thesis) {
    throw io::InputError("--estimator thesis: AdaptPar needs the controller's flows and split; " +
                         a.input.path +
                         " is a point log, not a pmbc run CSV; use --estimator ceres");
  }
  int skipped = 0;
  const scenario::EstimateReadOptions read = ReadOptions(s, a);
  const std::vector<estimation::ReadingGroup> groups =
      run_csv ? scenario::RunCsvGroups(table, read, skipped)
              : scenario::PointLogGroups(table, read, skipped);
  if (groups.empty()) {
    throw io::InputError(
        a.input.path + ": no readings to fit" +
        (s.from || s.to ? std::string(" in the window --from/--to") : std::string()) +
        (a.adapted_only ? std::string(" with adapted = 1") : std::string()));
  }
  if (s.thesis) {
    for (const estimation::ReadingGroup& g : groups) {
      if (!g.run_data) {
        throw io::InputError(
            "--estimator thesis fits the three readings of one pass; the window holds " +
            std::to_string(g.readings.size() / 3) +
            " passes: use --by-time, or a window of one pass");
      }
    }
  }
  const estimation::BatchFitOptions fit{
      .thesis = s.thesis, .ceres = s.ceres, .weights = s.weights, .ph_sd = s.ph_sd};

  // The outputs, all or nothing: each fit's row (and its curve) streamed to the temporaries
  // as the fit completes, renamed at the end by Commit.
  io::OutputFiles files;
  std::ostream& out = files.Open({"--out", a.out_path});
  std::ostream* curve_out = a.curve_path.empty() ? nullptr : &files.Open({"--curve", a.curve_path});
  io::WriteCsvRow(out, scenario::EstimateColumns());
  if (curve_out != nullptr) {
    io::WriteCsvRow(*curve_out, {"from_s", "to_s", "base_mol_per_l", "dilution", "ph", "ph_se"});
  }
  const scenario::CurveOptions curve{.base_concentration = s.base_concentration,
                                     .dilution_from_base = s.dilution_from_base,
                                     .points = s.curve_points};
  const std::string residual = s.thesis ? std::string("inverted") : a.residual;
  int n_est = 0, n_not = 0, n_no = 0;
  std::optional<estimation::BatchOutcome> last;  // the outcome, when there is one fit
  // On standard error only: the outputs do not depend on it.
  Progress progress(
      static_cast<int>(groups.size()), s.progress, QuietOffTerminal("pmbc estimate", "fits"));
  int fitted = 0;
  for (const estimation::ReadingGroup& g : groups) {
    io::ThrowIfInterrupted();
    estimation::BatchOutcome o = estimation::FitGroup(g, fit);
    io::WriteCsvRow(out, scenario::EstimateCells(o, a.estimator, residual, s.weights));
    if (curve_out != nullptr && o.result == "estimate")
      scenario::WriteCurveRows(*curve_out, o, curve);
    files.CheckStreams();
    (o.result == "estimate" ? n_est : o.result == "not_identifiable" ? n_not : n_no)++;
    last = std::move(o);
    progress.Update(++fitted);
  }
  progress.Finish();
  files.Commit();

  int n_read = 0;
  for (const estimation::ReadingGroup& g : groups) n_read += static_cast<int>(g.readings.size());
  std::cout << "pmbc estimate: " << a.input.path << " (" << (run_csv ? "pmbc run CSV" : "point log")
            << "), " << n_read << " readings in " << groups.size()
            << (groups.size() == 1 ? " fit" : " fits") << "; " << a.estimator
            << (s.thesis ? "" : " " + a.residual) << ", weights " << a.weights;
  if (skipped > 0) std::cout << "; " << skipped << " bad rows skipped";
  std::cout << "\n";
  if (groups.size() == 1) {
    const estimation::BatchOutcome& o = *last;
    if (o.result == "estimate") {
      std::cout << "  Af  = " << Sig(o.acid.af, 6) << " mol/L"
                << (std::isfinite(o.af_se) ? " (SE " + Sig(o.af_se, 3) + ")" : "") << "\n"
                << "  dGf = " << Sig(o.acid.dgf, 6) << " cal/mol"
                << (std::isfinite(o.dgf_se) ? " (SE " + Sig(o.dgf_se, 3) + ")" : "") << "\n";
      if (o.id.dgf.ok) {
        std::cout << "  95 % profile-likelihood intervals (pH residual): Af "
                  << Sig(o.id.af.lower, 4) << "-" << Sig(o.id.af.upper, 4) << " mol/L, dGf "
                  << Sig(o.id.dgf.lower, 5) << "-" << Sig(o.id.dgf.upper, 5) << " cal/mol\n";
      }
    } else {
      std::cout << "  " << (o.result == "not_identifiable" ? "" : "no estimate: ") << o.reason
                << "\n";
    }
  } else {
    std::cout << "  " << n_est << " estimates, " << n_not << " not identifiable, " << n_no
              << " without an estimate\n";
  }
  std::cout << "  written to " << a.out_path << (a.curve_path.empty() ? "" : " and " + a.curve_path)
            << "\n";
  return kExitOk;
}

}  // namespace

void AddEstimateCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<EstimateArgs>();
  auto* sub = app.add_subcommand(
      "estimate",
      "Batch regression of the fictitious acid (Af, dGf) from logged readings: estimates with\n"
      "standard errors, profile-likelihood intervals, an identifiability verdict, and the\n"
      "fitted titration curve.");
  sub->footer(
      "Input: a point log (point = in|mid|out, ph, base_mol_per_l, temperature_k; optional "
      "time_s, dilution) or a pmbc run CSV (ph_*_filt, e_*_est, t_in_k, t_out_k, filtered "
      "flows, split; a PI run's too: its af_fict is nan).\nThe exit code is 0 also when the "
      "fit is not identifiable (see the result column). See docs/cli.md.");
  AddInputFile(*sub, args->input, "input", "input CSV: a point log or a pmbc run CSV");
  sub->add_option("--out", args->out_path, "estimates CSV (written whole or not at all)")
      ->required()
      ->type_name("FILE");
  sub->add_option("--curve", args->curve_path, "fitted titration curve CSV")
      ->type_name("FILE")
      ->default_str("(none)");
  sub->add_option("--from", args->from, "window start, time_s >= FROM [s]")
      ->type_name("NUMBER")
      ->default_str("(first row)");
  sub->add_option("--to", args->to, "window end, time_s <= TO [s]")
      ->type_name("NUMBER")
      ->default_str("(last row)");
  sub->add_flag("--by-time",
                args->by_time,
                "one fit per instant (rows with the same time_s; each row of a run CSV)");
  sub->add_flag("--adapted-only",
                args->adapted_only,
                "run CSV: only the passes where the controller's estimator ran (adapted = 1)");
  sub->add_flag("--skip-bad-rows",
                args->skip_bad_rows,
                "skip bad rows (each reported on stderr) instead of stopping at the first");
  sub->add_flag("--allow-extrapolation",
                args->allow_extrapolation,
                "point log: accept temperatures outside 273-333 K [W89 App. A]");
  sub->add_option("--estimator", args->estimator, "ceres or thesis (AdaptPar; run CSV)")
      ->type_name("NAME")
      ->check(CLI::IsMember(control::kEstimatorNames.Names()))
      ->capture_default_str();
  CLI::Option* residual = sub->add_option("--residual", args->residual, "ceres: ph or inverted")
                              ->type_name("NAME")
                              ->check(CLI::IsMember(estimation::kResidualNames.Names()))
                              ->capture_default_str();
  sub->add_option("--weights", args->weights, "weights of in,mid,out (a,b,c)")
      ->capture_default_str()
      ->type_name("A,B,C");
  sub->add_option("--ph-sd", args->ph_sd, "sd of the readings [pH] (the filtered readings')")
      ->type_name("NUMBER")
      ->capture_default_str();
  CLI::Option* covariance =
      sub->add_option("--covariance",
                      args->covariance,
                      "raw, residual-variance, propagated (the readings' sd through the "
                      "residual) or sandwich (robust)")
          ->type_name("NAME")
          ->default_str("propagated")
          ->check(CLI::IsMember(estimation::kCovarianceScalingNames.Names()));
  CLI::Option* start =
      sub->add_option("--start",
                      args->start,
                      "closed-form or previous (run CSV: the controller's model before; for a PI "
                      "run, the listing's initial model)")
          ->type_name("NAME")
          ->check(CLI::IsMember(estimation::kStartNames.Names()))
          ->capture_default_str();
  sub->add_option("--base-concentration",
                  args->base_concentration,
                  "titrant bc [mol/L]: dilution 1 - e/bc and the curve")
      ->type_name("NUMBER")
      ->capture_default_str();
  sub->add_option("--dilution",
                  args->dilution,
                  "point log without a dilution column: from-base (1 - e/bc) or none (1)")
      ->type_name("NAME")
      ->check(CLI::IsMember(kDilutionNames.Names()))
      ->capture_default_str();
  sub->add_option("--curve-points", args->curve_points, "points of the curve, 2-100000")
      ->type_name("INTEGER")
      ->capture_default_str();
  AddProgressOption(*sub, args->progress, ProgressMode::kNone);
  sub->callback([&action, args, residual, covariance, start] {
    FinishInputFile(args->input);
    args->ceres_only_given = residual->count() > 0 || covariance->count() > 0 || start->count() > 0;
    action = [args] { return RunEstimate(*args); };
  });
}

}  // namespace pmbc::app
