#include "scenario/recorded_inputs.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <istream>
#include <optional>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/input_error.hpp"

namespace pmbc::scenario {
namespace {

// The columns every inputs CSV must have: the pass's time and the mixers' inputs.
enum Column : std::size_t {
  kTime,
  kAf,
  kBf1,
  kBf2,
  kWeakAcid,
  kStrongAcid,
  kSalt,
  kDg,
  kTin,
  // Plant columns: optional; constant over the file; the thesis's plant when absent.
  kDt,
  kMixerVolume,
  kBaseConcentration,
  kBaseTemperature,
  kBlender,
  kBlenderVolume,
  kColumnCount
};
constexpr std::size_t kFirstPlantColumn = kDt;

constexpr std::array<const char*, kColumnCount> kNames = {"time_s",
                                                          "af_lpm",
                                                          "bf1_lpm",
                                                          "bf2_lpm",
                                                          "weak_acid_in",
                                                          "strong_acid_in",
                                                          "salt_in",
                                                          "dg_in",
                                                          "t_in_k",
                                                          "dt_s",
                                                          "mixer_volume_l",
                                                          "base_concentration",
                                                          "base_temperature_k",
                                                          "blender",
                                                          "blender_volume_l"};

}  // namespace

std::string InputsCsvHeader() {
  std::string h;
  for (std::size_t i = 0; i < kColumnCount; ++i) {
    if (i > 0) h += ',';
    h += kNames[i];
  }
  return h + '\n';
}

std::string InputsCsvRow(const control::PassRecord& r, const model::PlantParams& p) {
  const double v[] = {r.time_s,
                      r.influent.flow_lpm,
                      r.base_flow_1_lpm,
                      r.base_flow_2_lpm,
                      r.influent.composition.weak_acid,
                      r.influent.composition.strong_acid,
                      r.influent.composition.salt,
                      r.influent.dg_cal_per_mol,
                      r.influent.temperature_k,
                      p.dt_s,
                      p.mixer_volume_l,
                      p.base_concentration,
                      p.base_temperature_k,
                      p.blender ? 1.0 : 0.0,
                      p.blender_volume_l};
  std::string row;
  for (std::size_t i = 0; i < std::size(v); ++i) {
    if (i > 0) row += ',';
    row += io::FormatDouble(v[i]);
  }
  return row + '\n';
}

RecordedInputsReader::RecordedInputsReader(std::istream& in, const std::string& file)
    : csv_(in, file) {
  static_assert(kColumns == kColumnCount);
  // The header: which cell holds which column.
  const std::vector<std::string>& header = csv_.header();
  for (std::size_t i = 0; i < header.size(); ++i) {
    std::size_t c = 0;
    while (c < kColumnCount && header[i] != kNames[c]) ++c;
    if (c == kColumnCount) {
      throw io::InputError(io::CellLocation(file, csv_.header_line(), header[i]) +
                           ": unknown column (cell " + std::to_string(i + 1) +
                           " of the header); the columns are listed in docs/cli.md");
    }
    where_[c] = i;  // io::CsvReader refuses a name that appears twice
  }
  const io::CsvTable names{
      .file = file, .header_line = csv_.header_line(), .header = header, .rows = {}};
  for (std::size_t c = 0; c < kFirstPlantColumn; ++c) {
    if (!where_[c]) (void)names.ColumnIndex(kNames[c]);  // throws: missing from the header
  }
  have_pending_ = ReadRow(pending_);
  if (!have_pending_) {
    throw io::InputError(file + " line " + std::to_string(csv_.header_line() + 1) +
                         ": no data rows after the header");
  }
}

bool RecordedInputsReader::ReadRow(std::array<double, kColumns>& v) {
  io::CsvRow r;
  if (!csv_.Next(r)) return false;
  const std::string& file = csv_.file();
  v = {};
  for (std::size_t c = 0; c < kColumnCount; ++c) {
    if (where_[c]) v[c] = io::ParseNumber(r.cells[*where_[c]], file, r.line, kNames[c]);
  }
  auto fail = [&](std::size_t c, const std::string& what) {
    throw io::InputError(io::CellLocation(file, r.line, kNames[c]) + ": " + io::FormatDouble(v[c]) +
                         " " + what);
  };
  for (std::size_t c : {kAf, kBf1, kBf2}) {
    if (v[c] < 0.0) fail(c, "L/min must be >= 0");
  }
  for (std::size_t c : {kWeakAcid, kStrongAcid, kSalt}) {
    if (v[c] < 0.0) fail(c, "mol/L must be >= 0");
  }
  if (!(v[kTin] > 0.0)) fail(kTin, "K must be > 0");
  const std::array<std::optional<std::size_t>, kColumns>& where = where_;
  if (rows_ == 0) {
    first_ = v;
    if (where[kDt] && !(v[kDt] > 0.0)) fail(kDt, "s must be > 0");
    if (where[kMixerVolume] && !(v[kMixerVolume] > 0.0)) fail(kMixerVolume, "L must be > 0");
    if (where[kBaseConcentration] && !(v[kBaseConcentration] > 0.0)) {
      fail(kBaseConcentration, "mol/L must be > 0");
    }
    if (where[kBaseTemperature] && !(v[kBaseTemperature] > 0.0)) {
      fail(kBaseTemperature, "K must be > 0");
    }
    if (where[kBlender] && v[kBlender] != 0.0 && v[kBlender] != 1.0) {
      fail(kBlender, "must be 0 (no blender) or 1");
    }
    if (where[kBlenderVolume] && !(v[kBlenderVolume] > 0.0)) fail(kBlenderVolume, "L must be > 0");
    model::PlantParams& p = plant_;
    if (where[kDt]) p.dt_s = v[kDt];
    if (where[kMixerVolume]) p.mixer_volume_l = v[kMixerVolume];
    if (where[kBaseConcentration]) p.base_concentration = v[kBaseConcentration];
    if (where[kBaseTemperature]) p.base_temperature_k = v[kBaseTemperature];
    if (where[kBlender]) p.blender = v[kBlender] == 1.0;
    if (where[kBlenderVolume]) p.blender_volume_l = v[kBlenderVolume];
  } else {
    for (std::size_t c = kFirstPlantColumn; c < kColumnCount; ++c) {
      if (where[c] && v[c] != first_[c]) {
        fail(c,
             "differs from the first row's " + io::FormatDouble(first_[c]) +
                 "; the plant's parameters must be the same in every row");
      }
    }
    // Pass k of a run starts at t_0 + k dt; allow the rounding of a hand-written file.
    const double dt = plant_.dt_s;
    const double expected = first_[kTime] + static_cast<double>(rows_) * dt;
    constexpr double kTimeRelTol = 1e-6;  // of dt: far below any other sampling
    if (!(std::abs(v[kTime] - expected) <= kTimeRelTol * dt)) {
      fail(kTime,
           "s is not the first row's time plus " + std::to_string(rows_) + " x dt_s " +
               io::FormatDouble(dt) + " s (= " + io::FormatDouble(expected) +
               "); rows must be consecutive passes");
    }
  }
  ++rows_;
  return true;
}

bool RecordedInputsReader::Next(double& time_s, model::MixerInputs& inputs) {
  std::array<double, kColumns> v;
  if (have_pending_) {
    v = pending_;
    have_pending_ = false;
  } else if (!ReadRow(v)) {
    return false;
  }
  time_s = v[kTime];
  inputs = {};
  inputs.influent.flow_lpm = v[kAf];
  inputs.base_flow_1_lpm = v[kBf1];
  inputs.base_flow_2_lpm = v[kBf2];
  inputs.influent.composition = {
      .weak_acid = v[kWeakAcid], .strong_acid = v[kStrongAcid], .salt = v[kSalt], .base = 0.0};
  inputs.influent.dg_cal_per_mol = v[kDg];
  inputs.influent.temperature_k = v[kTin];
  return true;
}

namespace {

// Runs `read` (which reads `in` with a RecordedInputsReader). On an InputError, reads `in`
// again from the start with io::CheckCsv, so that a problem of the CSV's form anywhere in
// the file is reported before any problem of its contents, as io::ParseCsv (which reads the
// whole text first) has always done; else passes the error on.
template <typename Read>
void InParseCsvOrder(std::istream& in, const std::string& file, Read&& read) {
  try {
    read();
  } catch (const io::InputError&) {
    in.clear();
    in.seekg(0);
    io::CheckCsv(in, file);
    throw;
  }
}

}  // namespace

void CheckInputsCsv(std::istream& in, const std::string& file) {
  InParseCsvOrder(in, file, [&] {
    RecordedInputsReader reader(in, file);
    double time_s = 0.0;
    model::MixerInputs inputs;
    while (reader.Next(time_s, inputs)) {
    }
  });
}

RecordedInputs ParseInputsCsv(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  RecordedInputs out;
  InParseCsvOrder(in, file, [&] {
    RecordedInputsReader reader(in, file);
    out.plant = reader.plant();
    double time_s = 0.0;
    model::MixerInputs inputs;
    while (reader.Next(time_s, inputs)) {
      out.time_s.push_back(time_s);
      out.inputs.push_back(inputs);
    }
  });
  return out;
}

}  // namespace pmbc::scenario
