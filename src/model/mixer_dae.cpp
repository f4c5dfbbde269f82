#include "model/mixer_dae.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "model/units.hpp"
#include "model/water.hpp"
#include "model/weak_acid.hpp"

namespace pmbc::model {
namespace {

constexpr std::size_t kWeak = static_cast<std::size_t>(VesselComponent::kWeakAcid);
constexpr std::size_t kStrong = static_cast<std::size_t>(VesselComponent::kStrongAcid);
constexpr std::size_t kSaltIx = static_cast<std::size_t>(VesselComponent::kSalt);
constexpr std::size_t kBaseIx = static_cast<std::size_t>(VesselComponent::kBase);
constexpr std::size_t kTemp = static_cast<std::size_t>(VesselComponent::kTemperature);

// The vessel whose outflow point j measures (point 0, the influent, has none).
std::size_t VesselOfPoint(std::size_t point) { return point - 1; }

}  // namespace

MixerDae::MixerDae(const PlantParams& p,
                   IdaFormulation formulation,
                   IdaAlgebra algebra,
                   bool outlet_integral)
    : params_(p), formulation_(formulation), outlet_integral_(outlet_integral) {
  if (!(p.mixer_volume_l > 0.0) || !std::isfinite(p.mixer_volume_l)) {
    throw std::invalid_argument("MixerDae: the mixer volume must be > 0 L");
  }
  if (p.blender && (!(p.blender_volume_l > 0.0) || !std::isfinite(p.blender_volume_l))) {
    throw std::invalid_argument("MixerDae: the blender volume must be > 0 L");
  }
  vessels_ = p.blender ? 3 : 2;
  if (algebra == IdaAlgebra::kAfterwards) {
    points_ = 0;
    per_point_ = 0;
  } else {
    points_ = vessels_;  // midpoint, effluent (, blender): the influent is outside
    per_point_ = formulation == IdaFormulation::kXDelta ? 2 : 1;
  }
  size_ = differential_size() + points_ * per_point_;
}

MixerDae::Constants MixerDae::ConstantsAt(double temperature_k) const {
  const double t = temperature_k;
  const double dg = dg_cal_per_mol();
  Constants k;
  // Ka = exp(-dG / (R T)) [W89 Eq. 4.2.1];  dKa/dT = Ka dG / (R T^2)
  k.ka = DissociationConstant(dg, t);
  k.dka_dt = k.ka * dg / (kGasConstant * t * t);
  // Kw = 10^-(C1 + C2 T + C3 T^2) [W89 App. A];  dKw/dT = -ln(10) (C2 + 2 C3 T) Kw
  const WaterCoefficients w;
  // As WaterIonProduct, by exp rather than the listing's pow (to a few ulp; several times
  // cheaper, and IDA evaluates it at every residual).
  k.kw = std::exp(-kLn10 * (w.c1 + w.c2 * t + w.c3 * (t * t)));
  k.dkw_dt = -kLn10 * (w.c2 + 2.0 * w.c3 * t) * k.kw;
  return k;
}

void MixerDae::SetInputs(const MixerInputs& in) {
  const double af = in.influent.flow_lpm;
  const double bf1 = in.base_flow_1_lpm;
  const double bf2 = in.base_flow_2_lpm;
  RequireFlows(in, "MixerDae");
  if (!(in.influent.temperature_k > 0.0) || !std::isfinite(in.influent.temperature_k)) {
    throw std::invalid_argument("MixerDae: the influent temperature must be finite and > 0 K");
  }
  if (!std::isfinite(in.influent.dg_cal_per_mol)) {
    throw std::invalid_argument("MixerDae: dG [cal/mol] must be finite");
  }
  inputs_ = in;
  inputs_.influent.composition.base = 0.0;  // the influent carries no base (DataGen's basek = 0)
  const double per_volume = 1.0 / (kSecondsPerMinute * params_.mixer_volume_l);
  // k1 = (AF + BF1) / (60 V),  k2 = (AF + BF) / (60 V),  k3 = (AF + BF) / (60 Vb)  [EX Eq. 1]
  k1_ = (af + bf1) * per_volume;
  k2_ = (af + bf1 + bf2) * per_volume;
  k3_ = params_.blender ? (af + bf1 + bf2) / (kSecondsPerMinute * params_.blender_volume_l) : 0.0;
  // a1 = (AF c_in + BF1 c_b) / (60 V),  a2 = BF2 c_b / (60 V)
  const Composition& c = inputs_.influent.composition;
  const double bc = params_.base_concentration;
  const double tb = params_.base_temperature_k;
  a1_ = {af * c.weak_acid * per_volume,
         af * c.strong_acid * per_volume,
         af * c.salt * per_volume,
         bf1 * bc * per_volume,
         (af * in.influent.temperature_k + bf1 * tb) * per_volume};
  a2_ = {0.0, 0.0, 0.0, bf2 * bc * per_volume, bf2 * tb * per_volume};
  influent_constants_ = ConstantsAt(in.influent.temperature_k);
}

Composition MixerDae::PointComposition(std::size_t point, std::span<const double> y) const {
  if (point == 0) return inputs_.influent.composition;
  const std::size_t v = VesselOfPoint(point);
  return {.weak_acid = y[Index(v, VesselComponent::kWeakAcid)],
          .strong_acid = y[Index(v, VesselComponent::kStrongAcid)],
          .salt = y[Index(v, VesselComponent::kSalt)],
          .base = y[Index(v, VesselComponent::kBase)]};
}

double MixerDae::PointTemperature(std::size_t point, std::span<const double> y) const {
  if (point == 0) return inputs_.influent.temperature_k;
  return y[Index(VesselOfPoint(point), VesselComponent::kTemperature)];
}

bool MixerDae::EvaluatePoint(std::size_t point,
                             std::span<const double> y,
                             bool derivatives,
                             PointRow& row) const {
  const Composition c = PointComposition(point, y);
  const double t = PointTemperature(point, y);
  if (!(t > 0.0) || !std::isfinite(t)) return false;
  const Constants k = point == 0 ? influent_constants_ : ConstantsAt(t);
  const std::size_t a = AlgebraicIndex(point);
  const double beta = c.weak_acid, alpha = c.strong_acid, gamma = c.salt, eps = c.base;

  if (formulation_ == IdaFormulation::kXDelta) {
    const double x = y[a], delta = y[a + 1];
    if (!std::isfinite(x) || !std::isfinite(delta)) return false;
    // H = alpha + x + delta = [H+]; a state with H <= 0 is illegal (the false roots of f1, f2).
    const double h = alpha + x + delta;
    if (!(h > 0.0)) return false;
    // f1 = Ka (beta - x) - H (x + gamma),  f2 = Kw - H (delta + eps)  [IDA Eq. 4]
    row.r[0] = k.ka * (beta - x) - h * (x + gamma);
    row.r[1] = k.kw - h * (delta + eps);
    if (!derivatives) return true;
    row.d_alg[0] = {-k.ka - (x + gamma) - h, -(x + gamma)};
    row.d_alg[1] = {-(delta + eps), -(delta + eps) - h};
    row.d_vessel[0] = {};
    row.d_vessel[1] = {};
    row.d_vessel[0][kWeak] = k.ka;
    row.d_vessel[0][kStrong] = -(x + gamma);
    row.d_vessel[0][kSaltIx] = -h;
    row.d_vessel[0][kTemp] = k.dka_dt * (beta - x);
    row.d_vessel[1][kStrong] = -(delta + eps);
    row.d_vessel[1][kBaseIx] = -h;
    row.d_vessel[1][kTemp] = k.dkw_dt;
    return true;
  }

  const double p = y[a];
  if (!std::isfinite(p)) return false;
  const double h = std::exp(-kLn10 * p);  // h = 10^-p
  if (!(h > 0.0) || !std::isfinite(h)) return false;
  const double b = beta + gamma;
  const double s = k.ka + h;
  const double kw_h = k.kw / h;
  // P = h + gamma + eps,  N = alpha + Kw/h + Ka B / (Ka + h)
  const double pos = h + gamma + eps;
  const double neg = alpha + kw_h + k.ka * b / s;
  const bool log_ratio = formulation_ == IdaFormulation::kPhLogRatio;
  if (log_ratio) {
    if (!(pos > 0.0) || !(neg > 0.0)) return false;
    row.r[0] = std::log(pos / neg);  // [IDA Eq. 3]
  } else {
    row.r[0] = pos - neg;  // [IDA Eq. 2]
  }
  if (!derivatives) return true;
  // dP/dp = -ln10 h;  dN/dp = ln10 (Kw/h + h Ka B / (Ka + h)^2)
  const double s2 = s * s;
  const double dpos_dp = -kLn10 * h;
  const double dneg_dp = kLn10 * (kw_h + h * k.ka * b / s2);
  // dN/dbeta = dN/dgamma = Ka / (Ka + h);  dN/dalpha = 1;  dP/dgamma = dP/deps = 1
  // dN/dT = (dKw/dT) / h + (dKa/dT) B h / (Ka + h)^2
  const double dneg_dbeta = k.ka / s;
  const double dneg_dt = k.dkw_dt / h + k.dka_dt * b * h / s2;
  const double wp = log_ratio ? 1.0 / pos : 1.0;
  const double wn = log_ratio ? 1.0 / neg : 1.0;
  row.d_alg[0][0] = wp * dpos_dp - wn * dneg_dp;
  row.d_vessel[0][kWeak] = -wn * dneg_dbeta;
  row.d_vessel[0][kStrong] = -wn;
  row.d_vessel[0][kSaltIx] = wp - wn * dneg_dbeta;
  row.d_vessel[0][kBaseIx] = wp;
  row.d_vessel[0][kTemp] = -wn * dneg_dt;
  return true;
}

int MixerDae::Residual(double /*t*/,
                       std::span<const double> y,
                       std::span<const double> yp,
                       std::span<double> r) const {
  for (std::size_t i = 0; i < differential_size(); ++i) {
    if (!std::isfinite(y[i])) return 1;
  }
  for (std::size_t c = 0; c < kComponents; ++c) {
    const std::size_t i1 = Index(0, static_cast<VesselComponent>(c));
    const std::size_t i2 = Index(1, static_cast<VesselComponent>(c));
    // [IDA Eq. 1]
    r[i1] = yp[i1] - (a1_[c] - k1_ * y[i1]);
    r[i2] = yp[i2] - (a2_[c] + k1_ * y[i1] - k2_ * y[i2]);
    if (vessels_ == 3) {
      const std::size_t i3 = Index(2, static_cast<VesselComponent>(c));
      r[i3] = yp[i3] - (k3_ * y[i2] - k3_ * y[i3]);
    }
    if (outlet_integral_) {
      const std::size_t q = OutletIntegralIndex(static_cast<VesselComponent>(c));
      r[q] = yp[q] - y[Index(vessels_ - 1, static_cast<VesselComponent>(c))];  // Q' = c_outlet
    }
  }
  PointRow row;
  for (std::size_t j = first_point(); j < first_point() + points_; ++j) {
    if (!EvaluatePoint(j, y, false, row)) return 1;
    const std::size_t a = AlgebraicIndex(j);
    for (std::size_t m = 0; m < per_point_; ++m) r[a + m] = row.r[m];
  }
  return 0;
}

int MixerDae::Jacobian(double cj, std::span<const double> y, std::span<double> jac) const {
  const std::size_t n = size_;
  std::fill(jac.begin(), jac.begin() + static_cast<std::ptrdiff_t>(n * n), 0.0);
  auto at = [&jac, n](std::size_t i, std::size_t k) -> double& { return jac[i + k * n]; };
  // [IDA Eq. 5] balances: dF/dc' = 1 (times cj), dF/dc = k, dF/dc_upstream = -q
  for (std::size_t c = 0; c < kComponents; ++c) {
    const std::size_t i1 = Index(0, static_cast<VesselComponent>(c));
    const std::size_t i2 = Index(1, static_cast<VesselComponent>(c));
    at(i1, i1) = cj + k1_;
    at(i2, i2) = cj + k2_;
    at(i2, i1) = -k1_;
    if (vessels_ == 3) {
      const std::size_t i3 = Index(2, static_cast<VesselComponent>(c));
      at(i3, i3) = cj + k3_;
      at(i3, i2) = -k3_;
    }
    if (outlet_integral_) {
      const std::size_t q = OutletIntegralIndex(static_cast<VesselComponent>(c));
      at(q, q) = cj;
      at(q, Index(vessels_ - 1, static_cast<VesselComponent>(c))) = -1.0;
    }
  }
  PointRow row;
  for (std::size_t j = first_point(); j < first_point() + points_; ++j) {
    if (!EvaluatePoint(j, y, true, row)) return 1;
    const std::size_t a = AlgebraicIndex(j);
    for (std::size_t m = 0; m < per_point_; ++m) {
      for (std::size_t q = 0; q < per_point_; ++q) at(a + m, a + q) = row.d_alg[m][q];
      const std::size_t v = VesselOfPoint(j);
      for (std::size_t c = 0; c < kComponents; ++c) {
        at(a + m, Index(v, static_cast<VesselComponent>(c))) = row.d_vessel[m][c];
      }
    }
  }
  return 0;
}

std::vector<std::size_t> MixerDae::DiagonalBlocks() const {
  std::vector<std::size_t> blocks(differential_size(), 1);
  blocks.insert(blocks.end(), points_, per_point_);
  return blocks;
}

void MixerDae::DifferentialId(std::span<double> id) const {
  for (std::size_t i = 0; i < size_; ++i) id[i] = i < differential_size() ? 1.0 : 0.0;
}

void MixerDae::SetState(const PlantState& s, std::span<double> y) const {
  const std::array<const MixerState*, 3> vessel = {&s.mixers[0], &s.mixers[1], &s.blender};
  for (std::size_t v = 0; v < vessels_; ++v) {
    const MixerState& m = *vessel[v];
    y[Index(v, VesselComponent::kWeakAcid)] = m.composition.weak_acid;
    y[Index(v, VesselComponent::kStrongAcid)] = m.composition.strong_acid;
    y[Index(v, VesselComponent::kSalt)] = m.composition.salt;
    y[Index(v, VesselComponent::kBase)] = m.composition.base;
    y[Index(v, VesselComponent::kTemperature)] = m.temperature_k;
  }
}

PlantState MixerDae::State(std::span<const double> y) const {
  PlantState s;
  const std::array<MixerState*, 3> vessel = {&s.mixers[0], &s.mixers[1], &s.blender};
  for (std::size_t v = 0; v < vessels_; ++v) {
    vessel[v]->composition = PointComposition(v + 1, y);
    vessel[v]->temperature_k = y[Index(v, VesselComponent::kTemperature)];
  }
  return s;
}

double MixerDae::Ph(std::size_t point, std::span<const double> y) const {
  const std::size_t a = AlgebraicIndex(point);
  if (formulation_ != IdaFormulation::kXDelta) return y[a];
  const double h = PointComposition(point, y).strong_acid + y[a] + y[a + 1];
  return h > 0.0 ? -std::log10(h) : std::numeric_limits<double>::quiet_NaN();
}

void MixerDae::SetAlgebraicFromPh(std::size_t point, double ph, std::span<double> y) const {
  const std::size_t a = AlgebraicIndex(point);
  if (formulation_ != IdaFormulation::kXDelta) {
    y[a] = ph;
    return;
  }
  // x(h) = (Ka beta - h gamma) / (Ka + h),  delta = Kw/h - eps  (equilibrium.hpp)
  const Composition c = PointComposition(point, y);
  const Constants k = ConstantsAt(PointTemperature(point, y));
  const double h = std::pow(10.0, -ph);
  y[a] = (k.ka * c.weak_acid - h * c.salt) / (k.ka + h);
  y[a + 1] = k.kw / h - c.base;
}

void MixerDae::SetAlgebraic(std::size_t point,
                            const SpeciationResult& s,
                            std::span<double> y) const {
  const std::size_t a = AlgebraicIndex(point);
  if (formulation_ != IdaFormulation::kXDelta) {
    y[a] = s.ph;
  } else {
    y[a] = s.x;
    y[a + 1] = s.delta;
  }
}

void MixerDae::DifferentialSlopes(std::span<const double> y, std::span<double> yp) const {
  for (std::size_t c = 0; c < kComponents; ++c) {
    const std::size_t i1 = Index(0, static_cast<VesselComponent>(c));
    const std::size_t i2 = Index(1, static_cast<VesselComponent>(c));
    yp[i1] = a1_[c] - k1_ * y[i1];
    yp[i2] = a2_[c] + k1_ * y[i1] - k2_ * y[i2];
    if (vessels_ == 3) {
      const std::size_t i3 = Index(2, static_cast<VesselComponent>(c));
      yp[i3] = k3_ * y[i2] - k3_ * y[i3];
    }
    if (outlet_integral_) {
      yp[OutletIntegralIndex(static_cast<VesselComponent>(c))] =
          y[Index(vessels_ - 1, static_cast<VesselComponent>(c))];
    }
  }
}

int MixerDae::AlgebraicSlopes(std::span<const double> y, std::span<double> yp) const {
  PointRow row;
  for (std::size_t j = first_point(); j < first_point() + points_; ++j) {
    const std::size_t a = AlgebraicIndex(j);
    if (!EvaluatePoint(j, y, true, row)) return 1;
    const std::size_t v = VesselOfPoint(j);
    // dr/dy_a y'_a = -dr/dy_d y'_d  [IDA Eq. 6]
    std::array<double, 2> rhs{};
    for (std::size_t m = 0; m < per_point_; ++m) {
      for (std::size_t c = 0; c < kComponents; ++c) {
        rhs[m] -= row.d_vessel[m][c] * yp[Index(v, static_cast<VesselComponent>(c))];
      }
    }
    if (per_point_ == 1) {
      if (!(row.d_alg[0][0] != 0.0)) return 1;
      yp[a] = rhs[0] / row.d_alg[0][0];
    } else {
      const auto& d = row.d_alg;
      const double det = d[0][0] * d[1][1] - d[0][1] * d[1][0];
      if (!(det != 0.0) || !std::isfinite(det)) return 1;
      yp[a] = (rhs[0] * d[1][1] - d[0][1] * rhs[1]) / det;
      yp[a + 1] = (d[0][0] * rhs[1] - d[1][0] * rhs[0]) / det;
    }
  }
  return 0;
}

int MixerDae::SecondDerivatives(std::span<const double> y,
                                std::span<const double> yp,
                                std::span<double> ypp,
                                double dt_fd_s) const {
  // y''_d = d/dt (a + Q y - K y) = (Q - K) y'_d  [IDA Eq. 7]
  for (std::size_t c = 0; c < kComponents; ++c) {
    const std::size_t i1 = Index(0, static_cast<VesselComponent>(c));
    const std::size_t i2 = Index(1, static_cast<VesselComponent>(c));
    ypp[i1] = -k1_ * yp[i1];
    ypp[i2] = k1_ * yp[i1] - k2_ * yp[i2];
    if (vessels_ == 3) {
      const std::size_t i3 = Index(2, static_cast<VesselComponent>(c));
      ypp[i3] = k3_ * yp[i2] - k3_ * yp[i3];
    }
    if (outlet_integral_) {
      ypp[OutletIntegralIndex(static_cast<VesselComponent>(c))] =
          yp[Index(vessels_ - 1, static_cast<VesselComponent>(c))];
    }
  }
  if (points_ == 0) return 0;
  // y''_a ~ (y'_a(y + e y', y' + e y'') - y'_a(y, y')) / e
  std::array<double, 64> buffer{};
  if (2 * size_ > buffer.size()) return 1;
  const std::span<double> ys(buffer.data(), size_);
  const std::span<double> yps(buffer.data() + size_, size_);
  for (std::size_t i = 0; i < size_; ++i) {
    ys[i] = y[i] + dt_fd_s * yp[i];
    yps[i] = i < differential_size() ? yp[i] + dt_fd_s * ypp[i] : 0.0;
  }
  if (AlgebraicSlopes(ys, yps) != 0) return 1;
  for (std::size_t i = differential_size(); i < size_; ++i) ypp[i] = (yps[i] - yp[i]) / dt_fd_s;
  return 0;
}

}  // namespace pmbc::model
