#include "scenario/recorded_inputs.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>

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

RecordedInputs ParseInputsCsv(const std::string& text, const std::string& file) {
  // The dialect, its line numbers and its number reading are io/csv.hpp's.
  const io::CsvTable table = io::ParseCsv(text, file);

  // The header: which cell holds which column.
  std::array<std::optional<std::size_t>, kColumnCount> where{};
  for (std::size_t i = 0; i < table.header.size(); ++i) {
    std::size_t c = 0;
    while (c < kColumnCount && table.header[i] != kNames[c]) ++c;
    if (c == kColumnCount) {
      throw io::InputError(io::CellLocation(file, table.header_line, table.header[i]) +
                           ": unknown column (cell " + std::to_string(i + 1) +
                           " of the header); the columns are listed in docs/cli.md");
    }
    where[c] = i;  // io::ParseCsv refuses a name that appears twice
  }
  for (std::size_t c = 0; c < kFirstPlantColumn; ++c) {
    if (!where[c]) (void)table.ColumnIndex(kNames[c]);  // throws: missing from the header
  }
  if (table.rows.empty()) {
    throw io::InputError(file + " line " + std::to_string(table.header_line + 1) +
                         ": no data rows after the header");
  }

  RecordedInputs out;
  std::array<double, kColumnCount> first{};
  std::size_t row = 0;
  for (const io::CsvRow& r : table.rows) {
    std::array<double, kColumnCount> v{};
    for (std::size_t c = 0; c < kColumnCount; ++c) {
      if (where[c]) v[c] = table.Number(r, *where[c]);
    }
    auto fail = [&](std::size_t c, const std::string& what) {
      throw io::InputError(io::CellLocation(file, r.line, kNames[c]) + ": " +
                           io::FormatDouble(v[c]) + " " + what);
    };
    for (std::size_t c : {kAf, kBf1, kBf2}) {
      if (v[c] < 0.0) fail(c, "L/min must be >= 0");
    }
    for (std::size_t c : {kWeakAcid, kStrongAcid, kSalt}) {
      if (v[c] < 0.0) fail(c, "mol/L must be >= 0");
    }
    if (!(v[kTin] > 0.0)) fail(kTin, "K must be > 0");
    if (row == 0) {
      first = v;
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
      if (where[kBlenderVolume] && !(v[kBlenderVolume] > 0.0))
        fail(kBlenderVolume, "L must be > 0");
      model::PlantParams& p = out.plant;
      if (where[kDt]) p.dt_s = v[kDt];
      if (where[kMixerVolume]) p.mixer_volume_l = v[kMixerVolume];
      if (where[kBaseConcentration]) p.base_concentration = v[kBaseConcentration];
      if (where[kBaseTemperature]) p.base_temperature_k = v[kBaseTemperature];
      if (where[kBlender]) p.blender = v[kBlender] == 1.0;
      if (where[kBlenderVolume]) p.blender_volume_l = v[kBlenderVolume];
    } else {
      for (std::size_t c = kFirstPlantColumn; c < kColumnCount; ++c) {
        if (where[c] && v[c] != first[c]) {
          fail(c,
               "differs from the first row's " + io::FormatDouble(first[c]) +
                   "; the plant's parameters must be the same in every row");
        }
      }
      // Pass k of a run starts at t_0 + k dt; allow the rounding of a hand-written file.
      const double dt = out.plant.dt_s;
      const double expected = first[kTime] + static_cast<double>(row) * dt;
      constexpr double kTimeRelTol = 1e-6;  // of dt: far below any other sampling
      if (!(std::abs(v[kTime] - expected) <= kTimeRelTol * dt)) {
        fail(kTime,
             "s is not the first row's time plus " + std::to_string(row) + " x dt_s " +
                 io::FormatDouble(dt) + " s (= " + io::FormatDouble(expected) +
                 "); rows must be consecutive passes");
      }
    }
    model::MixerInputs in;
    in.influent.flow_lpm = v[kAf];
    in.base_flow_1_lpm = v[kBf1];
    in.base_flow_2_lpm = v[kBf2];
    in.influent.composition = {
        .weak_acid = v[kWeakAcid], .strong_acid = v[kStrongAcid], .salt = v[kSalt], .base = 0.0};
    in.influent.dg_cal_per_mol = v[kDg];
    in.influent.temperature_k = v[kTin];
    out.time_s.push_back(v[kTime]);
    out.inputs.push_back(in);
    ++row;
  }
  return out;
}

}  // namespace pmbc::scenario
