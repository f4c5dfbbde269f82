// The recorded mixer inputs of a run (`pmbc run --record-inputs`), one row per pass, and
// their checked reading (`pmbc replay`). Columns: docs/cli.md, "Recorded inputs".
#pragma once

#include <string>
#include <vector>

#include "control/closed_loop.hpp"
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

//! Parses the text of an inputs CSV named `file` (for the messages). Throws InputError
//! naming the file, the line and the column of the first problem.
RecordedInputs ParseInputsCsv(const std::string& text, const std::string& file);

}  // namespace pmbc::scenario
