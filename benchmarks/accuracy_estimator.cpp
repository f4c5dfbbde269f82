// Accuracy studies of the Ceres estimator (no timing; see bm_estimator for that).
//
//   build/benchmarks/accuracy_estimator agreement OUT.csv
//     Every AdaptPar call of the step scenario, base case, seeds 137 747 274 3117 (thesis
//     estimator driving the loop): AdaptPar's result and Ceres's on the same data, the
//     inverted residual, and S at each. One CSV row per call; a summary by phase of the
//     scenario and by D_2/D_3 (how much the effluent dominates) on stdout.
//
//   build/benchmarks/accuracy_estimator standard-errors OUT.csv
//     Standard errors against the spread of 400 fits to readings with Gaussian noise of the
//     filtered readings' sd (0.0785584), at three operating points, for the pH residual
//     (raw covariance) and the inverted residual (scaled by the residual variance).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "control/closed_loop.hpp"
#include "estimation/estimator_ceres.hpp"
#include "estimation/estimator_thesis.hpp"
#include "model/random.hpp"
#include "model/water.hpp"

namespace {

using namespace pmbc;

int Agreement(const std::string& path) {
  std::ofstream csv(path);
  csv << "seed,time_s,ph_in,ph_mid,ph_out,d2_over_d3,adaptpar_converged,adaptpar_clamped,"
         "af_thesis,dgf_thesis,af_ceres,dgf_ceres,ceres_status,cost_at_thesis,cost_at_ceres\n";
  csv.precision(17);
  struct Max {
    int n = 0;
    double daf = 0.0, ddgf = 0.0;
    int ceres_not_worse = 0;
  };
  std::map<std::string, Max> by_phase;
  std::map<int, Max> by_ratio;
  for (std::int64_t seed : {137, 747, 274, 3117}) {
    model::QBasicRandom rng(static_cast<double>(seed));
    estimation::FictitiousAcid previous = control::ClosedLoopOptions{}.controller.initial_acid;
    control::RunClosedLoop({}, rng, [&](const control::PassRecord& r) {
      if (r.adapted) {
        const estimation::EstimationData d{.ph = r.ph_filtered,
                                           .base = {0.0, r.e_mid_est, r.e_out_est},
                                           .influent_temperature_k = r.influent.temperature_k,
                                           .effluent_temperature_k = r.t_out_k,
                                           .wastewater_flow_lpm = r.wastewater_flow_filt_lpm,
                                           .base_flow_lpm = r.base_flow_filt_lpm,
                                           .split = r.split};
        const auto t = estimation::AdaptPar(previous, d);
        estimation::EstimatorOptions o;
        o.weights = estimation::ThesisEstimatorOptions{}.weights;
        const auto c = estimation::Estimate(d, o, previous);
        estimation::EstimatorOptions eval = o;
        eval.start = estimation::StartKind::kGiven;
        eval.max_iterations = 0;
        const double cost_thesis = estimation::Estimate(d, eval, t.acid).initial_cost;
        const double temp = 0.5 * (d.influent_temperature_k + d.effluent_temperature_k);
        const double kw = model::WaterIonProduct(temp);
        std::array<double, 3> dj{};
        for (std::size_t j = 0; j < 3; ++j) {
          const double h = std::pow(10.0, -d.ph[j]);
          dj[j] = 1.0 / (h * (h - kw / h + d.base[j]));
        }
        const double ratio = dj[1] / dj[2];
        csv << seed << ',' << r.time_s << ',' << d.ph[0] << ',' << d.ph[1] << ',' << d.ph[2] << ','
            << ratio << ',' << t.converged << ',' << t.exgrt_clamped << ',' << t.acid.af << ','
            << t.acid.dgf << ',' << c.acid.af << ',' << c.acid.dgf << ','
            << estimation::ToString(c.status) << ',' << cost_thesis << ',' << c.cost << '\n';
        if (t.converged && !t.exgrt_clamped && c.usable()) {
          const std::string phase = r.time_s < 400.0    ? "1: t < 400 s"
                                    : r.time_s < 1200.0 ? "2: 400-1200 s"
                                                        : "3: t >= 1200 s";
          const int bin = static_cast<int>(std::floor(std::log10(std::abs(ratio))));
          for (Max* m : {&by_phase[phase], &by_ratio[bin]}) {
            ++m->n;
            m->daf = std::max(m->daf, std::abs(c.acid.af - t.acid.af) / t.acid.af);
            m->ddgf = std::max(m->ddgf, std::abs(c.acid.dgf - t.acid.dgf));
            if (c.cost <= cost_thesis) ++m->ceres_not_worse;
          }
        }
      }
      previous = {.af = r.af_fict, .dgf = r.dg_fict};
    });
  }
  std::cout << "Ceres (inverted residual) vs AdaptPar, calls where both converged "
               "(AdaptPar not clamped):\n";
  for (const auto& [phase, m] : by_phase) {
    std::cout << "  phase " << phase << ": n " << m.n << ", max |dAf|/Af " << m.daf
              << ", max |ddGf| " << m.ddgf << " cal/mol, Ceres's S <= AdaptPar's in "
              << m.ceres_not_worse << "\n";
  }
  for (const auto& [bin, m] : by_ratio) {
    std::cout << "  D2/D3 in [1e" << bin << ", 1e" << bin + 1 << "): n " << m.n << ", max |dAf|/Af "
              << m.daf << ", max |ddGf| " << m.ddgf << " cal/mol\n";
  }
  return 0;
}

// Box-Muller over PCG64, fixed seed.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : rng_(seed) {}
  double Next() {
    double u1 = 0.0;
    while (u1 <= 0.0) u1 = rng_.Uniform();
    const double u2 = rng_.Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  model::Pcg64Random rng_;
};

estimation::EstimationData Consistent(const estimation::FictitiousAcid& truth, double bf_lpm) {
  estimation::EstimationData d;
  d.base_flow_lpm = bf_lpm;
  const auto dil = estimation::DilutedAf(truth.af, 2.0, bf_lpm, 0.6);
  d.base = {0.0, 0.1 * 0.6 * bf_lpm / (2.0 + 0.6 * bf_lpm), 0.1 * bf_lpm / (2.0 + bf_lpm)};
  for (std::size_t j = 0; j < 3; ++j) {
    d.ph[j] = estimation::ModelPh({.af = dil[j], .dgf = truth.dgf}, d.base[j], 298.0);
  }
  return d;
}

int StandardErrors(const std::string& path) {
  std::ofstream csv(path);
  csv << "residual,covariance,af_true,dgf_true,bf_lpm,ph_out,fits_used,se_af_at_truth,"
         "se_dgf_at_truth,rms_se_af,rms_se_dgf,mc_sd_af,mc_sd_dgf\n";
  csv.precision(10);
  struct Point {
    estimation::FictitiousAcid truth;
    double bf;
  };
  const Point points[] = {{{.af = 0.048, .dgf = 5300.0}, 0.9},
                          {{.af = 0.0555, .dgf = 4750.0}, 1.11},
                          {{.af = 0.03, .dgf = 7000.0}, 0.6}};
  constexpr int kFits = 400;
  for (const Point& p : points) {
    for (auto residual :
         {estimation::ResidualKind::kPh, estimation::ResidualKind::kInvertedEquilibrium}) {
      estimation::EstimatorOptions o;
      o.residual = residual;
      o.covariance_scaling = residual == estimation::ResidualKind::kPh
                                 ? estimation::CovarianceScaling::kRaw
                                 : estimation::CovarianceScaling::kResidualVariance;
      const auto d0 = Consistent(p.truth, p.bf);
      const auto at_truth = estimation::EstimateCovariance(d0, o, p.truth);
      Gaussian noise(20240607);
      std::vector<double> af, dgf;
      double var_af = 0.0, var_dgf = 0.0;
      for (int k = 0; k < kFits; ++k) {
        auto d = d0;
        for (double& ph : d.ph) ph += o.ph_sd * noise.Next();
        const auto r = estimation::Estimate(d, o);
        if (!r.usable() || !r.covariance.computed) continue;
        af.push_back(r.acid.af);
        dgf.push_back(r.acid.dgf);
        var_af += r.covariance.covariance(0, 0);
        var_dgf += r.covariance.covariance(1, 1);
      }
      const auto sd = [](const std::vector<double>& v) {
        double m = 0.0;
        for (double x : v) m += x;
        m /= static_cast<double>(v.size());
        double ss = 0.0;
        for (double x : v) ss += (x - m) * (x - m);
        return std::sqrt(ss / static_cast<double>(v.size() - 1));
      };
      const double n = static_cast<double>(af.size());
      csv << estimation::ToString(residual) << ',' << estimation::ToString(o.covariance_scaling)
          << ',' << p.truth.af << ',' << p.truth.dgf << ',' << p.bf << ',' << d0.ph[2] << ','
          << af.size() << ',' << at_truth.af_standard_error << ',' << at_truth.dgf_standard_error
          << ',' << std::sqrt(var_af / n) << ',' << std::sqrt(var_dgf / n) << ',' << sd(af) << ','
          << sd(dgf) << '\n';
      std::cout << estimation::ToString(residual) << " ("
                << estimation::ToString(o.covariance_scaling) << "), effluent pH " << d0.ph[2]
                << ": SE at truth / MC sd: Af " << at_truth.af_standard_error / sd(af) << ", dGf "
                << at_truth.dgf_standard_error / sd(dgf) << "; rms reported SE / MC sd: Af "
                << std::sqrt(var_af / n) / sd(af) << ", dGf " << std::sqrt(var_dgf / n) / sd(dgf)
                << " (" << af.size() << " fits)\n";
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string study = argc > 1 ? argv[1] : "";
  const std::string out = argc > 2 ? argv[2] : "/dev/null";
  if (study == "agreement") return Agreement(out);
  if (study == "standard-errors") return StandardErrors(out);
  std::cerr << "usage: accuracy_estimator agreement|standard-errors [OUT.csv]\n";
  return 2;
}
