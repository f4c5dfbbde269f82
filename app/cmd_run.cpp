// `pmbc run`: one closed-loop run of a built-in scenario, CSV of every pass and a JSON summary.
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_error.hpp"
#include "commands.hpp"
#include "control/closed_loop.hpp"
#include "io/atomic_file.hpp"
#include "model/random.hpp"
#include "run_config.hpp"
#include "scenario/recorded_inputs.hpp"
#include "scenario/run_csv.hpp"
#include "scenario/run_summary.hpp"

namespace pmbc::app {

void AddRunCommand(CLI::App& app, CommandAction& action) {
  auto cfg = std::make_shared<RunConfig>();
  auto* sub = app.add_subcommand(
      "run",
      "Run one closed loop (plant, instruments, PMBC controller) and write the CSV of every\n"
      "0.2 s pass and a JSON summary. Defaults: the base-case controller of section 6.1.");
  AddRunConfigOptions(*sub, *cfg);
  sub->add_option("--out", cfg->csv_path, "CSV of every pass (columns: docs/cli.md)");
  sub->add_option("--summary", cfg->summary_path, "JSON summary of the run");
  sub->add_option("--record-inputs",
                  cfg->inputs_path,
                  "CSV of the mixers' inputs of every pass, for pmbc replay (docs/cli.md)");
  sub->add_flag(
      "--timing", cfg->timing, "add the wall-clock time to the summary (not reproducible)");
  sub->callback([cfg, &action] {
    action = [cfg] {
      const RunSetup setup = MakeRunSetup(*cfg);
      std::unique_ptr<model::RandomStream> rng =
          model::MakeRandomStream(setup.scenario.rng, setup.scenario.seed);
      std::string csv;
      if (!cfg->csv_path.empty()) {
        const int passes = control::PassCount(setup.options());
        csv = scenario::RunCsvHeader(setup.options().plant.blender);
        csv.reserve(static_cast<std::size_t>(passes) * 480);
      }
      std::string inputs;
      if (!cfg->inputs_path.empty()) {
        inputs.reserve(static_cast<std::size_t>(control::PassCount(setup.options())) * 260);
        inputs = scenario::InputsCsvHeader();
      }
      const auto start = std::chrono::steady_clock::now();
      control::PassObserver observer;
      const bool blender = setup.options().plant.blender;
      if (!cfg->csv_path.empty() || !cfg->inputs_path.empty()) {
        const model::PlantParams& plant = setup.options().plant;
        observer = [&csv, &inputs, &plant, cfg, blender](const control::PassRecord& r) {
          if (!cfg->csv_path.empty()) scenario::AppendRunCsvRow(csv, r, blender);
          if (!cfg->inputs_path.empty()) inputs += scenario::InputsCsvRow(r, plant);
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

      nlohmann::ordered_json j =
          scenario::SummaryJson(cfg->scenario, setup.scenario, s, failure ? &*failure : nullptr);
      if (cfg->timing) {
        j["wall_time_s"] = wall_s;
        j["plant_time_s"] = s.plant_time_s;
      }
      if (!cfg->csv_path.empty()) {
        io::WriteFileAtomically(cfg->csv_path, [&csv](std::ostream& os) { os << csv; });
      }
      if (!cfg->inputs_path.empty()) {
        io::WriteFileAtomically(cfg->inputs_path, [&inputs](std::ostream& os) { os << inputs; });
      }
      if (!cfg->summary_path.empty()) {
        const std::string text = j.dump(2) + "\n";
        io::WriteFileAtomically(cfg->summary_path, [&text](std::ostream& os) { os << text; });
      }
      const scenario::Scenario& sc = setup.scenario;
      if (failure) {
        std::cerr << "pmbc: failed: " << failure_text << "; wrote the " << s.passes
                  << " passes before it\n";
        return kExitFailed;
      }
      std::cout << "pmbc run: scenario " << sc.name << ", engine "
                << model::ToString(sc.options.engine) << ", controller "
                << control::ToString(sc.options.controller_kind) << ", seed " << sc.seed << " ("
                << model::ToString(sc.rng) << "): IAE "
                << io::FormatDouble(std::round(s.iae * 10.0) / 10.0) << " (200 s to end), "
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
