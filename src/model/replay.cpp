#include "model/replay.hpp"

#include <memory>

namespace pmbc::model {

ReplayResult Replay(std::span<const MixerInputs> inputs, PlantEngine& engine) {
  ReplayResult r;
  r.passes.reserve(inputs.size());
  for (const MixerInputs& in : inputs) {
    ReplayPass pass;
    try {
      pass.values = engine.Step(in);
    } catch (const EngineFailure& e) {
      r.stats = engine.stats();
      throw ReplayFailure(e, std::move(r));
    }
    pass.state = engine.state();
    r.passes.push_back(pass);
  }
  r.stats = engine.stats();
  return r;
}

ReplayResult Replay(std::span<const MixerInputs> inputs,
                    EngineKind kind,
                    const PlantParams& params,
                    const PlantState& initial,
                    const EngineOptions& options) {
  const std::unique_ptr<PlantEngine> engine = MakeEngine(kind, params, initial, options);
  return Replay(inputs, *engine);
}

}  // namespace pmbc::model
