#include "batch/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "batch/resume.hpp"
#include "batch/stats.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/input_error.hpp"
#include "scenario/measures.hpp"

namespace pmbc::batch {
namespace {

std::size_t MeasureIndex(const std::string& name) {
  const auto& ms = scenario::Measures();
  for (std::size_t k = 0; k < ms.size(); ++k) {
    if (ms[k].name == name) return k;
  }
  throw std::logic_error("unknown measure " + name);
}

std::string Join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (std::size_t k = 0; k < v.size(); ++k) out += (k ? sep : "") + v[k];
  return out;
}

std::string CsvNumber(double v) { return std::isfinite(v) ? io::FormatDouble(v) : ""; }

std::string MdNumber(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.5g", v);
  return buf;
}

std::string MdSigned(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%+.5g", v);
  return buf;
}

std::string MdInterval(const SampleStats& s) {
  if (!std::isfinite(s.half_width)) return "-";
  return MdNumber(s.low()) + " to " + MdNumber(s.high());
}

int CoordinateIndex(const ReportDesign& d, const std::string& name) {
  for (std::size_t k = 0; k < d.coordinates.size(); ++k) {
    if (d.coordinates[k] == name) return static_cast<int>(k);
  }
  return -1;
}

// Position of a label in its coordinate's design order (unknown labels last).
std::size_t LabelRank(const ReportDesign& d, int coordinate, const std::string& label) {
  const auto& labels = d.labels[static_cast<std::size_t>(coordinate)];
  const auto it = std::find(labels.begin(), labels.end(), label);
  return static_cast<std::size_t>(it - labels.begin());
}

struct Group {
  std::vector<std::string> key;             // labels of the --by coordinates
  std::vector<std::vector<double>> values;  // per measure
  std::vector<std::vector<double>> diffs;   // per measure, paired differences
  int cases = 0, failed = 0;
};

}  // namespace

ReportDesign ParseDesign(const StudyRecord& study) {
  ReportDesign d;
  d.name = study.name;
  d.pmbc_version = study.pmbc_version;
  d.case_count = study.case_count;
  try {
    const auto j = nlohmann::ordered_json::parse(study.design);
    const auto& cases = j.at("cases");
    if (!cases.empty()) {
      d.coordinates.push_back("case");
      d.labels.push_back(cases.get<std::vector<std::string>>());
    }
    for (const auto& a : j.at("axes")) {
      d.coordinates.push_back(a.at("name").get<std::string>());
      d.labels.push_back(a.at("values").get<std::vector<std::string>>());
    }
    d.seeds = j.at("seeds").get<std::vector<std::int64_t>>();
    d.rng = j.at("rng").get<std::string>();
    d.measures = j.at("measures").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("the results db's study design is malformed: " +
                             std::string(e.what()));
  }
  return d;
}

std::vector<std::string> RowCoordinates(const ReportDesign& design, const ResultRow& row) {
  std::vector<std::string> out(design.coordinates.size());
  const auto j = nlohmann::ordered_json::parse(row.coordinates);
  for (std::size_t k = 0; k < design.coordinates.size(); ++k) {
    if (j.contains(design.coordinates[k])) out[k] = j[design.coordinates[k]].get<std::string>();
  }
  return out;
}

void CheckReportOptions(const ReportDesign& design, ReportOptions& o) {
  for (const std::string& b : o.by) {
    if (CoordinateIndex(design, b) < 0) {
      throw io::InputError(
          "--by '" + b + "': not an axis of study '" + design.name + "'; its axes are: " +
          (design.coordinates.empty() ? std::string("(none)") : Join(design.coordinates, ", ")));
    }
  }
  for (const std::string& m : o.measures) {
    if (!scenario::FindMeasure(m))
      throw io::InputError("--measures '" + m +
                           "': not a measure; measures are: " + scenario::MeasureNames());
  }
  if (o.baseline) {
    auto& [axis, value] = *o.baseline;
    const int c = CoordinateIndex(design, axis);
    if (c < 0) {
      throw io::InputError("--baseline '" + axis + "=" + value + "': '" + axis +
                           "' is not an axis of study '" + design.name +
                           "'; its axes are: " + Join(design.coordinates, ", "));
    }
    if (std::find(o.by.begin(), o.by.end(), axis) == o.by.end()) {
      throw io::InputError("--baseline '" + axis + "=" + value +
                           "': group by that axis too (--by " +
                           (o.by.empty() ? axis : Join(o.by, ",") + "," + axis) + ")");
    }
    const auto& labels = design.labels[static_cast<std::size_t>(c)];
    std::string found;
    for (const std::string& l : labels) {
      if (l == value) found = l;
    }
    if (found.empty()) {  // 0.60 matches 0.6
      const io::ParsedNumber want = io::ParseNumberText(value);
      for (const std::string& l : labels) {
        const io::ParsedNumber have = io::ParseNumberText(l);
        if (want.problem == io::NumberProblem::kNone && have.problem == io::NumberProblem::kNone &&
            want.value == have.value) {
          found = l;
        }
      }
    }
    if (found.empty()) {
      throw io::InputError("--baseline '" + axis + "=" + value +
                           "': no such value; the values of " + axis +
                           " are: " + Join(labels, ", "));
    }
    value = found;
  }
}

