// The run CSV's set_point column: written after time_s by the streaming writer, read back by
// RunCsvRow when present, checked (0-14 pH), and optional (a run CSV written before it reads).
#include "scenario/run_csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "io/csv.hpp"

namespace pmbc::scenario {
namespace {

// The header and one row of a pass at set point `setpoint_ph`, as RunCsvWriter writes them.
std::string OnePassCsv(double setpoint_ph) {
  control::PassRecord r;
  r.time_s = 0.2;
  r.setpoint_ph = setpoint_ph;
  r.ph = {2.0, 3.5, 7.0};
  r.ph_filtered = {2.0, 3.5, 7.0};
  r.split = 0.6;
  r.influent.flow_lpm = 2.0;
  r.influent.temperature_k = 298.0;
  r.t_mid_k = r.t_out_k = 298.0;
  r.wastewater_flow_filt_lpm = 2.0;
  std::ostringstream os;
  RunCsvWriter writer(os, false);
  writer.Write(r);
  return os.str();
}

// `csv` without its column `name`.
std::string DropColumn(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line, out;
  std::size_t drop = std::string::npos;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream cs(line);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    if (drop == std::string::npos) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i] == name) drop = i;
      }
    }
    std::string kept;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (i == drop) continue;
      if (!kept.empty()) kept += ',';
      kept += cells[i];
    }
    out += kept + "\n";
  }
  return out;
}

TEST(RunCsv, SetPointIsTheSecondColumnAndReadsBack) {
  const std::string csv = OnePassCsv(5.0);
  EXPECT_EQ(csv.rfind("time_s,set_point,ph_in,", 0), 0u);
  const io::CsvTable t = io::ParseCsv(csv, "run.csv");
  ASSERT_EQ(t.rows.size(), 1u);
  RunCsvRow row;
  EXPECT_EQ(ReadRunRow(t, t.rows[0], row), std::nullopt);
  EXPECT_EQ(row.setpoint_ph, 5.0);
  EXPECT_EQ(row.time_s, 0.2);
}

TEST(RunCsv, ARunCsvWithoutTheSetPointColumnStillReads) {
  const io::CsvTable t = io::ParseCsv(DropColumn(OnePassCsv(7.0), "set_point"), "old.csv");
  ASSERT_TRUE(IsRunCsv(t));
  RunCsvRow row;
  EXPECT_EQ(ReadRunRow(t, t.rows[0], row), std::nullopt);
  EXPECT_TRUE(std::isnan(row.setpoint_ph));
}

TEST(RunCsv, ASetPointOutsideZeroToFourteenNamesTheLineAndColumn) {
  const io::CsvTable t = io::ParseCsv(OnePassCsv(15.0), "run.csv");
  RunCsvRow row;
  const std::optional<std::string> problem = ReadRunRow(t, t.rows[0], row);
  ASSERT_TRUE(problem.has_value());
  EXPECT_EQ(*problem, "run.csv line 2, column 'set_point': set point 15 pH is outside 0-14");
}

}  // namespace
}  // namespace pmbc::scenario
