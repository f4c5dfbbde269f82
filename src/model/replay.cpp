#include "model/replay.hpp"

#include <memory>

namespace pmbc::model {

EngineStats ReplayEach(const ReplaySource& next,
                       PlantEngine& engine,
                       const ReplayObserver& observer) {
  MixerInputs inputs;
  for (std::size_t i = 0; next(inputs); ++i) {
    ReplayPass pass;
    try {
      pass.values = engine.Step(inputs);
    } catch (const EngineFailure& e) {
      ReplayResult counters;
      counters.stats = engine.stats();
      throw ReplayFailure(e, std::move(counters));
    }
    pass.state = engine.state();
    observer(i, pass);
  }
  return engine.stats();
}

EngineStats ReplayEach(std::span<const MixerInputs> inputs,
                       PlantEngine& engine,
                       const ReplayObserver& observer) {
  std::size_t k = 0;
  const ReplaySource next = [&inputs, &k](MixerInputs& in) {
    if (k == inputs.size()) return false;
    in = inputs[k++];
    return true;
  };
  return ReplayEach(next, engine, observer);
}

ReplayResult Replay(std::span<const MixerInputs> inputs, PlantEngine& engine) {
  ReplayResult r;
  r.passes.reserve(inputs.size());
  try {
    r.stats = ReplayEach(
        inputs, engine, [&r](std::size_t, const ReplayPass& pass) { r.passes.push_back(pass); });
  } catch (const ReplayFailure& e) {
    r.stats = e.partial().stats;
    throw ReplayFailure(e, std::move(r));
  }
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
