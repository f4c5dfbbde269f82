// Speciation and titration of the thesis's chemistry, vectorised over numpy arrays with
// numpy's broadcasting; the checks and messages of `pmbc speciate` and `pmbc titrate`.
#include <pybind11/stl.h>

#include <cmath>
#include <functional>
#include <string>

#include "bindings.hpp"
#include "io/atomic_file.hpp"
#include "io/input_error.hpp"
#include "model/equilibrium.hpp"
#include "model/equilibrium_thesis.hpp"
#include "model/titration.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::python {
namespace {

// The inputs' names, in the argument order, for the messages.
constexpr const char* kNames[6] = {"weak_acid", "strong_acid", "salt", "base", "dg", "temperature"};

//! Element `i` of a broadcast input named `name` (the index when it is an array).
std::string Where(const Broadcast& b, int input, std::size_t i) {
  std::string s = kNames[input];
  if (!b.shape.empty()) s += "[" + std::to_string(i) + "]";
  return s + ": ";
}

//! One checked composition, Ka and Kw: `pmbc speciate`'s checks of one row. Returns the
//! message of the first problem, or "".
std::string Check(const double (&v)[6],
                  bool allow_extrapolation,
                  double& ka,
                  double& kw,
                  const std::function<std::string(int)>& where) {
  for (int k = 0; k < 4; ++k) {
    if (!std::isfinite(v[k])) return where(k) + io::FormatDouble(v[k]) + " is not a finite number";
    if (v[k] < 0.0) {
      return where(k) + "\"" + io::FormatDouble(v[k]) +
             "\" is negative; concentrations must be >= 0 mol/L";
    }
  }
  const double t = v[5];
  if (!(t > 0.0) || !std::isfinite(t)) {
    return where(5) + "\"" + io::FormatDouble(t) +
           "\" is not a temperature; it must be > 0 K (absolute)";
  }
  if (!allow_extrapolation && !model::InsideWaterFitRange(t)) {
    return where(5) + io::FormatDouble(t) +
           " K is outside 273-333 K, the range Kw(T) was fitted on [W89 App. A]; pass "
           "allow_extrapolation=True to use it anyway";
  }
  ka = model::DissociationConstant(v[4], t);
  if (!std::isfinite(ka)) {
    return where(4) + io::FormatDouble(v[4]) + " cal/mol makes Ka = exp(-dG/(R T)) overflow at " +
           io::FormatDouble(t) + " K";
  }
  kw = model::WaterIonProduct(t);
  if (!(kw > 0.0) || !std::isfinite(kw)) {
    return where(5) + "Kw(T) is not a positive finite number at " + io::FormatDouble(t) +
           " K [W89 App. A]";
  }
  return "";
}

bool IsNumber(const py::handle h) {
  return PyFloat_CheckExact(h.ptr()) || PyLong_CheckExact(h.ptr());
}

py::object Speciate(const py::object& weak_acid,
                    const py::object& strong_acid,
                    const py::object& salt,
                    const py::object& base,
                    const py::object& dg,
                    const py::object& temperature,
                    const std::string& solver,
                    bool allow_extrapolation) {
  const bool thesis = solver == "thesis";
  if (!thesis && solver != "robust") {
    throw io::InputError("solver: \"" + solver + "\" is not a solver; use robust or thesis");
  }
  const py::object in[6] = {weak_acid, strong_acid, salt, base, dg, temperature};
  // One composition given as Python numbers: no arrays (the per-call overhead).
  if (!thesis && IsNumber(weak_acid) && IsNumber(strong_acid) && IsNumber(salt) && IsNumber(base) &&
      IsNumber(dg) && IsNumber(temperature)) {
    double v[6];
    for (int k = 0; k < 6; ++k) v[k] = in[k].cast<double>();
    double ka = 0.0, kw = 0.0;
    const std::string problem =
        Check(v, allow_extrapolation, ka, kw, [](int k) { return std::string(kNames[k]) + ": "; });
    if (!problem.empty()) throw io::InputError(problem);
    const model::Composition c{.weak_acid = v[0], .strong_acid = v[1], .salt = v[2], .base = v[3]};
    const model::SpeciationResult s = model::SolveSpeciationK(c, ka, kw);
    py::dict out;
    out["ph"] = s.ph;
    out["hydrogen"] = s.hydrogen;
    out["x"] = s.x;
    out["delta"] = s.delta;
    out["iterations"] = s.iterations;
    out["converged"] = s.status == model::SpeciationStatus::kConverged;
    return out;
  }
  const Broadcast b = BroadcastDoubles({in[0], in[1], in[2], in[3], in[4], in[5]});
  const double* p[6];
  for (int k = 0; k < 6; ++k) p[k] = b.arrays[k].data();
  py::array_t<double> ph(b.shape), hydrogen(b.shape), x(b.shape), delta(b.shape);
  py::array_t<int> iterations(b.shape);
  py::array_t<bool> converged(b.shape);
  double* o_ph = ph.mutable_data();
  double* o_h = hydrogen.mutable_data();
  double* o_x = x.mutable_data();
  double* o_d = delta.mutable_data();
  int* o_it = iterations.mutable_data();
  bool* o_ok = converged.mutable_data();
  std::string problem;
  {
    py::gil_scoped_release release;
    model::ThesisNewtonState state;  // thesis: warm-started element to element, as the CLI
    for (std::size_t i = 0; i < b.size && problem.empty(); ++i) {
      const double v[6] = {p[0][i], p[1][i], p[2][i], p[3][i], p[4][i], p[5][i]};
      double ka = 0.0, kw = 0.0;
      problem = Check(v, allow_extrapolation, ka, kw, [&](int k) { return Where(b, k, i); });
      if (!problem.empty()) break;
      const model::Composition c{
          .weak_acid = v[0], .strong_acid = v[1], .salt = v[2], .base = v[3]};
      if (thesis) {
        const model::ThesisSpeciationResult s = model::ThesisSpeciation(c, ka, kw, state);
        o_ph[i] = s.ph;
        o_h[i] = s.hydrogen;
        o_x[i] = state.x;
        o_d[i] = state.delta;
        o_it[i] = s.iterations;
        o_ok[i] = s.converged && std::isfinite(s.ph);
      } else {
        const model::SpeciationResult s = model::SolveSpeciationK(c, ka, kw);
        o_ph[i] = s.ph;
        o_h[i] = s.hydrogen;
        o_x[i] = s.x;
        o_d[i] = s.delta;
        o_it[i] = s.iterations;
        o_ok[i] = s.status == model::SpeciationStatus::kConverged && std::isfinite(s.ph);
      }
    }
  }
  if (!problem.empty()) throw io::InputError(problem);
  py::dict out;
  out["ph"] = ph;
  out["hydrogen"] = hydrogen;
  out["x"] = x;
  out["delta"] = delta;
  out["iterations"] = iterations;
  out["converged"] = converged;
  return out;
}

py::dict Titrate(double weak_acid,
                 double strong_acid,
                 double salt,
                 double dg,
                 double temperature,
                 double base_min,
                 double base_max,
                 int points,
                 bool allow_extrapolation) {
  const double v[6] = {weak_acid, strong_acid, salt, 0.0, dg, temperature};
  double ka = 0.0, kw = 0.0;
  const std::string problem =
      Check(v, allow_extrapolation, ka, kw, [](int k) { return std::string(kNames[k]) + ": "; });
  if (!problem.empty()) throw io::InputError(problem);
  if (!(base_min >= 0.0) || !(base_max > base_min)) {
    throw io::InputError("base_max: " + io::FormatDouble(base_max) +
                         " mol/L must be above base_min (" + io::FormatDouble(base_min) +
                         " mol/L), and base_min >= 0");
  }
  if (points < 2 || points > 1'000'000) {
    throw io::InputError("points: " + std::to_string(points) +
                         " is not a whole number from 2 to 1000000");
  }
  model::TitrationOptions options{.base_min = base_min, .base_max = base_max, .points = points};
  std::vector<model::TitrationPoint> curve;
  {
    py::gil_scoped_release release;
    curve =
        model::TitrationCurve({.weak_acid = weak_acid, .strong_acid = strong_acid, .salt = salt},
                              dg,
                              temperature,
                              options);
  }
  std::vector<double> base, ph, gain;
  for (const model::TitrationPoint& q : curve) {
    base.push_back(q.base);
    ph.push_back(q.ph);
    gain.push_back(q.gain);
  }
  py::dict out;
  out["base_mol_per_l"] = ToArray(base);
  out["ph"] = ToArray(ph);
  out["gain"] = ToArray(gain);
  return out;
}

}  // namespace

