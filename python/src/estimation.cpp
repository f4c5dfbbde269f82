// The estimators of the fictitious acid on arrays of readings: Ceres's weighted least squares
// (estimation::EstimateObservations, as `pmbc estimate`) and the thesis's AdaptPar on the
// controller's triples of readings, each with the covariance of (Af, dGf).
#include <pybind11/stl.h>

#include <array>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "estimation/estimator_ceres.hpp"
#include "estimation/estimator_thesis.hpp"
#include "io/input_error.hpp"

namespace pmbc::python {
namespace {

py::array_t<double> Matrix(const Eigen::Matrix2d& c) {
  py::array_t<double> a({2, 2});
  auto w = a.mutable_unchecked<2>();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) w(i, j) = c(i, j);
  return a;
}

py::dict Estimate(const py::object& ph,
                  const py::object& base,
                  const py::object& temperature,
                  const py::object& dilution,
                  const py::object& weight,
                  const std::string& residual,
                  const std::string& loss,
                  double loss_scale,
                  double ph_sd,
                  const std::optional<std::string>& covariance,
                  const std::string& start,
                  std::array<double, 2> given_start) {
  estimation::EstimatorOptions o;
  o.residual = estimation::ParseResidualKind(residual);
  o.loss = estimation::ParseLossKind(loss);
  o.loss_scale = loss_scale;
  o.ph_sd = ph_sd;
  // `pmbc estimate`'s default, the library's: the readings' sd propagated (kPropagated).
  if (covariance) o.covariance_scaling = estimation::ParseCovarianceScaling(*covariance);
  if (start != "closed-form" && start != "given") {
    throw io::InputError("start: \"" + start + "\" is neither closed-form nor given");
  }
  o.start = start == "given" ? estimation::StartKind::kGiven : estimation::StartKind::kClosedForm;
  if (auto err = estimation::Validate(o)) throw io::InputError(*err);
  const Broadcast b = BroadcastDoubles({ph, base, temperature, dilution, weight});
  std::vector<estimation::Observation> obs(b.size);
  for (std::size_t i = 0; i < b.size; ++i) {
    obs[i] = {.ph = b.arrays[0].data()[i],
              .base = b.arrays[1].data()[i],
              .dilution = b.arrays[3].data()[i],
              .temperature_k = b.arrays[2].data()[i],
              .weight = b.arrays[4].data()[i]};
  }
  estimation::EstimationResult r;
  {
    py::gil_scoped_release release;
    r = estimation::EstimateObservations(obs, o, {.af = given_start[0], .dgf = given_start[1]});
  }
  py::dict out;
  out["status"] = estimation::ToString(r.status);
  out["usable"] = r.usable();
  out["af"] = r.acid.af;
  out["dgf"] = r.acid.dgf;
  out["covariance"] = Matrix(r.covariance.covariance);
  out["covariance_computed"] = r.covariance.computed;
  out["af_se"] = r.covariance.af_standard_error;
  out["dgf_se"] = r.covariance.dgf_standard_error;
  out["temperature_k"] = r.temperature_k;
  out["initial_cost"] = r.initial_cost;
  out["cost"] = r.cost;
  out["iterations"] = r.iterations;
  out["points"] = r.points;
  out["start"] = py::make_tuple(r.start.af, r.start.dgf);
  out["termination"] = r.termination;
  out["message"] = r.message;
  return out;
}

py::dict AdaptParArrays(const py::object& ph,
                        const py::object& base,
                        const py::object& influent_temperature,
                        const py::object& effluent_temperature,
                        const py::object& wastewater_flow,
                        const py::object& base_flow,
                        const py::object& split,
                        std::array<double, 2> start,
                        std::array<double, 3> weights,
                        bool chain) {
  const py::module_ np = py::module_::import("numpy");
  const auto triples = [&np](const py::object& x, const char* name) {
    py::array_t<double, py::array::c_style | py::array::forcecast> a =
        np.attr("ascontiguousarray")(np.attr("asarray")(x, "float64"));
    if (a.ndim() < 1 || a.shape(a.ndim() - 1) != 3) {
      throw io::InputError(
          std::string(name) +
          ": give the three readings (influent, midpoint, effluent) in the last axis");
    }
    return a;
  };
  const auto p = triples(ph, "ph");
  const auto e = triples(base, "base");
  if (p.size() != e.size()) throw io::InputError("base: its shape differs from ph's");
  const std::size_t n = static_cast<std::size_t>(p.size() / 3);
  std::vector<py::ssize_t> shape(p.shape(), p.shape() + p.ndim() - 1);
  py::array_t<double> flat = np.attr("zeros")(shape);
  const Broadcast b = BroadcastDoubles(
      {influent_temperature, effluent_temperature, wastewater_flow, base_flow, split, flat});
  if (b.size != n)
    throw io::InputError("the temperatures, flows and split do not broadcast to ph's shape");
  estimation::ThesisEstimatorOptions to;
  to.weights = weights;
  estimation::EstimatorOptions co;  // the covariance of the inverted residual, as `pmbc estimate`
  co.residual = estimation::ResidualKind::kInvertedEquilibrium;
  co.weights = weights;
  std::vector<double> af(n), dgf(n), af_se(n), dgf_se(n);
  std::vector<int> iterations(n);
  std::vector<bool> converged(n), clamped(n);
  py::array_t<double> cov({static_cast<py::ssize_t>(n), py::ssize_t{2}, py::ssize_t{2}});
  double* c = cov.mutable_data();
  {
    py::gil_scoped_release release;
    estimation::FictitiousAcid from{.af = start[0], .dgf = start[1]};
    for (std::size_t i = 0; i < n; ++i) {
      estimation::ThesisEstimatorData d;
      for (std::size_t k = 0; k < 3; ++k) {
        d.ph[k] = p.data()[3 * i + k];
        d.base[k] = e.data()[3 * i + k];
      }
      d.influent_temperature_k = b.arrays[0].data()[i];
      d.effluent_temperature_k = b.arrays[1].data()[i];
      d.wastewater_flow_lpm = b.arrays[2].data()[i];
      d.base_flow_lpm = b.arrays[3].data()[i];
      d.split = b.arrays[4].data()[i];
      const estimation::ThesisEstimatorResult r = estimation::AdaptPar(from, d, to);
      af[i] = r.acid.af;
      dgf[i] = r.acid.dgf;
      iterations[i] = r.iterations;
      converged[i] = r.converged;
      clamped[i] = r.exgrt_clamped;
      const estimation::CovarianceResult cr = estimation::EstimateCovariance(d, co, r.acid);
      for (int k = 0; k < 4; ++k)
        c[4 * i + static_cast<std::size_t>(k)] = cr.covariance(k / 2, k % 2);
      af_se[i] = cr.af_standard_error;
      dgf_se[i] = cr.dgf_standard_error;
      if (chain && r.converged) from = r.acid;
    }
  }
  const auto shaped = [&shape](py::array a) { return a.attr("reshape")(shape); };
  py::dict out;
  out["af"] = shaped(ToArray(af));
  out["dgf"] = shaped(ToArray(dgf));
  out["af_se"] = shaped(ToArray(af_se));
  out["dgf_se"] = shaped(ToArray(dgf_se));
  std::vector<py::ssize_t> cshape = shape;
  cshape.push_back(2);
  cshape.push_back(2);
  out["covariance"] = cov.attr("reshape")(cshape);
  out["iterations"] = shaped(py::array(py::cast(iterations)));
  out["converged"] = shaped(py::array(py::cast(converged)));
  out["exgrt_clamped"] = shaped(py::array(py::cast(clamped)));
  return out;
}

}  // namespace

