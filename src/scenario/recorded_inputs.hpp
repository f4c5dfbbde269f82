// The recorded mixer inputs of a run (`pmbc run --record-inputs`), one row per pass, and
// their checked reading (`pmbc replay`). Columns: docs/cli.md, "Recorded inputs".
#pragma once

#include <array>
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "control/closed_loop.hpp"
#include "io/csv.hpp"
#include "model/mixer.hpp"

namespace pmbc::scenario {

//! The header of an inputs CSV, as `run --record-inputs` writes it (with its newline).
std::string InputsCsvHeader();

//! One row of an inputs CSV for a pass of a run on the plant `p` (with its newline). Every
//! number in shortest round-trip form, so that reading it back gives the same doubles.
std::string InputsCsvRow(const control::PassRecord& r, const model::PlantParams& p);

//! The contents of an inputs CSV.
struct RecordedInputs {
  std::vector<double> time_s;              //!< each pass's time_s, as written [s]
  std::vector<model::MixerInputs> inputs;  //!< each pass's mixer inputs
  model::PlantParams plant;                //!< from the plant columns, else the thesis's
};

//! Reads an inputs CSV row by row (memory independent of its length), with ParseInputsCsv's
//! checks and messages. The constructor reads the header and the first data row (which
//! holds the plant columns); each Next() gives one pass. A row is checked when it is read,
//! so the first problem met is the first in the file, whereas ParseInputsCsv and
//! CheckInputsCsv report a problem of the CSV's form (io/csv.hpp) before any problem of the
//! contents: run CheckInputsCsv first to get the same message as they do.
class RecordedInputsReader {
 public:
  //! Reads the header and the first row of `in`; `file` names it in messages. Throws
  //! InputError naming the file, the line and the column of a problem. `in` must outlive
  //! the reader.
  RecordedInputsReader(std::istream& in, const std::string& file);

  //! From the plant columns of the first row, else the thesis's plant.
  [[nodiscard]] const model::PlantParams& plant() const { return plant_; }

  //! The next pass's time_s [s] and mixer inputs; false after the last row. Throws
  //! InputError naming the file, the line and the column of the row's first problem.
  bool Next(double& time_s, model::MixerInputs& inputs);

  static constexpr std::size_t kColumns = 15;  //!< known columns (docs/cli.md)

 private:
  // Reads and checks the next data row into `v`; false at the end of the file.
  bool ReadRow(std::array<double, kColumns>& v);

  io::CsvReader csv_;
  std::array<std::optional<std::size_t>, kColumns> where_{};  // cell of each known column
  std::array<double, kColumns> first_{};                      // the first row's values
  std::array<double, kColumns> pending_{};                    // the first row, until Next
  bool have_pending_ = false;
  std::size_t rows_ = 0;  // data rows read
  model::PlantParams plant_;
};

//! Reads the inputs CSV `in` (named `file` in messages) to its end, keeping nothing, and
//! throws the InputError ParseInputsCsv would throw for the same text. `in` must be a file
//! or string stream: on a problem it is read again from the start.
void CheckInputsCsv(std::istream& in, const std::string& file);

//! Parses the text of an inputs CSV named `file` (for the messages). Throws InputError
//! naming the file, the line and the column of the first problem.
RecordedInputs ParseInputsCsv(const std::string& text, const std::string& file);

}  // namespace pmbc::scenario