void BindChemistry(py::module_& m) {
  using py::arg;
  m.def("speciate",
        &Speciate,
        "Equilibrium of streams of the thesis's chemistry [W89 Eqs 3.4.1-3.4.3]: concentrations\n"
        "[mol/L], dg [cal/mol], temperature [K], numbers or arrays (broadcast). Returns a dict\n"
        "of ph, hydrogen [mol/L], x [mol/L], delta [mol/L], iterations, converged (numbers for\n"
        "numbers, arrays of the broadcast shape otherwise). solver='thesis' is PMBC.BAS's 2x2\n"
        "Newton warm-started element to element (flat order), as `pmbc speciate --solver thesis`.",
        arg("weak_acid"),
        arg("strong_acid"),
        arg("salt"),
        arg("base"),
        arg("dg") = 5000.0,
        arg("temperature") = 298.0,
        py::kw_only(),
        arg("solver") = "robust",
        arg("allow_extrapolation") = false);
  m.def("titrate",
        &Titrate,
        "Titration curve with strong base and the gain dpH/d(base) [W89 Fig. 2.3], as `pmbc\n"
        "titrate`: a dict of base_mol_per_l, ph, gain arrays. Defaults: the thesis's base\n"
        "wastewater (SPEC 1.5).",
        py::kw_only(),
        arg("weak_acid") = 0.05,
        arg("strong_acid") = 0.0055,
        arg("salt") = 0.005,
        arg("dg") = 5000.0,
        arg("temperature") = 298.0,
        arg("base_min") = 0.0,
        arg("base_max") = 0.1,
        arg("points") = 201,
        arg("allow_extrapolation") = false);
  m.def("water_ion_product",
        py::vectorize([](double t) { return model::WaterIonProduct(t); }),
        "Kw(T) [(mol/L)^2] at T [K] [W89 App. A]; vectorised.",
        arg("temperature"));
  m.def("dissociation_constant",
        py::vectorize(&model::DissociationConstant),
        "Ka = exp(-dG/(R T)) [mol/L] of dG [cal/mol] at T [K] [W89 Eq. 4.2.1]; vectorised.",
        arg("dg"),
        arg("temperature"));
}

}  // namespace pmbc::python