std::string PerCaseCsv(const ReportDesign& design,
                       const std::vector<ResultRow>& rows,
                       const std::vector<std::string>& measures) {
  std::vector<std::string> header = {"case_id", "case_index"};
  for (const std::string& c : design.coordinates) header.push_back(c);
  for (const char* c : {"seed_index", "seed", "rng", "status"}) header.push_back(c);
  for (const std::string& m : measures) header.push_back(m);
  header.push_back("error");
  for (const char* c : {"pmbc_version", "revision"}) header.push_back(c);  // provenance: last
  std::ostringstream os;
  io::WriteCsvRow(os, header);
  std::vector<std::size_t> idx;
  for (const std::string& m : measures) idx.push_back(MeasureIndex(m));
  for (const ResultRow& r : rows) {
    std::vector<std::string> cells = {r.case_id, std::to_string(r.case_index)};
    for (std::string& c : RowCoordinates(design, r)) cells.push_back(std::move(c));
    cells.push_back(std::to_string(r.seed_index));
    cells.push_back(std::to_string(r.seed));
    cells.push_back(r.rng);
    cells.push_back(r.ok ? "ok" : "failed");
    for (std::size_t k : idx) cells.push_back(r.measures[k] ? CsvNumber(*r.measures[k]) : "");
    std::string err = r.error;
    std::replace(err.begin(), err.end(), ',', ';');
    std::replace(err.begin(), err.end(), '\n', ' ');
    std::replace(err.begin(), err.end(), '\r', ' ');
    cells.push_back(err);
    cells.push_back(r.pmbc_version);
    cells.push_back(r.revision);
    io::WriteCsvRow(os, cells);
  }
  return os.str();
}

namespace {

std::string PerCaseMarkdown(const ReportDesign& design,
                            const std::vector<ResultRow>& rows,
                            const std::vector<std::string>& measures) {
  std::ostringstream os;
  os << "| case_id |";
  for (const std::string& c : design.coordinates) os << " " << c << " |";
  os << " seed | status |";
  for (const std::string& m : measures) os << " " << m << " |";
  os << "\n|---|";
  for (std::size_t k = 0; k < design.coordinates.size() + 2; ++k) os << "---|";
  for (std::size_t k = 0; k < measures.size(); ++k) os << "---:|";
  os << "\n";
  for (const ResultRow& r : rows) {
    os << "| " << r.case_id << " |";
    for (const std::string& c : RowCoordinates(design, r)) os << " " << c << " |";
    os << " " << r.seed << " | " << (r.ok ? "ok" : "failed: " + r.error) << " |";
    for (const std::string& m : measures) {
      const auto& v = r.measures[MeasureIndex(m)];
      os << " " << (v ? MdNumber(*v) : "-") << " |";
    }
    os << "\n";
  }
  return os.str();
}

}  // namespace

