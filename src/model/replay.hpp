// Open-loop replay: recorded mixer inputs, one per pass, through any engine. Only the
// plant is integrated (no instruments, no controller, no random draws), so two engines
// can be compared pointwise on identical inputs. [docs/engines.md]
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <utility>
#include <vector>

#include "model/mixer.hpp"
#include "model/plant_engine.hpp"

namespace pmbc::model {

//! The plant after one replayed pass.
struct ReplayPass {
  PointValues values;  //!< pH and temperatures at the end of the pass
  PlantState state;    //!< the engine's state at the end of the pass
};

//! A whole replay: one ReplayPass per input, in order, and the engine's counters.
struct ReplayResult {
  std::vector<ReplayPass> passes;
  EngineStats stats;
};

//! The engine failed during a replay: the passes before the failing sample, and why.
class ReplayFailure : public EngineFailure {
 public:
  ReplayFailure(const EngineFailure& failure, ReplayResult partial)
      : EngineFailure(failure.info()), partial_(std::move(partial)) {}
  //! The completed passes (partial().passes.size() == info().sample) and the counters.
  const ReplayResult& partial() const { return partial_; }

 private:
  ReplayResult partial_;
};

//! Called after each replayed pass with its index in the inputs and its values and state.
using ReplayObserver = std::function<void(std::size_t pass, const ReplayPass&)>;

//! Steps `engine` once per element of `inputs` (each held constant over one sample).
//! Throws ReplayFailure when the engine fails.
ReplayResult Replay(std::span<const MixerInputs> inputs, PlantEngine& engine);

//! As Replay, handing each pass to `observer` instead of keeping it (memory independent of
//! the number of passes); returns the engine's counters. Throws ReplayFailure when the
//! engine fails: its partial() holds the counters and no passes (the observer has seen
//! info().sample of them), and what `observer` throws.
EngineStats ReplayEach(std::span<const MixerInputs> inputs,
                       PlantEngine& engine,
                       const ReplayObserver& observer);

//! Where a replay takes its inputs, one pass at a time: fills in the next pass's inputs and
//! returns true, or returns false when there are no more.
using ReplaySource = std::function<bool(MixerInputs&)>;

//! As ReplayEach above, taking the inputs one at a time from `next` (memory independent of
//! the number of inputs too); pass i is the i-th input `next` gave. What `next` throws is
//! passed on.
EngineStats ReplayEach(const ReplaySource& next,
                       PlantEngine& engine,
                       const ReplayObserver& observer);

//! As above with a new engine of `kind` for the plant `params`, from `initial`.
ReplayResult Replay(std::span<const MixerInputs> inputs,
                    EngineKind kind,
                    const PlantParams& params,
                    const PlantState& initial = ListingInitialState(),
                    const EngineOptions& options = {});

}  // namespace pmbc::model
