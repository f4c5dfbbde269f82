#include "inputs_csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <optional>
#include <sstream>
#include <string_view>

#include "atomic_file.hpp"
#include "cli_error.hpp"

namespace pmbc::app {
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

constexpr std::array<const char*, kColumnCount> kNames = {
    "time_s",           "af_lpm",         "bf1_lpm",         "bf2_lpm",
    "weak_acid_in",     "strong_acid_in", "salt_in",         "dg_in",
    "t_in_k",           "dt_s",           "mixer_volume_l",  "base_concentration",
    "base_temperature_k", "blender",      "blender_volume_l"};

// Where a message points.
std::string At(const std::string& file, std::size_t line, std::size_t col) {
  return file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": ";
}

// The fields of one line, split at commas (no quoting: every field is a number or a name).
std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> f;
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = line.find(',', pos);
    if (comma == std::string_view::npos) {
      f.push_back(line.substr(pos));
      return f;
    }
    f.push_back(line.substr(pos, comma - pos));
    pos = comma + 1;
  }
}

// The 1-based character column where field `index` of `line` starts.
std::size_t FieldColumn(const std::vector<std::string_view>& fields, std::size_t index) {
  std::size_t col = 1;
  for (std::size_t i = 0; i < index; ++i) col += fields[i].size() + 1;
  return col;
}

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
    row += FormatDouble(v[i]);
  }
  return row + '\n';
}

RecordedInputs ParseInputsCsv(const std::string& text, const std::string& file) {
  // Lines, with their numbers; a final newline and a '\r' before each '\n' are accepted.
  std::vector<std::string_view> lines;
  {
    std::string_view rest(text);
    while (!rest.empty()) {
      const std::size_t nl = rest.find('\n');
      std::string_view line = rest.substr(0, nl);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      lines.push_back(line);
      if (nl == std::string_view::npos) break;
      rest.remove_prefix(nl + 1);
    }
  }
  if (lines.empty() || lines[0].empty()) {
    throw InputError(At(file, 1, 1) + "empty file; expected a header line: " +
                     InputsCsvHeader().substr(0, InputsCsvHeader().size() - 1));
  }

  // The header: which field holds which column.
  const std::vector<std::string_view> header = Split(lines[0]);
  std::array<std::optional<std::size_t>, kColumnCount> where{};
  for (std::size_t i = 0; i < header.size(); ++i) {
    std::size_t c = 0;
    while (c < kColumnCount && header[i] != kNames[c]) ++c;
    if (c == kColumnCount) {
      throw InputError(At(file, 1, FieldColumn(header, i)) + "unknown column '" +
                       std::string(header[i]) + "' (field " + std::to_string(i + 1) +
                       "); the columns are listed in docs/cli.md");
    }
    if (where[c]) {
      throw InputError(At(file, 1, FieldColumn(header, i)) + "column '" + kNames[c] +
                       "' appears twice");
    }
    where[c] = i;
  }
  for (std::size_t c = 0; c < kFirstPlantColumn; ++c) {
    if (!where[c]) {
      throw InputError(At(file, 1, 1) + "missing column '" + kNames[c] + "'");
    }
  }

  RecordedInputs out;
  std::array<double, kColumnCount> first{};
  std::size_t row = 0;
  for (std::size_t ln = 1; ln < lines.size(); ++ln) {
    const std::size_t line_no = ln + 1;
    if (lines[ln].empty()) {
      if (ln + 1 == lines.size()) break;  // the file's final newline
      throw InputError(At(file, line_no, 1) + "empty line; every row needs " +
                       std::to_string(header.size()) + " fields");
    }
    const std::vector<std::string_view> f = Split(lines[ln]);
    if (f.size() != header.size()) {
      throw InputError(At(file, line_no, 1) + std::to_string(f.size()) + " fields; the header has " +
                       std::to_string(header.size()));
    }
    std::array<double, kColumnCount> v{};
    for (std::size_t c = 0; c < kColumnCount; ++c) {
      if (!where[c]) continue;
      const std::size_t i = *where[c];
      const std::string_view cell = f[i];
      double x = 0.0;
      const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), x);
      if (cell.empty() || r.ec != std::errc() || r.ptr != cell.data() + cell.size() ||
          !std::isfinite(x)) {
        throw InputError(At(file, line_no, FieldColumn(f, i)) + kNames[c] + " '" +
                         std::string(cell) + "' is not a finite number");
      }
      v[c] = x;
    }
    auto fail = [&](std::size_t c, const std::string& what) {
      std::ostringstream os;
      os << At(file, line_no, FieldColumn(f, *where[c])) << kNames[c] << " " << FormatDouble(v[c])
         << " " << what;
      throw InputError(os.str());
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
      if (where[kBlenderVolume] && !(v[kBlenderVolume] > 0.0)) fail(kBlenderVolume, "L must be > 0");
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
          fail(c, "differs from the first row's " + FormatDouble(first[c]) +
                      "; the plant's parameters must be the same in every row");
        }
      }
      // Pass k of a run starts at t_0 + k dt; allow the rounding of a hand-written file.
      const double dt = out.plant.dt_s;
      const double expected = first[kTime] + static_cast<double>(row) * dt;
      constexpr double kTimeRelTol = 1e-6;  // of dt: far below any other sampling
      if (!(std::abs(v[kTime] - expected) <= kTimeRelTol * dt)) {
        fail(kTime, "s is not the first row's time plus " + std::to_string(row) + " x dt_s " +
                        FormatDouble(dt) + " s (= " + FormatDouble(expected) +
                        "); rows must be consecutive passes");
      }
    }
    model::MixerInputs in;
    in.influent.flow_lpm = v[kAf];
    in.base_flow_1_lpm = v[kBf1];
    in.base_flow_2_lpm = v[kBf2];
    in.influent.composition = {.weak_acid = v[kWeakAcid],
                               .strong_acid = v[kStrongAcid],
                               .salt = v[kSalt],
                               .base = 0.0};
    in.influent.dg_cal_per_mol = v[kDg];
    in.influent.temperature_k = v[kTin];
    out.time_s.push_back(v[kTime]);
    out.inputs.push_back(in);
    ++row;
  }
  if (out.inputs.empty()) {
    throw InputError(At(file, 2, 1) + "no data rows after the header");
  }
  return out;
}

}  // namespace pmbc::app
