#include "model/plant_engine.hpp"

#include <stdexcept>
#include <utility>

#include "model/exact_engine.hpp"
#include "model/ida_engine.hpp"
#include "model/thesis_engine.hpp"

namespace pmbc::model {

EngineFailure::EngineFailure(EngineFailureInfo info)
    : std::runtime_error("engine " + info.engine + ": " + info.call + " failed at t = " +
                         std::to_string(info.time_s) + " s (sample " + std::to_string(info.sample) +
                         "): " + info.flag_name + (info.message.empty() ? "" : ": " + info.message)),
      info_(std::move(info)) {}

EngineKind ParseEngineKind(const std::string& name) {
  if (name == "thesis") return EngineKind::kThesis;
  if (name == "exact") return EngineKind::kExact;
  if (name == "ida") return EngineKind::kIda;
  throw std::invalid_argument("unknown engine '" + name + "'; choose thesis, exact or ida");
}

std::string ToString(EngineKind kind) {
  switch (kind) {
    case EngineKind::kThesis: return "thesis";
    case EngineKind::kExact: return "exact";
    case EngineKind::kIda: return "ida";
  }
  return "thesis";
}

std::optional<std::string> Validate(EngineKind kind, const EngineOptions& o) {
  if (o.euler_substeps < 1) {
    return "Euler substeps " + std::to_string(o.euler_substeps) + " must be >= 1";
  }
  if (kind != EngineKind::kThesis && o.euler_substeps != 1) {
    return "Euler substeps apply to the thesis engine only, not to '" + ToString(kind) + "'";
  }
  if (kind != EngineKind::kIda && !(o.ida == IdaOptions{})) {
    return "IDA options apply to the ida engine only, not to '" + ToString(kind) + "'";
  }
  if (kind == EngineKind::kIda) return Validate(o.ida);
  return std::nullopt;
}

std::unique_ptr<PlantEngine> MakeEngine(EngineKind kind,
                                        const PlantParams& params,
                                        const PlantState& initial,
                                        const EngineOptions& options) {
  if (auto err = Validate(kind, options)) throw std::invalid_argument("MakeEngine: " + *err);
  switch (kind) {
    case EngineKind::kThesis:
      return std::make_unique<ThesisEngine>(params, initial, options.euler_substeps);
    case EngineKind::kExact: return std::make_unique<ExactEngine>(params, initial);
    case EngineKind::kIda: return std::make_unique<IdaEngine>(params, initial, options.ida);
  }
  throw std::invalid_argument("MakeEngine: unknown engine kind");
}

}  // namespace pmbc::model
