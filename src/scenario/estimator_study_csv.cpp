// The CSVs of `pmbc estimator-study`: the replay's instants from a run CSV, and the tables
// of results. [docs/cli.md, docs/estimation.md]
#include "scenario/estimator_study_csv.hpp"

#include <cmath>
#include <utility>

#include "io/atomic_file.hpp"
#include "io/csv.hpp"

namespace pmbc::scenario {

using estimation::ConfigStudy;
using estimation::StudyConfig;
using estimation::StudyFit;

std::vector<estimation::ReplayInstant> ReplayInstants(const std::vector<RunCsvRow>& rows,
                                                      std::optional<double> from_s,
                                                      std::optional<double> to_s,
                                                      double base_concentration) {
  std::vector<estimation::ReplayInstant> instants;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RunCsvRow& r = rows[i];
    if (!r.adapted || (from_s && r.time_s < *from_s) || (to_s && r.time_s > *to_s)) continue;
    const RunCsvRow& b = i > 0 ? rows[i - 1] : r;
    estimation::ReplayInstant in;
    in.time_s = r.time_s;
    in.controller = ControllerData(r, b);
    in.true_ph = in.controller;
    in.true_ph.ph = r.ph_true;
    // The pass ran with the previous pass's valve output and split, and its own true AF.
    in.noise_free = estimation::NoiseFreeReadings(
        r.ph_true, r.af_lpm, b.base_flow_lpm, b.split, base_concentration, r.t_in_k, r.t_out_k);
    in.true_flows = in.noise_free;
    in.true_flows.ph = r.ph_filt;
    in.previous = {.af = b.af_fict, .dgf = b.dg_fict};
    in.after = {.af = r.af_fict, .dgf = r.dg_fict};
    instants.push_back(in);
  }
  return instants;
}

std::string ReplicateFitsCsvHeader() {
  return io::JoinCsvCells({"replicate",
                           "form",
                           "weights",
                           "ph_in",
                           "ph_mid",
                           "ph_out",
                           "status",
                           "usable",
                           "af_mol_per_l",
                           "dgf_cal_per_mol",
                           "bf_sp_lpm",
                           "af_se_reported",
                           "dgf_se_reported",
                           "bf_sp_se_reported",
                           "af_se_delta",
                           "dgf_se_delta",
                           "bf_sp_se_delta"}) +
         "\n";
}

std::string ReplicateFitCsvLine(const estimation::ReplicateFit& r, const StudyConfig& c) {
  const StudyFit& f = r.fit;
  const auto se = [](bool has, const Eigen::Matrix3d& m, int i) {
    return has ? io::NumberCell(std::sqrt(m(i, i))) : std::string();
  };
  return io::JoinCsvCells({std::to_string(r.replicate),
                           estimation::ToString(c.form),
                           estimation::WeightsLabel(c.weights),
                           io::FormatDouble(r.ph[0]),
                           io::FormatDouble(r.ph[1]),
                           io::FormatDouble(r.ph[2]),
                           estimation::ToString(f.status),
                           f.usable ? "1" : "0",
                           io::NumberCell(f.acid.af),
                           io::NumberCell(f.acid.dgf),
                           io::NumberCell(f.bf_sp_lpm),
                           se(f.has_reported, f.reported, 0),
                           se(f.has_reported, f.reported, 1),
                           se(f.has_reported, f.reported, 2),
                           se(f.has_delta, f.delta, 0),
                           se(f.has_delta, f.delta, 1),
                           se(f.has_delta, f.delta, 2)}) +
         "\n";
}

void WriteMonteCarloCsv(std::ostream& os, const estimation::MonteCarloResult& r) {
  io::WriteCsvRow(os,
                  {"form",
                   "weights",
                   "quantity",
                   "reference",
                   "reference_status",
                   "n",
                   "fits",
                   "converged",
                   "on_bound",
                   "rank_deficient",
                   "failed",
                   "mean",
                   "bias",
                   "bias_mcse",
                   "sd",
                   "sd_mcse",
                   "rmse",
                   "rmse_mcse",
                   "coverage_reported",
                   "coverage_reported_mcse",
                   "n_reported",
                   "coverage_delta",
                   "coverage_delta_mcse",
                   "n_delta",
                   "rms_se_reported",
                   "rms_se_delta"});
  for (const ConfigStudy& c : r.configs) {
    const std::vector<std::string> head = {estimation::ToString(c.config.form),
                                           estimation::WeightsLabel(c.config.weights)};
    const std::vector<std::string> counts = {std::to_string(c.fits),
                                             std::to_string(c.converged),
                                             std::to_string(c.on_bound),
                                             std::to_string(c.rank_deficient),
                                             std::to_string(c.failed)};
    const std::pair<const char*, const estimation::QuantityStudy*> qs[] = {
        {"af", &c.af}, {"dgf", &c.dgf}, {"bf_sp", &c.bf_sp}};
    for (const auto& [name, q] : qs) {
      const estimation::EstimatorAccuracy& s = q->stats;
      std::vector<std::string> row = head;
      row.push_back(name);
      row.push_back(io::NumberCell(s.reference));
      row.push_back(estimation::ToString(c.reference.status));
      row.push_back(std::to_string(s.n));
      row.insert(row.end(), counts.begin(), counts.end());
      for (double x : {s.mean,
                       s.bias,
                       s.bias_mcse,
                       s.sd,
                       s.sd_mcse,
                       s.rmse,
                       s.rmse_mcse,
                       q->coverage_reported.p,
                       q->coverage_reported.mcse}) {
        row.push_back(io::NumberCell(x));
      }
      row.push_back(std::to_string(q->coverage_reported.n));
      row.push_back(io::NumberCell(q->coverage_delta.p));
      row.push_back(io::NumberCell(q->coverage_delta.mcse));
      row.push_back(std::to_string(q->coverage_delta.n));
      row.push_back(io::NumberCell(q->rms_se_reported));
      row.push_back(io::NumberCell(q->rms_se_delta));
      io::WriteCsvRow(os, row);
    }
    std::vector<std::string> row = head;
    row.push_back("af_dgf_joint");
    row.push_back("");
    row.push_back(estimation::ToString(c.reference.status));
    row.push_back(std::to_string(c.used));
    row.insert(row.end(), counts.begin(), counts.end());
    for (int i = 0; i < 7; ++i) row.push_back("");
    row.push_back(io::NumberCell(c.joint_reported.p));
    row.push_back(io::NumberCell(c.joint_reported.mcse));
    row.push_back(std::to_string(c.joint_reported.n));
    row.push_back(io::NumberCell(c.joint_delta.p));
    row.push_back(io::NumberCell(c.joint_delta.mcse));
    row.push_back(std::to_string(c.joint_delta.n));
    row.push_back("");
    row.push_back("");
    io::WriteCsvRow(os, row);
  }
}

