// `pmbc replay`: recorded mixer inputs (`pmbc run --record-inputs`) through any engine,
// open loop, plant only; writes the pH and the states at every pass. [docs/cli.md]
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "cli.hpp"
#include "cli_error.hpp"
#include "commands.hpp"
#include "io/atomic_file.hpp"
#include "io/interrupt.hpp"
#include "io/output_files.hpp"
#include "io/paths.hpp"
#include "io/version.hpp"
#include "model/replay.hpp"
#include "run_config.hpp"
#include "scenario/recorded_inputs.hpp"
#include "scenario/run_summary.hpp"
#include "scenario/scenario.hpp"

namespace pmbc::app {
namespace {

struct ReplayConfig {
  InputFile input;  //!< the argument or --in
  std::string engine = "thesis";
  int substeps = 1;
  std::string out_path;
  std::string summary_path;
  bool timing = false;
  FlagValues ida;     //!< the ida engine's flags (keys of [ida])
  FlagValues thesis;  //!< the thesis engine's flags (keys of [thesis])
};

// Opens the inputs file for reading (twice over: checked, then replayed).
std::ifstream OpenInputs(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError("cannot read '" + path + "': no such file or not readable");
  return in;
}

void AppendComposition(std::string& line, const model::MixerState& m) {
  for (double x : {m.composition.weak_acid,
                   m.composition.strong_acid,
                   m.composition.salt,
                   m.composition.base,
                   m.temperature_k}) {
    line += ',';
    line += io::FormatDouble(x);
  }
}

// The states CSV's header: the run CSV's time_s and column names.
std::string StatesCsvHeader(bool blender) {
  std::string csv =
      "time_s,ph_in,ph_mid,ph_out,"
      "weak_acid_mid,strong_acid_mid,salt_mid,base_mid,t_mid_k,"
      "weak_acid_out,strong_acid_out,salt_out,base_out,t_out_k";
  if (blender) csv += ",ph_blend,weak_acid_blend,strong_acid_blend,salt_blend,base_blend,t_blend_k";
  csv += '\n';
  return csv;
}

// Formats the states CSV's row of pass `p` (recorded at `time_s`) into `line`.
void FormatStatesRow(std::string& line, double time_s, const model::ReplayPass& p, bool blender) {
  line.clear();
  line += io::FormatDouble(time_s);
  for (double ph : p.values.ph) {
    line += ',';
    line += io::FormatDouble(ph);
  }
  AppendComposition(line, p.state.mixers[0]);
  AppendComposition(line, p.state.mixers[1]);
  if (blender) {
    line += ',';
    line += io::FormatDouble(p.values.ph_blend);
    AppendComposition(line, p.state.blender);
  }
  line += '\n';
}

}  // namespace

void AddReplayCommand(CLI::App& app, CommandAction& action) {
  auto cfg = std::make_shared<ReplayConfig>();
  auto* sub = app.add_subcommand(
      "replay",
      "Replay recorded mixer inputs (pmbc run --record-inputs) through a plant engine, open\n"
      "loop (no instruments, no controller), and write the pH and the mixer states of every\n"
      "pass. The plant's parameters come from the file's plant columns (docs/cli.md).");
  AddInputFile(*sub, cfg->input, "inputs", "inputs CSV written by pmbc run --record-inputs");
  sub->add_option("--engine", cfg->engine, "plant engine: thesis, exact or ida")
      ->type_name("NAME")
      ->capture_default_str();
  sub->add_option("--substeps",
                  cfg->substeps,
                  "thesis engine only: explicit Euler substeps per 0.2 s sample (dt / n)")
      ->type_name("INTEGER")
      ->capture_default_str();
  sub->add_option("--out", cfg->out_path, "states CSV, one row per pass (columns: docs/cli.md)")
      ->type_name("FILE")
      ->required();
  sub->add_option("--summary",
                  cfg->summary_path,
                  "JSON summary: status, engine counters, the ida settings (docs/cli.md)")
      ->type_name("FILE")
      ->default_str("(none)");
  sub->add_flag("--timing",
                cfg->timing,
                "add the replay's wall-clock time to the summary (not reproducible)");
  AddFlagOptions(*sub, ThesisFlags(), cfg->thesis);
  AddFlagOptions(*sub, IdaFlags(), cfg->ida);
  sub->callback([cfg, &action] {
    FinishInputFile(cfg->input);
    action = [cfg] {
      io::InstallInterruptHandlers();  // checked at every pass
      model::EngineKind kind{};
      try {
        kind = model::ParseEngineKind(cfg->engine);
      } catch (const std::invalid_argument& e) {
        throw io::InputError(std::string("--engine: ") + e.what());
      }
      model::EngineOptions options = model::EulerSubsteps(cfg->substeps);
      {
        // The [ida] keys, with the scenario file's checks and messages.
        scenario::Scenario flags = scenario::BuiltinScenario("step");
        ApplyFlags(flags, IdaFlags(), cfg->ida);
        ApplyFlags(flags, ThesisFlags(), cfg->thesis);
        options.ida = flags.options.engine_options.ida;
        options.thesis_equilibrium = flags.options.engine_options.thesis_equilibrium;
        options.thesis_newton = flags.options.engine_options.thesis_newton;
      }
      if (auto err = model::Validate(kind, options)) {
        throw io::InputError((err->rfind("Euler substeps", 0) == 0 ? "--substeps: " : "") + *err);
      }
      // Every path before any work: the inputs file is read, the outputs are distinct from
      // it and from each other.
      const io::NamedPath out_path{"--out", cfg->out_path};
      const io::NamedPath summary_path{"--summary", cfg->summary_path};
      io::CheckPaths({cfg->input.Named()}, {out_path, summary_path});
      // The inputs, every row checked before the work, then read again row by row as the
      // replay goes (memory independent of the file's length).
      std::ifstream in = OpenInputs(cfg->input.path);
      scenario::CheckInputsCsv(in, cfg->input.path);
      in.clear();
      in.seekg(0);
      scenario::RecordedInputsReader reader(in, cfg->input.path);
      const bool blender = reader.plant().blender;

      // The outputs, all or nothing: the states rows streamed to a temporary as the passes
      // complete, renamed at the end (with the summary) by Commit.
      io::OutputFiles files;
      std::ostream& states = files.Open(out_path);
      std::ostream* summary = cfg->summary_path.empty() ? nullptr : &files.Open(summary_path);
      states << StatesCsvHeader(blender);
      std::string line;
      std::size_t passes = 0;
      model::EngineStats stats;
      std::optional<model::EngineFailureInfo> failure;
      std::string failure_text;
      const auto start = std::chrono::steady_clock::now();
      try {
        const std::unique_ptr<model::PlantEngine> engine =
            model::MakeEngine(kind, reader.plant(), model::ListingInitialState(), options);
        double time_s = 0.0;  // of the pass being replayed, as recorded
        const model::ReplaySource next = [&](model::MixerInputs& inputs) {
          return reader.Next(time_s, inputs);
        };
        stats = model::ReplayEach(next, *engine, [&](std::size_t i, const model::ReplayPass& p) {
          io::ThrowIfInterrupted();
          FormatStatesRow(line, time_s, p, blender);
          states.write(line.data(), static_cast<std::streamsize>(line.size()));
          files.CheckStreams();
          passes = i + 1;
        });
      } catch (const model::ReplayFailure& e) {
        stats = e.partial().stats;  // the passes before the failing sample are written
        failure = e.info();
        failure_text = e.what();
      }
      const double wall_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (summary != nullptr) {
        nlohmann::ordered_json j = scenario::ReplaySummaryJson(cfg->input.path,
                                                               kind,
                                                               options,
                                                               cfg->substeps,
                                                               passes,
                                                               stats,
                                                               blender,
                                                               failure ? &*failure : nullptr);
        if (cfg->timing) j["plant_time_s"] = wall_s;
        *summary << j.dump(2) << "\n";
      }
      files.Commit();
      if (failure) {
        std::cerr << "pmbc: failed: " << failure_text << "; wrote the " << passes
                  << " passes before it\n";
        return kExitFailed;
      }
      std::cout << "pmbc replay: " << passes << " passes through engine " << cfg->engine;
      if (cfg->substeps != 1) std::cout << " (" << cfg->substeps << " Euler substeps)";
      std::cout << ", " << stats.newton_iterations + stats.speciation_iterations
                << " speciation iterations, " << stats.not_converged << " not converged";
      if (kind == model::EngineKind::kIda) {
        std::cout << ", " << stats.ida_steps << " IDA steps, " << stats.ida_error_test_failures
                  << " error-test failures";
      }
      std::cout << "\n";
      return kExitOk;
    };
  });
}

}  // namespace pmbc::app
