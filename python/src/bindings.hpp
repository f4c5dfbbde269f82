// The pieces of the Python module _pmbc (python/; docs/python.md): each Bind* adds one part of
// the API; the helpers convert between the libraries' types and Python's.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/plant_engine.hpp"

namespace pmbc::python {

namespace py = pybind11;

//! The exceptions (InputError from ValueError, EngineFailure from RuntimeError) and the
//! translation of io::InputError, std::invalid_argument and model::EngineFailure.
void BindErrors(py::module_& m);
//! speciate, titrate, water_ion_product, dissociation_constant.
void BindChemistry(py::module_& m);
//! Scenario, run, RecordedInputs, replay.
void BindRun(py::module_& m);
//! estimate (Ceres) and adapt_par (the thesis's AdaptPar).
void BindEstimation(py::module_& m);
//! run_study, read_results, describe, the Student t.
void BindStudy(py::module_& m);

//! A JSON value as the Python object json.loads gives for its text.
py::object JsonToPython(const nlohmann::ordered_json& j);

//! Raises pmbc.EngineFailure for `info` (message `what`), carrying time_s, sample, flag_name,
//! info (the summary's "failure" dict), state and `partial` (the result of the passes before).
[[noreturn]] void ThrowEngineFailure(const model::EngineFailureInfo& info,
                                     const std::string& what,
                                     bool blender,
                                     py::object partial);

//! Inputs broadcast against each other (numpy rules), each as a C-contiguous float64 array
//! of the common shape.
struct Broadcast {
  std::vector<py::ssize_t> shape;
  std::size_t size = 0;
  std::vector<py::array_t<double, py::array::c_style>> arrays;
};
Broadcast BroadcastDoubles(const std::vector<py::object>& inputs);

//! A new float64 array of `shape`.
inline py::array_t<double> NewDoubles(const std::vector<py::ssize_t>& shape) {
  return py::array_t<double>(shape);
}

//! A 1-D float64 array holding `v`.
py::array_t<double> ToArray(const std::vector<double>& v);

}  // namespace pmbc::python
