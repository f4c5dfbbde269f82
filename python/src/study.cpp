// Studies from Python: run a study into a results db (`pmbc batch`'s steps: LoadStudyFile,
// ResumeStudy, RunStudyCases), read a db back as arrays, and the report's statistics.
#include "batch/study.hpp"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "batch/results_db.hpp"
#include "batch/resume.hpp"
#include "batch/runner.hpp"
#include "batch/stats.hpp"
#include "bindings.hpp"
#include "io/input_error.hpp"
#include "scenario/measures.hpp"

namespace pmbc::python {
namespace {

//! An open results db (one thread at a time: its methods hold the GIL).
struct PyResults {
  std::unique_ptr<batch::ResultsDb> db;
};

py::dict Columns(PyResults& r) {
  const std::vector<batch::ResultRow> rows = r.db->ReadResults();
  const std::optional<batch::StudyRecord> study = r.db->ReadStudy();
  const py::module_ np = py::module_::import("numpy");
  const py::module_ json = py::module_::import("json");
  py::dict out;
  py::list case_id, label, rng, error, status, revision;
  std::vector<double> case_index, seed_index, seed;
  // The coordinates, in the design's order, each a column of labels.
  std::vector<std::string> coordinate_names;
  if (study) {
    const py::dict design = json.attr("loads")(study->design);
    if (design.contains("axes")) {
      for (const py::handle a : design["axes"]) coordinate_names.push_back(py::str(a["name"]));
    }
  }
  std::vector<py::list> coordinates(coordinate_names.size());
  py::list case_labels;
  const std::vector<scenario::Measure>& measures = scenario::Measures();
  std::vector<std::vector<double>> values(measures.size());
  for (const batch::ResultRow& row : rows) {
    case_id.append(row.case_id);
    case_labels.append(row.case_label);
    case_index.push_back(static_cast<double>(row.case_index));
    seed_index.push_back(static_cast<double>(row.seed_index));
    seed.push_back(static_cast<double>(row.seed));
    rng.append(row.rng);
    status.append(row.ok ? "ok" : "failed");
    error.append(row.error);
    revision.append(row.revision);
    const py::dict coords = json.attr("loads")(row.coordinates);
    for (std::size_t k = 0; k < coordinate_names.size(); ++k) {
      const py::str name(coordinate_names[k]);
      coordinates[k].append(coords.contains(name) ? coords[name] : py::str(""));
    }
    for (std::size_t k = 0; k < measures.size(); ++k) {
      const std::optional<double> v = k < row.measures.size() ? row.measures[k] : std::nullopt;
      values[k].push_back(v ? *v : std::nan(""));
    }
  }
  const auto strings = [&np](const py::list& l) { return np.attr("array")(l, "object"); };
  out["case_id"] = strings(case_id);
  out["case_index"] = np.attr("asarray")(ToArray(case_index), "int64");
  bool any_label = false;
  for (const batch::ResultRow& row : rows) any_label = any_label || !row.case_label.empty();
  if (any_label) out["case"] = strings(case_labels);
  for (std::size_t k = 0; k < coordinate_names.size(); ++k) {
    out[py::str(coordinate_names[k])] = strings(coordinates[k]);
  }
  out["seed_index"] = np.attr("asarray")(ToArray(seed_index), "int64");
  out["seed"] = np.attr("asarray")(ToArray(seed), "int64");
  out["rng"] = strings(rng);
  out["status"] = strings(status);
  out["error"] = strings(error);
  out["revision"] = strings(revision);  // the code revision of each row ("" = not recorded)
  for (std::size_t k = 0; k < measures.size(); ++k)
    out[py::str(measures[k].name)] = ToArray(values[k]);
  return out;
}

PyResults RunStudy(const std::filesystem::path& study_file,
                   const std::filesystem::path& db_file,
                   int jobs,
                   bool retry_failed,
                   bool allow_mixed_revisions) {
  const std::string study_path = study_file.string();
  const std::string db_path = db_file.string();
  if (jobs < 1 || jobs > 256) {
    throw io::InputError("jobs " + std::to_string(jobs) + ": choose 1 to 256");
  }
  const batch::Study st = batch::LoadStudyFile(study_path);
  PyResults r{std::make_unique<batch::ResultsDb>(db_path)};
  const std::string db_name = db_path == ":memory:" ? "memory (no db)" : db_path;
  const batch::ResumePlan plan =
      batch::ResumeStudy(*r.db,
                         st,
                         db_name,
                         study_path,
                         batch::ResumeOptions{.retry_failed = retry_failed,
                                              .allow_mixed_revisions = allow_mixed_revisions,
                                              .remedy = "give a new db to start afresh",
                                              .allow_mixed = "allow_mixed_revisions=True"});
  {
    py::gil_scoped_release release;
    (void)batch::RunStudyCases(st, plan.todo, jobs, *r.db);
  }
  return r;
}

py::dict DescribeArray(const py::object& x, double level) {
  const Broadcast b = BroadcastDoubles({x});
  const batch::SampleStats s =
      batch::Describe(std::span<const double>(b.arrays[0].data(), b.size), level);
  py::dict out;
  out["n"] = s.n;
  out["mean"] = s.mean;
  out["sd"] = s.sd;
  out["half_width"] = s.half_width;
  out["low"] = s.low();
  out["high"] = s.high();
  return out;
}

}  // namespace

void BindStudy(py::module_& m) {
  using py::arg;
  py::class_<PyResults>(m, "StudyResults", "A study's results db (`pmbc batch --db`), read back.")
      .def_property_readonly(
          "columns",
          &Columns,
          "One array per column: case_id, case_index, the coordinates, seed_index,\n"
          "seed, rng, status, error and every measure (NaN where NULL).")
      .def(
          "dump",
          [](PyResults& r) { return r.db->DumpResults(); },
          "The results table as text, every value exact (equal dumps: equal tables).")
      .def(
          "study",
          [](PyResults& r) -> py::object {
            const std::optional<batch::StudyRecord> s = r.db->ReadStudy();
            if (!s) return py::none();
            py::dict d;
            d["name"] = s->name;
            d["hash"] = s->hash;
            d["pmbc_version"] = s->pmbc_version;
            d["case_count"] = s->case_count;
            d["design"] = py::module_::import("json").attr("loads")(s->design);
            d["study_file"] = s->study_file;
            return d;
          },
          "The study row: name, hash, version, case count, design (a dict), file.")
      .def(
          "summaries",
          [](PyResults& r) {
            py::dict out;
            const py::module_ json = py::module_::import("json");
            for (const batch::ResultRow& row : r.db->ReadResults()) {
              out[py::str(row.case_id)] =
                  row.summary.empty() ? py::object(py::none()) : json.attr("loads")(row.summary);
            }
            return out;
          },
          "{case_id: the case's run summary as a dict (None when it failed)}.")
      .def(
          "to_pandas",
          [](PyResults& r) { return py::module_::import("pandas").attr("DataFrame")(Columns(r)); },
          "The columns as a pandas DataFrame (needs pandas).");
  m.def("run_study",
        &RunStudy,
        "Runs the cases of a study file (studies/*.toml) not yet in `db` on `jobs` threads, as\n"
        "`pmbc batch STUDY --db DB --jobs N` (resumes a db of the same study and code revision,\n"
        "or of any revision with allow_mixed_revisions=True), and returns the db.",
        arg("study"),
        py::kw_only(),
        arg("db") = ":memory:",
        arg("jobs") = 1,
        arg("retry_failed") = false,
        arg("allow_mixed_revisions") = false);
  m.def(
      "read_results",
      [](const std::filesystem::path& path) {
        return PyResults{batch::ResultsDb::OpenExisting(path.string())};
      },
      "Opens an existing results db read-only.",
      arg("db"));
  m.def("describe",
        &DescribeArray,
        "The report's statistics of a sample: n, mean, sd (n - 1), and the Student t interval\n"
        "of the mean at `level`: half_width, low, high.",
        arg("x"),
        arg("level") = 0.95);
  m.def("student_t_quantile",
        &batch::StudentTQuantile,
        "The t with P(T <= t) = p, df degrees of freedom.",
        arg("p"),
        arg("df"));
  m.def("student_t_cdf",
        &batch::StudentTCdf,
        "P(T <= t) of Student's t with df degrees of freedom.",
        arg("t"),
        arg("df"));
}

}  // namespace pmbc::python
