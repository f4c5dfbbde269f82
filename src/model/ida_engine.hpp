// The `ida` engine: the plant (both mixers and the optional blender) as one index-1 DAE,
// integrated by SUNDIALS IDA over each sample with the inputs held constant (mixer_dae.hpp).
// Differential unknowns: the reaction invariants and temperature of each vessel; algebraic:
// the pH of the midpoint, the effluent (and the blender). The pH the engine reports is IDA's
// algebraic component at the sample's stop time; the influent's, constant over a sample, is
// one scalar solve per sample, outside the DAE.
//
// Every sample is a restart [SPEC 1.2]: the inputs and dG jump there, so the algebraic
// part is inconsistent too, not only y'. Each Step makes (y, y') consistent as
// IdaOptions::restart says (by default: each pH by the bracketed scalar solve from the previous
// pH, y' from the balances and the differentiated constraint [IDA Eq. 6]), re-initialises IDA
// (IDAReInit), picks the first step (by default from the curvature [IDA Eq. 7]) and integrates
// to the stop time dt. IDA's counters are summed across the restarts. docs/engines.md
// (section 5) gives the formulation, the restart procedure and the figures.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "model/ida_options.hpp"
#include "model/mixer.hpp"
#include "model/mixer_dae.hpp"
#include "model/plant_engine.hpp"
#include "model/sundials_raii.hpp"

namespace pmbc::model {

class IdaEngine final : public PlantEngine {
 public:
  //! Throws std::invalid_argument on invalid options or plant parameters, IdaError when a
  //! SUNDIALS set-up call fails.
  explicit IdaEngine(const PlantParams& params,
                     const PlantState& initial = ListingInitialState(),
                     const IdaOptions& options = {});
  ~IdaEngine() override = default;
  // IDA keeps a pointer to this object (its user data): neither copy nor move.
  IdaEngine(const IdaEngine&) = delete;
  IdaEngine& operator=(const IdaEngine&) = delete;

  const PlantState& state() const override { return state_; }
  const EngineStats& stats() const override { return stats_; }
  std::string name() const override { return "ida"; }
  const IdaOptions& options() const { return options_; }
  const MixerDae& dae() const { return dae_; }
  //! The outlet's state integrated over the last sample [mol s/L], [K s]
  //! (IdaOptions::outlet_integral; zero without it).
  const MixerState& outlet_integral() const { return outlet_integral_; }

 private:
  //! One sample: restart, integrate to the stop time dt, report the algebraic pH there.
  //! Fails when IDACalcIC or IDASolve fail, or a scalar speciation refuses its input or reaches
  //! its cap; the engine's y is then reset to the last completed sample.
  PointValues Advance(const MixerInputs& in) override;

  static int ResidualCallback(
      sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* self) noexcept;
  static int JacobianCallback(sunrealtype t,
                              sunrealtype cj,
                              N_Vector y,
                              N_Vector yp,
                              N_Vector r,
                              SUNMatrix jac,
                              void* self,
                              N_Vector tmp1,
                              N_Vector tmp2,
                              N_Vector tmp3) noexcept;
  // IDA's error weights (IDAWFtolerances): 1 / (rel_i |y_i| + atol_i).
  static int WeightsCallback(N_Vector y, N_Vector ewt, void* self) noexcept;
  static void ErrorHandler(
      int error_code, const char* module, const char* function, char* msg, void* self) noexcept;

  // The first sample's algebraic start: the option's guess or the scalar solve.
  void InitialiseAlgebraic();
  // Each point's pH by the robust scalar solve, warm-started from y (restart kScalar).
  void SolveAlgebraicScalar();
  void Restart();
  void ReInit();
  // The kCurvature first step at the consistent (y, y') [s]; 0 (IDA's own) when unavailable.
  double CurvatureStep();
  // Adds IDA's counters since the last IDAReInit to stats_.
  void Harvest();
  // The EngineFailure at t_local into the sample: IDA's flag, or flag 0 and `flag_name`.
  [[noreturn]] void FailIda(const char* call,
                            int flag,
                            double t_local,
                            const char* flag_name = nullptr,
                            std::string message = {});
  // The pH of `point` by the robust scalar solve at t_local into the sample [s].
  double SolvePoint(std::size_t point, double t_local);

  PlantParams params_;
  IdaOptions options_;
  MixerDae dae_;
  PlantState state_;
  EngineStats stats_;
  long long sample_ = 0;
  double next_step_s_ = 0.0;        // IDA's next step at the last stop time; 0: none yet
  std::array<double, 4> ph_guess_;  // each point's previous scalar pH (the influent's, kAfterwards)
  MixerState outlet_integral_{};
  double influent_ph_ =
      std::numeric_limits<double>::quiet_NaN();  // the sample's influent pH (outside the DAE)
  std::vector<double> rel_;                      // each component's relative tolerance [-]
  std::vector<double> saved_y_, saved_yp_, work_;
  std::string last_message_;  // IDA's last error message

  sundials::Context ctx_;  // first: destroyed last
  NVectorPtr y_, yp_, id_, atol_;
  SunMatrixPtr a_;
  SunLinSolPtr ls_;
  IdaMemPtr mem_;
};

}  // namespace pmbc::model
