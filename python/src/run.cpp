// Scenarios and closed-loop runs from Python, and the recorded inputs and their replay:
// the steps of `pmbc run` and `pmbc replay` (app/cmd_run.cpp, app/cmd_replay.cpp), with the
// run CSV's columns (scenario::RunCsvColumns) as numpy arrays and the summaries as dicts.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "control/closed_loop.hpp"
#include "io/atomic_file.hpp"
#include "io/input_error.hpp"
#include "io/version.hpp"
#include "model/random.hpp"
#include "model/replay.hpp"
#include "scenario/recorded_inputs.hpp"
#include "scenario/run_csv.hpp"
#include "scenario/run_summary.hpp"
#include "scenario/scenario.hpp"

namespace pmbc::python {
namespace {

//! A scenario and where it came from (the summary's scenario_source).
struct PyScenario {
  scenario::Scenario sc;
  std::string source;
};

//! Recorded mixer inputs (`pmbc run --record-inputs`): the CSV's text and its reading.
struct PyInputs {
  std::string text;
  std::string file;
  scenario::RecordedInputs rec;
};

//! A finished run: the run CSV's columns, the summary, the recorded inputs (or None).
struct PyRunResult {
  py::dict columns;
  py::dict summary;
  py::object inputs = py::none();
  double wall_time_s = 0.0;
  double plant_time_s = 0.0;
};

//! A replay: the states CSV's columns (`pmbc replay --out`) and the summary.
struct PyReplayResult {
  py::dict columns;
  py::dict summary;
};

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError("cannot read '" + path + "': no such file or not readable");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

scenario::Scenario Finished(const PyScenario& s) {
  scenario::Scenario sc = s.sc;
  scenario::FinishScenario(sc);
  if (auto err = control::Validate(sc.options)) throw io::InputError(*err);
  return sc;
}

py::object ToPandas(const py::dict& columns) {
  return py::module_::import("pandas").attr("DataFrame")(columns);
}

PyRunResult Run(const PyScenario& s, bool record_inputs) {
  const scenario::Scenario sc = Finished(s);
  std::vector<control::PassRecord> rows;
  rows.reserve(static_cast<std::size_t>(control::PassCount(sc.options)));
  control::ClosedLoopSummary summary;
  std::optional<model::EngineFailureInfo> failure;
  std::string failure_text;
  double wall_s = 0.0;
  {
    py::gil_scoped_release release;
    const auto start = std::chrono::steady_clock::now();
    std::unique_ptr<model::RandomStream> rng = model::MakeRandomStream(sc.rng, sc.seed);
    try {
      summary = control::RunClosedLoop(
          sc.options, *rng, [&rows](const control::PassRecord& r) { rows.push_back(r); });
    } catch (const control::ClosedLoopFailure& e) {
      summary = e.summary();
      failure = e.info();
      failure_text = e.what();
    }
    wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  PyRunResult out;
  const bool blender = sc.options.plant.blender;
  std::vector<scenario::RunCsvColumn> columns(scenario::RunCsvColumns().begin(),
                                              scenario::RunCsvColumns().end());
  if (blender) columns.push_back(scenario::RunCsvBlenderColumn());
  for (const scenario::RunCsvColumn& c : columns) {
    py::array_t<double> a(static_cast<py::ssize_t>(rows.size()));
    double* p = a.mutable_data();
    for (std::size_t i = 0; i < rows.size(); ++i) p[i] = c.value(rows[i]);
    out.columns[py::str(std::string(c.name))] = a;
  }
  out.summary =
      JsonToPython(scenario::SummaryJson(s.source, sc, summary, failure ? &*failure : nullptr));
  out.wall_time_s = wall_s;
  out.plant_time_s = summary.plant_time_s;
  if (record_inputs) {
    auto in = std::make_shared<PyInputs>();
    in->text = scenario::InputsCsvHeader();
    for (const control::PassRecord& r : rows)
      in->text += scenario::InputsCsvRow(r, sc.options.plant);
    in->file = "<recorded inputs of " + s.source + ">";
    in->rec = scenario::ParseInputsCsv(in->text, in->file);
    out.inputs = py::cast(in);
  }
  if (failure) ThrowEngineFailure(*failure, failure_text, blender, py::cast(std::move(out)));
  return out;
}

void AppendVessel(std::vector<std::vector<double>>& cols,
                  std::size_t first,
                  const model::MixerState& m) {
  const double v[5] = {m.composition.weak_acid,
                       m.composition.strong_acid,
                       m.composition.salt,
                       m.composition.base,
                       m.temperature_k};
  for (int k = 0; k < 5; ++k) cols[first + static_cast<std::size_t>(k)].push_back(v[k]);
}

PyReplayResult Replay(const PyInputs& in, const std::string& engine, int substeps) {
  model::EngineKind kind = model::ParseEngineKind(engine);  // invalid_argument: InputError
  const model::EngineOptions options = model::EulerSubsteps(substeps);
  if (auto err = model::Validate(kind, options)) {
    throw io::InputError((err->rfind("Euler substeps", 0) == 0 ? "substeps: " : "") + *err);
  }
  model::ReplayResult r;
  std::optional<model::EngineFailureInfo> failure;
  std::string failure_text;
  {
    py::gil_scoped_release release;
    try {
      r = model::Replay(in.rec.inputs, kind, in.rec.plant, model::ListingInitialState(), options);
    } catch (const model::ReplayFailure& e) {
      r = e.partial();
      failure = e.info();
      failure_text = e.what();
    }
  }
  const bool blender = in.rec.plant.blender;
  std::vector<std::string> names = {"time_s",
                                    "ph_in",
                                    "ph_mid",
                                    "ph_out",
                                    "weak_acid_mid",
                                    "strong_acid_mid",
                                    "salt_mid",
                                    "base_mid",
                                    "t_mid_k",
                                    "weak_acid_out",
                                    "strong_acid_out",
                                    "salt_out",
                                    "base_out",
                                    "t_out_k"};
  if (blender) {
    for (const char* n : {"ph_blend",
                          "weak_acid_blend",
                          "strong_acid_blend",
                          "salt_blend",
                          "base_blend",
                          "t_blend_k"}) {
      names.emplace_back(n);
    }
  }
  std::vector<std::vector<double>> cols(names.size());
  for (std::size_t i = 0; i < r.passes.size(); ++i) {
    const model::ReplayPass& p = r.passes[i];
    cols[0].push_back(in.rec.time_s[i]);
    for (std::size_t k = 0; k < 3; ++k) cols[1 + k].push_back(p.values.ph[k]);
    AppendVessel(cols, 4, p.state.mixers[0]);
    AppendVessel(cols, 9, p.state.mixers[1]);
    if (blender) {
      cols[14].push_back(p.values.ph_blend);
      AppendVessel(cols, 15, p.state.blender);
    }
  }
  PyReplayResult out;
  for (std::size_t k = 0; k < names.size(); ++k) out.columns[py::str(names[k])] = ToArray(cols[k]);
  out.summary = JsonToPython(scenario::ReplaySummaryJson(in.file,
                                                         kind,
                                                         options,
                                                         substeps,
                                                         r.passes.size(),
                                                         r.stats,
                                                         blender,
                                                         failure ? &*failure : nullptr));
  if (failure) ThrowEngineFailure(*failure, failure_text, blender, py::cast(std::move(out)));
  return out;
}

py::dict InputColumns(const PyInputs& in) {
  const std::size_t n = in.rec.inputs.size();
  std::vector<std::vector<double>> c(9, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const model::MixerInputs& m = in.rec.inputs[i];
    const double v[9] = {in.rec.time_s[i],
                         m.influent.composition.weak_acid,
                         m.influent.composition.strong_acid,
                         m.influent.composition.salt,
                         m.influent.dg_cal_per_mol,
                         m.influent.temperature_k,
                         m.influent.flow_lpm,
                         m.base_flow_1_lpm,
                         m.base_flow_2_lpm};
    for (int k = 0; k < 9; ++k) c[static_cast<std::size_t>(k)][i] = v[k];
  }
  const char* names[9] = {"time_s",
                          "weak_acid_in",
                          "strong_acid_in",
                          "salt_in",
                          "dg_in",
                          "t_in_k",
                          "af_lpm",
                          "base_flow_1_lpm",
                          "base_flow_2_lpm"};
  py::dict out;
  for (int k = 0; k < 9; ++k) out[names[k]] = ToArray(c[static_cast<std::size_t>(k)]);
  return out;
}

}  // namespace

void BindRun(py::module_& m) {
  using py::arg;
  py::class_<PyScenario>(m, "_Scenario", "A scenario's settings (use pmbc.Scenario).")
      .def_static("builtin",
                  [](const std::string& name) {
                    return PyScenario{scenario::BuiltinScenario(name), name};
                  })
      .def_static("file",
                  [](const std::string& path) {
                    return PyScenario{scenario::LoadScenarioFile(path), path};
                  })
      .def_static("toml",
                  [](const std::string& text, const std::string& source) {
                    return PyScenario{scenario::ParseScenario(text, source), source};
                  })
      .def("copy", [](const PyScenario& s) { return s; })
      .def(
          "set",
          [](PyScenario& s,
             const std::string& key,
             const std::string& toml_value,
             const std::string& where) { scenario::SetScenarioKey(s.sc, key, toml_value, where); },
          arg("key"),
          arg("toml_value"),
          arg("where"))
      .def("settings",
           [](const PyScenario& s) {
             scenario::Scenario sc = s.sc;
             scenario::FinishScenario(sc);
             return JsonToPython(scenario::ScenarioSettings(sc));
           })
      .def("validate", [](const PyScenario& s) { (void)Finished(s); })
      .def_property_readonly("name", [](const PyScenario& s) { return s.sc.name; })
      .def_readwrite("source", &PyScenario::source);

  py::class_<PyInputs, std::shared_ptr<PyInputs>>(
      m,
      "RecordedInputs",
      "The mixers' inputs of every pass of a run (`pmbc run --record-inputs`), for replay().")
      .def_static(
          "load",
          [](const std::filesystem::path& file) {
            const std::string path = file.string();
            auto in = std::make_shared<PyInputs>();
            in->text = ReadWholeFile(path);
            in->file = path;
            in->rec = scenario::ParseInputsCsv(in->text, path);
            return in;
          },
          "Reads an inputs CSV; InputError naming the file, line and column of a problem.",
          arg("path"))
      .def(
          "save",
          [](const PyInputs& in, const std::filesystem::path& path) {
            io::WriteFileAtomically(path.string(), [&in](std::ostream& os) { os << in.text; });
          },
          "Writes the inputs CSV, byte for byte what `pmbc run --record-inputs` writes.",
          arg("path"))
      .def_property_readonly(
          "csv", [](const PyInputs& in) { return in.text; }, "The CSV's text.")
      .def_property_readonly(
          "columns", &InputColumns, "time_s and each pass's influent and base flows, as arrays.")
      .def("__len__", [](const PyInputs& in) { return in.rec.inputs.size(); });

  py::class_<PyRunResult>(
      m, "RunResult", "A closed-loop run: columns (every run-CSV column as an array), summary.")
      .def_readonly(
          "columns",
          &PyRunResult::columns,
          "Every column of the run CSV (`pmbc run --out`), in file order, as float64 arrays.")
      .def_readonly("summary",
                    &PyRunResult::summary,
                    "The run's JSON summary (`pmbc run --summary`) as a dict.")
      .def_readonly(
          "inputs", &PyRunResult::inputs, "The recorded inputs (record_inputs=True), else None.")
      .def_readonly("wall_time_s", &PyRunResult::wall_time_s, "Wall-clock time of the run [s].")
      .def_readonly("plant_time_s", &PyRunResult::plant_time_s, "Time in the plant engine [s].")
      .def("__getitem__",
           [](const PyRunResult& r, const std::string& c) { return r.columns[py::str(c)]; })
      .def(
          "to_pandas",
          [](const PyRunResult& r) { return ToPandas(r.columns); },
          "The columns as a pandas DataFrame (needs pandas).");

  py::class_<PyReplayResult>(
      m, "ReplayResult", "A replay: columns (`pmbc replay --out`'s) and summary.")
      .def_readonly("columns", &PyReplayResult::columns)
      .def_readonly("summary", &PyReplayResult::summary)
      .def("__getitem__",
           [](const PyReplayResult& r, const std::string& c) { return r.columns[py::str(c)]; })
      .def("to_pandas", [](const PyReplayResult& r) { return ToPandas(r.columns); });

  m.def("_run", &Run, arg("scenario"), arg("record_inputs") = false);
  m.def("replay",
        &Replay,
        "Replays recorded inputs through a plant engine, open loop (`pmbc replay`): the pH and\n"
        "the vessels of every pass. engine: thesis, exact or ida; substeps: thesis's Euler\n"
        "substeps per 0.2 s sample. Raises EngineFailure (its .result: the passes before).",
        arg("inputs"),
        py::kw_only(),
        arg("engine") = "thesis",
        arg("substeps") = 1);
}

}  // namespace pmbc::python