void BindEstimation(py::module_& m) {
  using py::arg;
  m.def("estimate",
        &Estimate,
        "Fits the fictitious acid (Af [mol/L], dGf [cal/mol]) to readings by weighted least\n"
        "squares with Ceres (`pmbc estimate --estimator ceres`) [W89 Eq. 3.4.11]: ph [-],\n"
        "base [mol/L], temperature [K], dilution Af_i/Af, weight: arrays (broadcast), one\n"
        "reading each. Returns a dict with af, dgf, status, covariance (2x2), af_se, dgf_se,\n"
        "cost, iterations, temperature_k (the reference), message.",
        arg("ph"),
        arg("base"),
        arg("temperature") = 298.0,
        arg("dilution") = 1.0,
        arg("weight") = 1.0,
        py::kw_only(),
        arg("residual") = "ph",
        arg("loss") = "trivial",
        arg("loss_scale") = 1.0,
        arg("ph_sd") = 0.0785584,
        arg("covariance") = py::none(),
        arg("start") = "closed-form",
        arg("given_start") = std::array<double, 2>{0.0555, 4750.0});
  m.def("adapt_par",
        &AdaptParArrays,
        "The thesis's AdaptPar [W89 5.1, App. F] on the controller's readings: ph and base\n"
        "(CalBase's e_1 = 0, e_2, e_3 [mol/L]) of shape (..., 3) for influent, midpoint,\n"
        "effluent; temperatures [K], flows [L/min] and split broadcast to (...). Each row starts\n"
        "from `start` (Af, dGf), or with chain=True from the previous row's converged result.\n"
        "Returns arrays af, dgf, iterations, converged, exgrt_clamped and the covariance\n"
        "(..., 2, 2) of the inverted residual at the result (the filtered readings' sd\n"
        "propagated, the library's default), af_se, dgf_se.",
        arg("ph"),
        arg("base"),
        py::kw_only(),
        arg("influent_temperature") = 298.0,
        arg("effluent_temperature") = 298.0,
        arg("wastewater_flow") = 2.0,
        arg("base_flow") = 1.11,
        arg("split") = 0.6,
        arg("start") = std::array<double, 2>{0.0555, 4750.0},
        arg("weights") = std::array<double, 3>{0.333333, 0.333333, 0.333333},
        arg("chain") = false);
}

}  // namespace pmbc::python
