// `pmbc run`: one closed-loop run of a built-in scenario, CSV of every pass and a JSON summary.
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "atomic_file.hpp"
#include "cli_error.hpp"
#include "commands.hpp"
#include "control/closed_loop.hpp"
#include "inputs_csv.hpp"
#include "model/random.hpp"
#include "run_config.hpp"

namespace pmbc::app {
namespace {

// The CSV columns, in order: see docs/cli.md.
constexpr const char* kColumns[] = {
    "time_s",         "ph_in",          "ph_mid",         "ph_out",          "ph_in_meas",
    "ph_mid_meas",    "ph_out_meas",    "ph_in_filt",     "ph_mid_filt",     "ph_out_filt",
    "base_flow_sp_lpm", "base_flow_lpm", "split",         "af_fict",         "dg_fict",
    "iae",            "weak_acid_in",   "strong_acid_in", "salt_in",         "dg_in",
    "t_in_k",         "af_lpm",         "t_mid_k",        "t_out_k",         "e_mid_est",
    "e_out_est",      "af_filt_lpm",    "bf_filt_lpm",    "sv",              "ph_ss_target",
    "control",        "adapted"};

void AppendRow(std::string& out, const control::PassRecord& r, bool blender) {
  const double v[] = {r.time_s,
                      r.ph[0],
                      r.ph[1],
                      r.ph[2],
                      r.ph_measured[0],
                      r.ph_measured[1],
                      r.ph_measured[2],
                      r.ph_filtered[0],
                      r.ph_filtered[1],
                      r.ph_filtered[2],
                      r.base_flow_sp_lpm,
                      r.base_flow_lpm,
                      r.split,
                      r.af_fict,
                      r.dg_fict,
                      r.iae,
                      r.influent.composition.weak_acid,
                      r.influent.composition.strong_acid,
                      r.influent.composition.salt,
                      r.influent.dg_cal_per_mol,
                      r.influent.temperature_k,
                      r.influent.flow_lpm,
                      r.t_mid_k,
                      r.t_out_k,
                      r.e_mid_est,
                      r.e_out_est,
                      r.wastewater_flow_filt_lpm,
                      r.base_flow_filt_lpm,
                      r.sv,
                      r.ph_ss_target};
  bool first = true;
  for (double x : v) {
    if (!first) out += ',';
    first = false;
    out += FormatDouble(x);
  }
  out += r.control_instant ? ",1" : ",0";
  out += r.adapted ? ",1" : ",0";
  if (blender) out += "," + FormatDouble(r.ph_blend);
  out += '\n';
}

}  // namespace

void AddRunCommand(CLI::App& app, CommandAction& action) {
  auto cfg = std::make_shared<RunConfig>();
  auto* sub = app.add_subcommand(
      "run",
      "Run one closed loop (plant, instruments, PMBC controller) and write the CSV of every\n"
      "0.2 s pass and a JSON summary. Defaults: the base-case controller of section 6.1.");
  AddRunConfigOptions(*sub, *cfg);
  sub->add_option("--out", cfg->csv_path, "CSV of every pass (columns: docs/cli.md)");
  sub->add_option("--summary", cfg->summary_path, "JSON summary of the run");
  sub->add_option("--record-inputs", cfg->inputs_path,
                  "CSV of the mixers' inputs of every pass, for pmbc replay (docs/cli.md)");
  sub->add_flag("--timing", cfg->timing, "add the wall-clock time to the summary (not reproducible)");
  sub->callback([cfg, &action] {
    action = [cfg] {
      const RunSetup setup = MakeRunSetup(*cfg);
      std::unique_ptr<model::RandomStream> rng =
          model::MakeRandomStream(setup.scenario.rng, setup.scenario.seed);
      std::string csv;
      if (!cfg->csv_path.empty()) {
        const int passes = control::PassCount(setup.options());
        csv.reserve(static_cast<std::size_t>(passes) * 480);
        bool first = true;
        for (const char* c : kColumns) {
          if (!first) csv += ',';
          first = false;
          csv += c;
        }
        if (setup.options().plant.blender) csv += ",ph_blend";
        csv += '\n';
      }
      std::string inputs;
      if (!cfg->inputs_path.empty()) {
        inputs.reserve(static_cast<std::size_t>(control::PassCount(setup.options())) * 260);
        inputs = InputsCsvHeader();
      }
      const auto start = std::chrono::steady_clock::now();
      control::PassObserver observer;
      const bool blender = setup.options().plant.blender;
      if (!cfg->csv_path.empty() || !cfg->inputs_path.empty()) {
        const model::PlantParams& plant = setup.options().plant;
        observer = [&csv, &inputs, &plant, cfg, blender](const control::PassRecord& r) {
          if (!cfg->csv_path.empty()) AppendRow(csv, r, blender);
          if (!cfg->inputs_path.empty()) inputs += InputsCsvRow(r, plant);
        };
      }
      control::ClosedLoopSummary s;
      std::optional<model::EngineFailureInfo> failure;
      std::string failure_text;
      try {
        s = control::RunClosedLoop(setup.options(), *rng, observer);
      } catch (const control::ClosedLoopFailure& e) {
        // The rows of the completed passes are in csv and inputs: write them, and say why.
        s = e.summary();
        failure = e.info();
        failure_text = e.what();
      }
      const double wall_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

      nlohmann::ordered_json j = SummaryJson(*cfg, setup, s, failure ? &*failure : nullptr);
      if (cfg->timing) {
        j["wall_time_s"] = wall_s;
        j["plant_time_s"] = s.plant_time_s;
      }
      if (!cfg->csv_path.empty()) {
        WriteFileAtomically(cfg->csv_path, [&csv](std::ostream& os) { os << csv; });
      }
      if (!cfg->inputs_path.empty()) {
        WriteFileAtomically(cfg->inputs_path, [&inputs](std::ostream& os) { os << inputs; });
      }
      if (!cfg->summary_path.empty()) {
        const std::string text = j.dump(2) + "\n";
        WriteFileAtomically(cfg->summary_path, [&text](std::ostream& os) { os << text; });
      }
      const Scenario& sc = setup.scenario;
      if (failure) {
        std::cerr << "pmbc: failed: " << failure_text << "; wrote the " << s.passes
                  << " passes before it\n";
        return kExitFailed;
      }
      std::cout << "pmbc run: scenario " << sc.name << ", engine " << model::ToString(sc.options.engine)
                << ", controller " << control::ToString(sc.options.controller_kind) << ", seed "
                << sc.seed << " (" << model::ToString(sc.rng) << "): IAE "
                << FormatDouble(std::round(s.iae * 10.0) / 10.0) << " (200 s to end), "
                << s.parameterization_episodes << " parameterization episodes, ";
      if (setup.options().controller.estimator_kind == control::EstimatorKind::kThesis) {
        std::cout << s.adaptpar_calls << " AdaptPar calls\n";
      } else {
        std::cout << s.fits.Total() << " Ceres fits (" << s.fits.converged << " converged, "
                  << s.fits.on_bound << " on a bound, " << s.fits.rank_deficient
                  << " rank-deficient, " << s.fits.failed << " failed)\n";
      }
      return kExitOk;
    };
  });
}

}  // namespace pmbc::app
