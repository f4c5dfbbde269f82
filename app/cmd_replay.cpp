// `pmbc replay`: recorded mixer inputs (`pmbc run --record-inputs`) through any engine,
// open loop, plant only; writes the pH and the states at every pass. [docs/cli.md]
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "atomic_file.hpp"
#include "cli_error.hpp"
#include "commands.hpp"
#include "inputs_csv.hpp"
#include "model/replay.hpp"

namespace pmbc::app {
namespace {

struct ReplayConfig {
  std::string inputs_path;
  std::string engine = "thesis";
  int substeps = 1;
  std::string out_path;
};

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path + "': no such file or not readable");
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw InputError("reading '" + path + "' failed");
  return os.str();
}

void AppendComposition(std::string& line, const model::MixerState& m) {
  for (double x : {m.composition.weak_acid, m.composition.strong_acid, m.composition.salt,
                   m.composition.base, m.temperature_k}) {
    line += ',';
    line += FormatDouble(x);
  }
}

// The states CSV: one row per pass, the run CSV's time_s and column names.
std::string StatesCsv(const RecordedInputs& rec, const model::ReplayResult& r) {
  const bool blender = rec.plant.blender;
  std::string csv =
      "time_s,ph_in,ph_mid,ph_out,"
      "weak_acid_mid,strong_acid_mid,salt_mid,base_mid,t_mid_k,"
      "weak_acid_out,strong_acid_out,salt_out,base_out,t_out_k";
  if (blender) csv += ",ph_blend,weak_acid_blend,strong_acid_blend,salt_blend,base_blend,t_blend_k";
  csv += '\n';
  csv.reserve(r.passes.size() * (blender ? 420 : 300));
  for (std::size_t i = 0; i < r.passes.size(); ++i) {
    const model::ReplayPass& p = r.passes[i];
    csv += FormatDouble(rec.time_s[i]);
    for (double ph : p.values.ph) {
      csv += ',';
      csv += FormatDouble(ph);
    }
    AppendComposition(csv, p.state.mixers[0]);
    AppendComposition(csv, p.state.mixers[1]);
    if (blender) {
      csv += ',';
      csv += FormatDouble(p.values.ph_blend);
      AppendComposition(csv, p.state.blender);
    }
    csv += '\n';
  }
  return csv;
}

}  // namespace

void AddReplayCommand(CLI::App& app, CommandAction& action) {
  auto cfg = std::make_shared<ReplayConfig>();
  auto* sub = app.add_subcommand(
      "replay",
      "Replay recorded mixer inputs (pmbc run --record-inputs) through a plant engine, open\n"
      "loop (no instruments, no controller), and write the pH and the mixer states of every\n"
      "pass. The plant's parameters come from the file's plant columns (docs/cli.md).");
  sub->add_option("inputs", cfg->inputs_path, "inputs CSV written by pmbc run --record-inputs")
      ->required();
  sub->add_option("--engine", cfg->engine, "plant engine: thesis or exact")->capture_default_str();
  sub->add_option("--substeps", cfg->substeps,
                  "thesis engine only: explicit Euler substeps per 0.2 s sample (dt / n)")
      ->capture_default_str();
  sub->add_option("--out", cfg->out_path, "states CSV, one row per pass (columns: docs/cli.md)")
      ->required();
  sub->callback([cfg, &action] {
    action = [cfg] {
      model::EngineKind kind{};
      try {
        kind = model::ParseEngineKind(cfg->engine);
      } catch (const std::invalid_argument& e) {
        throw InputError(std::string("--engine: ") + e.what());
      }
      model::EngineOptions options = model::EulerSubsteps(cfg->substeps);
      if (auto err = model::Validate(kind, options)) throw InputError("--substeps: " + *err);
      const RecordedInputs rec = ParseInputsCsv(ReadWholeFile(cfg->inputs_path), cfg->inputs_path);
      const model::ReplayResult r =
          model::Replay(rec.inputs, kind, rec.plant, model::ListingInitialState(), options);
      const std::string csv = StatesCsv(rec, r);
      WriteFileAtomically(cfg->out_path, [&csv](std::ostream& os) { os << csv; });
      std::cout << "pmbc replay: " << r.passes.size() << " passes through engine " << cfg->engine;
      if (cfg->substeps != 1) std::cout << " (" << cfg->substeps << " Euler substeps)";
      std::cout << ", " << r.stats.newton_iterations + r.stats.speciation_iterations
                << " speciation iterations, " << r.stats.not_converged << " not converged\n";
      return kExitOk;
    };
  });
}

}  // namespace pmbc::app
