// The module's exceptions and helpers: pmbc.InputError (a ValueError) for what the command
// line reports with exit code 2 (io::InputError, std::invalid_argument), pmbc.EngineFailure
// (a RuntimeError) for a run that failed numerically (exit code 1), with its time and state.
#include <stdexcept>

#include "bindings.hpp"
#include "io/input_error.hpp"
#include "scenario/run_summary.hpp"

namespace pmbc::python {
namespace {

// The exception types, created once when the module is imported and never changed (owned
// references, kept for the life of the interpreter): no state of a run.
PyObject* input_error_type = nullptr;
PyObject* engine_failure_type = nullptr;

}  // namespace

py::object JsonToPython(const nlohmann::ordered_json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

void ThrowEngineFailure(const model::EngineFailureInfo& info,
                        const std::string& what,
                        bool blender,
                        py::object partial) {
  py::object type = py::reinterpret_borrow<py::object>(engine_failure_type);
  py::object exc = type(what);
  const py::object failure = JsonToPython(scenario::FailureJson(info, blender));
  exc.attr("info") = failure;
  exc.attr("time_s") = info.time_s;
  exc.attr("sample") = info.sample;
  exc.attr("flag_name") = info.flag_name;
  exc.attr("state") = failure["state"];
  exc.attr("result") = std::move(partial);
  PyErr_SetObject(engine_failure_type, exc.ptr());
  throw py::error_already_set();
}

Broadcast BroadcastDoubles(const std::vector<py::object>& inputs) {
  const py::module_ np = py::module_::import("numpy");
  py::list as_arrays;
  for (const py::object& x : inputs) as_arrays.append(np.attr("asarray")(x, "float64"));
  const py::tuple shape = np.attr("broadcast")(*as_arrays).attr("shape");
  Broadcast b;
  b.size = 1;
  for (const py::handle d : shape) {
    b.shape.push_back(d.cast<py::ssize_t>());
    b.size *= d.cast<std::size_t>();
  }
  for (const py::handle a : as_arrays) {
    b.arrays.push_back(np.attr("ascontiguousarray")(np.attr("broadcast_to")(a, shape))
                           .cast<py::array_t<double, py::array::c_style>>());
  }
  return b;
}

py::array_t<double> ToArray(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

void BindErrors(py::module_& m) {
  input_error_type = PyErr_NewExceptionWithDoc(
      "pmbc.InputError",
      "A bad input: what the command line reports with exit code 2, with its message.",
      PyExc_ValueError,
      nullptr);
  engine_failure_type = PyErr_NewExceptionWithDoc(
      "pmbc.EngineFailure",
      "A run failed numerically (the command line's exit code 1). Attributes: time_s, "
      "sample, flag_name, state (the vessels and pH there), info (the summary's failure), "
      "result (the passes before the failure).",
      PyExc_RuntimeError,
      nullptr);
  m.attr("InputError") = py::reinterpret_borrow<py::object>(input_error_type);
  m.attr("EngineFailure") = py::reinterpret_borrow<py::object>(engine_failure_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::InputError& e) {
      PyErr_SetString(input_error_type, e.what());
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(input_error_type, e.what());
    } catch (const model::EngineFailure& e) {
      PyObject* exc = PyObject_CallFunction(engine_failure_type, "s", e.what());
      if (exc == nullptr) return;
      PyObject_SetAttrString(exc, "time_s", py::float_(e.info().time_s).ptr());
      PyObject_SetAttrString(exc, "flag_name", py::str(e.info().flag_name).ptr());
      PyErr_SetObject(engine_failure_type, exc);
      Py_DECREF(exc);
    }
  });
}

}  // namespace pmbc::python