void WriteIdentifiabilityCsv(std::ostream& os,
                             const std::vector<estimation::IdentifiabilityCell>& cells) {
  io::WriteCsvRow(os, {"weights",          "mid_ph",          "out_ph",          "reachable",
                       "base_flow_lpm",    "split",           "ph_in",           "status",
                       "identifiable",     "af_mol_per_l",    "dgf_cal_per_mol", "af_se",
                       "dgf_se",           "corr_af_dgf",     "cond_jtj",        "af_profile_lo",
                       "af_profile_hi",    "af_profile_open", "dgf_profile_lo",  "dgf_profile_hi",
                       "dgf_profile_open", "bf_sp_lpm",       "bf_sp_se",        "true_bf_lpm",
                       "bf_sp_error_lpm",  "reason"});
  for (const auto& c : cells) {
    const estimation::Identifiability& id = c.assessment;
    const bool r = c.reachable;
    const auto open = [r](const estimation::ProfileInterval& p) {
      return r && p.ok ? std::string(p.lower_at_bound || p.upper_at_bound ? "1" : "0") : "";
    };
    io::WriteCsvRow(os,
                    {estimation::WeightsLabel(c.weights),
                     io::FormatDouble(c.mid_ph),
                     io::FormatDouble(c.out_ph),
                     r ? "1" : "0",
                     r ? io::NumberCell(c.operating_point.base_flow_lpm) : "",
                     r ? io::NumberCell(c.operating_point.split) : "",
                     r ? io::NumberCell(c.readings.ph[0]) : "",
                     r ? estimation::ToString(id.fit.status) : "",
                     r && id.identifiable ? "1" : "0",
                     r ? io::NumberCell(id.fit.acid.af) : "",
                     r ? io::NumberCell(id.fit.acid.dgf) : "",
                     io::NumberCell(c.se_af),
                     io::NumberCell(c.se_dgf),
                     io::NumberCell(id.correlation),
                     io::NumberCell(id.cond_jtj),
                     io::NumberCell(id.af.lower),
                     io::NumberCell(id.af.upper),
                     open(id.af),
                     io::NumberCell(id.dgf.lower),
                     io::NumberCell(id.dgf.upper),
                     open(id.dgf),
                     io::NumberCell(c.bf_sp_lpm),
                     io::NumberCell(c.se_bf_sp),
                     io::NumberCell(c.true_bf_lpm),
                     io::NumberCell(c.bf_sp_error_lpm),
                     io::TextCell(r ? id.reason : c.unreachable)});
  }
}

void WriteReplayCsv(std::ostream& os,
                    const std::vector<StudyConfig>& configs,
                    const std::vector<estimation::ReplayInstant>& instants,
                    const std::vector<std::vector<estimation::ReplayFit>>& fits) {
  std::vector<std::string> h = {"time_s", "form", "weights", "out_of_step_ph"};
  for (const char* k : {"controller", "true_ph", "true_flows", "noise_free"}) {
    for (const char* q : {"status", "af", "dgf", "bf_sp"}) h.push_back(std::string(k) + "_" + q);
  }
  h.insert(h.end(), {"controller_af_se", "controller_dgf_se", "run_af", "run_dgf"});
  io::WriteCsvRow(os, h);
  for (std::size_t i = 0; i < instants.size(); ++i) {
    for (std::size_t c = 0; c < configs.size(); ++c) {
      const estimation::ReplayFit& f = fits[i][c];
      std::vector<std::string> row = {io::FormatDouble(instants[i].time_s),
                                      estimation::ToString(configs[c].form),
                                      estimation::WeightsLabel(configs[c].weights),
                                      io::FormatDouble(estimation::OutOfStep(instants[i]))};
      for (const StudyFit* s : {&f.controller, &f.true_ph, &f.true_flows, &f.noise_free}) {
        row.push_back(estimation::ToString(s->status));
        row.push_back(io::NumberCell(s->acid.af));
        row.push_back(io::NumberCell(s->acid.dgf));
        row.push_back(io::NumberCell(s->bf_sp_lpm));
      }
      const bool rep = f.controller.has_reported;
      row.push_back(rep ? io::NumberCell(std::sqrt(f.controller.reported(0, 0))) : "");
      row.push_back(rep ? io::NumberCell(std::sqrt(f.controller.reported(1, 1))) : "");
      row.push_back(io::FormatDouble(instants[i].after.af));
      row.push_back(io::FormatDouble(instants[i].after.dgf));
      io::WriteCsvRow(os, row);
    }
  }
}

}  // namespace pmbc::scenario