std::string Report(const ReportDesign& design,
                   const std::vector<ResultRow>& rows,
                   const ReportOptions& o) {
  if (o.per_case) {
    return o.csv ? PerCaseCsv(design, rows, o.measures) : PerCaseMarkdown(design, rows, o.measures);
  }
  std::vector<int> by;
  for (const std::string& b : o.by) by.push_back(CoordinateIndex(design, b));
  std::vector<std::size_t> midx;
  for (const std::string& m : o.measures) midx.push_back(MeasureIndex(m));
  const int base_axis = o.baseline ? CoordinateIndex(design, o.baseline->first) : -1;

  // Groups, and the baseline cases by pair key (every coordinate but the baseline's, and the seed).
  std::map<std::pair<std::vector<std::size_t>, std::vector<std::string>>, Group> groups;
  std::map<std::vector<std::string>, const ResultRow*> baseline;
  std::vector<std::vector<std::string>> coords;
  coords.reserve(rows.size());
  for (const ResultRow& r : rows) coords.push_back(RowCoordinates(design, r));
  auto pair_key = [&](std::size_t i) {
    std::vector<std::string> k = coords[i];
    k[static_cast<std::size_t>(base_axis)].clear();
    k.push_back(std::to_string(rows[i].seed_index));
    return k;
  };
  if (o.baseline) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (coords[i][static_cast<std::size_t>(base_axis)] == o.baseline->second)
        baseline[pair_key(i)] = &rows[i];
    }
  }
  int ok = 0, failed = 0;
  std::map<std::string, std::int64_t> revisions;  // the code revisions the rows came from
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ResultRow& r = rows[i];
    (r.ok ? ok : failed) += 1;
    revisions[r.revision] += 1;
    std::vector<std::size_t> rank;
    std::vector<std::string> key;
    for (int c : by) {
      key.push_back(coords[i][static_cast<std::size_t>(c)]);
      rank.push_back(LabelRank(design, c, key.back()));
    }
    Group& g = groups[{rank, key}];
    if (g.cases == 0) {
      g.key = key;
      g.values.resize(midx.size());
      g.diffs.resize(midx.size());
    }
    g.cases += 1;
    if (!r.ok) g.failed += 1;
    const ResultRow* b = nullptr;
    if (o.baseline) {
      auto it = baseline.find(pair_key(i));
      if (it != baseline.end()) b = it->second;
    }
    for (std::size_t k = 0; k < midx.size(); ++k) {
      const auto& v = r.measures[midx[k]];
      if (r.ok && v) g.values[k].push_back(*v);
      if (b && r.ok && b->ok && v && b->measures[midx[k]])
        g.diffs[k].push_back(*v - *b->measures[midx[k]]);
    }
  }

  std::ostringstream os;
  if (o.csv) {
    std::vector<std::string> header = o.by;
    for (const char* c : {"measure", "n", "mean", "sd", "ci95_low", "ci95_high"})
      header.push_back(c);
    if (o.baseline) {
      for (const char* c : {"pairs", "diff_mean", "diff_sd", "diff_ci95_low", "diff_ci95_high"})
        header.push_back(c);
    }
    io::WriteCsvRow(os, header);
    for (std::size_t k = 0; k < midx.size(); ++k) {
      for (const auto& [rank, g] : groups) {
        const SampleStats s = Describe(g.values[k]);
        std::vector<std::string> cells = g.key;
        cells.push_back(o.measures[k]);
        cells.push_back(std::to_string(s.n));
        for (double v : {s.mean, s.sd, s.low(), s.high()}) cells.push_back(CsvNumber(v));
        if (o.baseline) {
          const SampleStats d = Describe(g.diffs[k]);
          cells.push_back(std::to_string(d.n));
          for (double v : {d.mean, d.sd, d.low(), d.high()}) cells.push_back(CsvNumber(v));
        }
        io::WriteCsvRow(os, cells);
      }
    }
    return os.str();
  }

  std::string seeds;
  for (std::size_t k = 0; k < design.seeds.size() && k < 8; ++k)
    seeds += (k ? ", " : "") + std::to_string(design.seeds[k]);
  if (design.seeds.size() > 8) seeds += ", ...";
  os << "# Study " << design.name << "\n\n"
     << rows.size() << " of " << design.case_count << " cases stored (" << ok << " ok, " << failed
     << " failed); " << design.seeds.size() << " seeds (" << design.rng << "): " << seeds
     << "; pmbc " << design.pmbc_version;
  if (!revisions.empty())
    os << ", code " << (revisions.size() == 1 ? "revision " : "revisions ")
       << RevisionsText(revisions);
  os << ".\n\n"
     << "Per group: n cases, mean, sample standard deviation (n - 1) and the 95 % Student t "
        "interval of the mean"
     << " over seeds; failed cases are left out.";
  if (o.baseline) {
    os << " Paired differences: each case minus the case with " << o.baseline->first << " = "
       << o.baseline->second
       << " and the same seed and other settings (common random numbers); mean, sd and 95 % t "
          "interval of the"
       << " differences over the pairs.";
  }
  os << "\n";
  for (std::size_t k = 0; k < midx.size(); ++k) {
    const scenario::Measure& m = scenario::Measures()[midx[k]];
    os << "\n## " << m.name << (m.unit == "-" ? "" : " [" + m.unit + "]") << "\n\n|";
    for (const std::string& b : o.by) os << " " << b << " |";
    os << " n | mean | sd | 95 % interval |";
    if (o.baseline)
      os << " pairs | diff vs " << o.baseline->second << " | sd of diff | 95 % interval of diff |";
    os << "\n|";
    for (std::size_t c = 0; c < o.by.size(); ++c) os << "---|";
    os << "---:|---:|---:|---|";
    if (o.baseline) os << "---:|---:|---:|---|";
    os << "\n";
    for (const auto& [rank, g] : groups) {
      const SampleStats s = Describe(g.values[k]);
      os << "|";
      for (const std::string& l : g.key) os << " " << l << " |";
      os << " " << s.n << " | " << MdNumber(s.mean) << " | " << MdNumber(s.sd) << " | "
         << MdInterval(s) << " |";
      if (o.baseline) {
        const bool is_base =
            g.key[static_cast<std::size_t>(std::find(o.by.begin(), o.by.end(), o.baseline->first) -
                                           o.by.begin())] == o.baseline->second;
        const SampleStats d = Describe(g.diffs[k]);
        if (is_base) {
          os << " " << d.n << " | baseline | | |";
        } else {
          os << " " << d.n << " | " << MdSigned(d.mean) << " | " << MdNumber(d.sd) << " | "
             << (std::isfinite(d.half_width) ? MdSigned(d.low()) + " to " + MdSigned(d.high())
                                             : "-")
             << " |";
        }
      }
      os << "\n";
    }
  }
  return os.str();
}

}  // namespace pmbc::batch
