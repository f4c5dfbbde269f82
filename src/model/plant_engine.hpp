// The plant engines' common interface: an engine advances the mixers over one sample and
// solves the equilibrium at the measured points. [SPEC 1.2]
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "model/mixer.hpp"

namespace pmbc::model {

//! True values at the three points after one pass: influent, midpoint, effluent; and the
//! blender's, when the plant has one (NaN otherwise).
struct PointValues {
  std::array<double, 3> ph{};             //!< [-]
  std::array<double, 3> temperature_k{};  //!< [K]
  double ph_blend = std::numeric_limits<double>::quiet_NaN();             //!< [-]
  double temperature_blend_k = std::numeric_limits<double>::quiet_NaN();  //!< [K]
};

//! Work counters of an engine over a run.
struct EngineStats {
  long long steps = 0;               //!< passes [-]
  long long newton_iterations = 0;   //!< accepted Newton steps, all points [-]
  long long singular_restarts = 0;   //!< det = 0 restarts [-]
  long long negative_restarts = 0;   //!< [H+] < 0 restarts [-]
  long long not_converged = 0;       //!< solves that hit their iteration cap [-]
  long long speciation_iterations = 0;  //!< robust SolveSpeciation iterations, all points [-]
};

//! An engine advances the mixers over one sample with the inputs held constant and returns
//! the equilibrium at the measured points at the end of the sample. Engines replace only the
//! mixers; instruments, valve and controller are the same for all. [SPEC 1.2]
class PlantEngine {
 public:
  virtual ~PlantEngine() = default;
  //! Advance one sample dt with inputs `in` held constant; pH at the end of the sample with
  //! this sample's dG and each vessel's temperature.
  virtual PointValues Step(const MixerInputs& in) = 0;
  virtual const PlantState& state() const = 0;
  virtual const EngineStats& stats() const = 0;
  virtual std::string name() const = 0;
};

//! The engines pmbc has.
enum class EngineKind {
  kThesis,  //!< explicit Euler at dt + the thesis Newton (PMBC.BAS DataGen)
  kExact,   //!< the exact exponential solution + the robust speciation (the reference)
};

//! "thesis" or "exact"; throws std::invalid_argument naming the choices.
EngineKind ParseEngineKind(const std::string& name);
std::string ToString(EngineKind kind);

//! Settings of an engine beyond the plant's parameters.
struct EngineOptions {
  //! kThesis only: explicit Euler substeps per sample (step dt / n). 1 is the listing's
  //! DataGen, bit for bit; more are for convergence studies and benchmarks [-].
  int euler_substeps = 1;
};

//! nullopt when `o` is valid for `kind`, else what is wrong.
std::optional<std::string> Validate(EngineKind kind, const EngineOptions& o);

//! A new engine of `kind` for a plant with `params`, from `initial`.
//! Throws std::invalid_argument when the options are invalid for `kind`.
std::unique_ptr<PlantEngine> MakeEngine(EngineKind kind,
                                        const PlantParams& params,
                                        const PlantState& initial = ListingInitialState(),
                                        const EngineOptions& options = {});

}  // namespace pmbc::model
