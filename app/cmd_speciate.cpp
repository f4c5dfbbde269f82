// `pmbc speciate`: the equilibrium pH of each composition in a CSV file. [docs/cli.md]
//
// Input columns (any order, header row): weak_acid, strong_acid, salt, base [mol/L],
// dg [cal/mol], temperature [K]. Other columns are passed through unchanged. Output: the
// input columns in input order with their cells as read, then ph [-], x [mol/L],
// delta [mol/L], iterations [-], restarts [-]. Every row is read and checked, and every
// row solved, before the output file is written (atomically), so a bad input leaves no file.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cli.hpp"
#include "cli_error.hpp"
#include "commands.hpp"
#include "common/name_table.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/output_files.hpp"
#include "io/paths.hpp"
#include "model/composition.hpp"
#include "model/equilibrium.hpp"
#include "model/equilibrium_thesis.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::app {
namespace {

//! Which speciation solver `pmbc speciate` uses.
enum class SpeciationSolver {
  kRobust,  //!< SolveSpeciation: safeguarded Newton in pH; each row on its own
  kThesis,  //!< ThesisSpeciation: PMBC.BAS DataGen's 2x2 Newton, warm-started row to row
};
constexpr NameTable<SpeciationSolver> kSpeciationSolverNames{
    {{SpeciationSolver::kRobust, "robust"}, {SpeciationSolver::kThesis, "thesis"}}};

//! The solver named `name` ("robust" or "thesis"); throws InputError otherwise.
SpeciationSolver ParseSpeciationSolver(const std::string& name) {
  if (const auto solver = kSpeciationSolverNames.Find(name)) return *solver;
  throw io::InputError("--solver: \"" + name + "\" is not a solver; use " +
                       kSpeciationSolverNames.Choices());
}

struct SpeciateArgs {
  InputFile input;  //!< the argument or --in
  std::string out_path;
  std::string solver_name = "robust";  // parsed by ParseSpeciationSolver
  bool allow_extrapolation = false;
};

//! The input columns and what they hold.
enum class Field { kWeakAcid, kStrongAcid, kSalt, kBase, kDg, kTemperature };

struct InputColumn {
  std::string_view name;
  Field field;
};

constexpr std::array<InputColumn, 6> kInputColumns = {{
    {"weak_acid", Field::kWeakAcid},       // beta  [mol/L]
    {"strong_acid", Field::kStrongAcid},   // alpha [mol/L]
    {"salt", Field::kSalt},                // gamma [mol/L]
    {"base", Field::kBase},                // eps   [mol/L]
    {"dg", Field::kDg},                    // dG of the weak acid [cal/mol]
    {"temperature", Field::kTemperature},  // T [K]
}};

constexpr std::array<std::string_view, 5> kOutputColumns = {
    "ph", "x", "delta", "iterations", "restarts"};

//! One checked input row.
struct SpeciationCase {
  int line = 0;                    //!< line number in the input file [-]
  model::Composition composition;  //!< [mol/L]
  double dg_cal_per_mol = 0.0;     //!< [cal/mol]
  double temperature_k = 0.0;      //!< [K]
  double ka = 0.0;                 //!< Ka = exp(-dG/(R T)) [mol/L]  [W89 Eq. 4.2.1]
  double kw = 0.0;                 //!< Kw(T) [(mol/L)^2]  [W89 App. A]
};

//! The solution of one row.
struct SpeciationRow {
  double ph = 0.0;     //!< [-]
  double x = 0.0;      //!< weak acid dissociated [mol/L]
  double delta = 0.0;  //!< water dissociated [mol/L]
  int iterations = 0;  //!< robust: Newton/bisection iterations; thesis: accepted Newton steps
  int restarts = 0;    //!< thesis: singular + negative-[H+] restarts; robust: 0
};

// Reads and checks every row; the first problem (in row order, then column order) throws
// an InputError naming the file, the line and the column.
std::vector<SpeciationCase> ReadCases(const io::CsvTable& table, bool allow_extrapolation) {
  for (const std::string_view name : kOutputColumns) {
    if (table.FindColumn(name)) {
      throw io::InputError(io::CellLocation(table.file, table.header_line, name) +
                           ": the name of an output column of pmbc speciate; rename the input "
                           "column");
    }
  }
  // Required columns sorted by their position in the file, so the first bad cell of a
  // row is the leftmost one.
  std::vector<std::pair<std::size_t, Field>> columns;
  for (const InputColumn& c : kInputColumns) {
    columns.emplace_back(table.ColumnIndex(c.name), c.field);
  }
  std::sort(columns.begin(), columns.end());

  std::vector<SpeciationCase> cases;
  cases.reserve(table.rows.size());
  for (const io::CsvRow& row : table.rows) {
    SpeciationCase sc;
    sc.line = row.line;
    std::size_t temperature_column = 0;
    std::size_t dg_column = 0;
    for (const auto& [index, field] : columns) {
      const std::string& cell = row.cells[index];
      const std::string& name = table.header[index];
      const double value = table.Number(row, index);
      const auto where = [&] { return io::CellLocation(table.file, row.line, name) + ": "; };
      const auto check_concentration = [&] {
        if (value < 0.0) {
          throw io::InputError(where() + "\"" + cell +
                               "\" is negative; concentrations must be >= 0 mol/L");
        }
        return value;
      };
      switch (field) {
        case Field::kWeakAcid:
          sc.composition.weak_acid = check_concentration();
          break;
        case Field::kStrongAcid:
          sc.composition.strong_acid = check_concentration();
          break;
        case Field::kSalt:
          sc.composition.salt = check_concentration();
          break;
        case Field::kBase:
          sc.composition.base = check_concentration();
          break;
        case Field::kDg:
          dg_column = index;
          sc.dg_cal_per_mol = value;
          break;
        case Field::kTemperature:
          temperature_column = index;
          if (!(value > 0.0)) {
            throw io::InputError(where() + "\"" + cell +
                                 "\" is not a temperature; it must be > 0 K (absolute)");
          }
          if (!allow_extrapolation && !model::InsideWaterFitRange(value)) {
            throw io::InputError(where() + io::FormatDouble(value) +
                                 " K is outside 273-333 K, the range Kw(T) was fitted on "
                                 "[W89 App. A]; pass --allow-extrapolation to use it anyway");
          }
          sc.temperature_k = value;
          break;
      }
    }
    // Only reachable with --allow-extrapolation or an extreme dG: constants a double
    // cannot hold.
    sc.ka = model::DissociationConstant(sc.dg_cal_per_mol, sc.temperature_k);
    if (!std::isfinite(sc.ka)) {
      throw io::InputError(io::CellLocation(table.file, row.line, table.header[dg_column]) + ": " +
                           io::FormatDouble(sc.dg_cal_per_mol) +
                           " cal/mol makes Ka = exp(-dG/(R T)) overflow at " +
                           io::FormatDouble(sc.temperature_k) + " K");
    }
    sc.kw = model::WaterIonProduct(sc.temperature_k);
    if (!(sc.kw > 0.0) || !std::isfinite(sc.kw)) {
      throw io::InputError(
          io::CellLocation(table.file, row.line, table.header[temperature_column]) +
          ": Kw(T) is not a positive finite number at " + io::FormatDouble(sc.temperature_k) +
          " K [W89 App. A]");
    }
    cases.push_back(sc);
  }
  return cases;
}

// Solves every row. A row that does not converge is a numerical failure (exit code 1).
std::vector<SpeciationRow> Solve(const std::string& file,
                                 const std::vector<SpeciationCase>& cases,
                                 SpeciationSolver solver) {
  std::vector<SpeciationRow> out;
  out.reserve(cases.size());
  // PMBC.BAS DataGen carries (x, delta) from one solve to the next, starting from
  // x1 = .1D-4, del1 = 0D0; here the rows play the role of successive passes.
  model::ThesisNewtonState state;
  for (const SpeciationCase& sc : cases) {
    SpeciationRow row;
    bool converged = true;
    if (solver == SpeciationSolver::kRobust) {
      const model::SpeciationResult s =
          model::SolveSpeciation(sc.composition, sc.dg_cal_per_mol, sc.temperature_k);
      row = {.ph = s.ph, .x = s.x, .delta = s.delta, .iterations = s.iterations, .restarts = 0};
      converged = s.status == model::SpeciationStatus::kConverged;
    } else {
      const model::ThesisSpeciationResult s =
          model::ThesisSpeciation(sc.composition, sc.ka, sc.kw, state);
      row = {.ph = s.ph,
             .x = state.x,
             .delta = state.delta,
             .iterations = s.iterations,
             .restarts = s.singular_restarts + s.negative_restarts};
      converged = s.converged;
    }
    if (!converged || !std::isfinite(row.ph)) {
      throw std::runtime_error(file + " line " + std::to_string(sc.line) + ": the " +
                               std::string(kSpeciationSolverNames.Name(solver)) +
                               " speciation did not converge (" + std::to_string(row.iterations) +
                               " iterations, " + std::to_string(row.restarts) + " restarts, pH " +
                               io::FormatDouble(row.ph) + "); no output written");
    }
    out.push_back(row);
  }
  return out;
}

int RunSpeciate(const SpeciateArgs& args) {
  const SpeciationSolver solver = ParseSpeciationSolver(args.solver_name);
  io::CheckPaths({args.input.Named()}, {{"--out", args.out_path}});
  const io::CsvTable table = io::ReadCsvFile(args.input.path);
  const std::vector<SpeciationCase> cases = ReadCases(table, args.allow_extrapolation);
  const std::vector<SpeciationRow> results = Solve(table.file, cases, solver);

  io::WriteOutput({"--out", args.out_path}, [&](std::ostream& out) {
    std::vector<std::string> header = table.header;
    header.insert(header.end(), kOutputColumns.begin(), kOutputColumns.end());
    io::WriteCsvRow(out, header);
    for (std::size_t i = 0; i < table.rows.size(); ++i) {
      std::vector<std::string> cells = table.rows[i].cells;
      const SpeciationRow& r = results[i];
      cells.push_back(io::FormatDouble(r.ph));
      cells.push_back(io::FormatDouble(r.x));
      cells.push_back(io::FormatDouble(r.delta));
      cells.push_back(std::to_string(r.iterations));
      cells.push_back(std::to_string(r.restarts));
      io::WriteCsvRow(out, cells);
    }
  });
  return kExitOk;
}

}  // namespace

void AddSpeciateCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<SpeciateArgs>();
  auto* sub = app.add_subcommand(
      "speciate", "Equilibrium pH of each composition in a CSV file [W89 Eqs 3.4.1-3.4.3]");
  sub->footer(
      "Input columns (header row, any order): weak_acid, strong_acid, salt, base [mol/L], "
      "dg [cal/mol], temperature [K]; other columns are copied through.\n"
      "Output: the input columns as read, then ph, x [mol/L], delta [mol/L], iterations, "
      "restarts. A row that does not converge fails the command (exit code 1). See "
      "docs/cli.md.");
  AddInputFile(*sub, args->input, "input", "Input CSV file of compositions");
  sub->add_option("--out", args->out_path, "Output CSV file (written whole or not at all)")
      ->required()
      ->type_name("FILE");
  sub->add_option("--solver",
                  args->solver_name,
                  "robust: safeguarded Newton in pH, each row on its own; thesis: PMBC.BAS's "
                  "2x2 Newton on (x, delta), each row warm-started from the previous row's "
                  "(x, delta), the first from (1e-5, 0)")
      ->check(CLI::IsMember(kSpeciationSolverNames.Names()))
      ->type_name("NAME")
      ->capture_default_str();
  sub->add_flag("--allow-extrapolation",
                args->allow_extrapolation,
                "Accept temperatures outside 273-333 K, the range Kw(T) was fitted on "
                "[W89 App. A]");
  sub->callback([&action, args] {
    FinishInputFile(args->input);
    action = [args] { return RunSpeciate(*args); };
  });
}

}  // namespace pmbc::app
