#include "model/plant_engine.hpp"

#include <stdexcept>

#include "model/thesis_engine.hpp"

namespace pmbc::model {

EngineKind ParseEngineKind(const std::string& name) {
  if (name == "thesis") return EngineKind::kThesis;
  throw std::invalid_argument("unknown engine '" + name + "'; choose thesis");
}

std::string ToString(EngineKind kind) {
  switch (kind) {
    case EngineKind::kThesis: return "thesis";
  }
  return "thesis";
}

std::unique_ptr<PlantEngine> MakeEngine(EngineKind kind,
                                        const PlantParams& params,
                                        const PlantState& initial) {
  switch (kind) {
    case EngineKind::kThesis: return std::make_unique<ThesisEngine>(params, initial);
  }
  throw std::invalid_argument("MakeEngine: unknown engine kind");
}

}  // namespace pmbc::model
