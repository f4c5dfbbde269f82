#include "model/random.hpp"

#include <bit>
#include <cmath>

namespace pmbc::model {

void QBasicRandom::Randomize(double seed) {
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(seed);
  std::uint32_t m = static_cast<std::uint32_t>(bits >> 32);
  m ^= m >> 16;
  state_ = ((m & 0xFFFFu) << 8) | (state_ & 0xFFu);
}

double QBasicRandom::Uniform() {
  constexpr std::uint64_t kMultiplier = 16598013;
  constexpr std::uint64_t kIncrement = 12820163;
  state_ = static_cast<std::uint32_t>((state_ * kMultiplier + kIncrement) & 0xFFFFFFu);
  // s / 2^24 is exact in single precision, so the single RND returns equals this double.
  return static_cast<double>(state_) / 16777216.0;
}

namespace {
constexpr Uint128 kPcgMultiplier =
    (static_cast<Uint128>(0x2360ED051FC65DA4ull) << 64) | 0x4385DF649FCCF645ull;
}  // namespace

Pcg64Random::Pcg64Random(std::uint64_t seed, std::uint64_t stream) {
  // pcg_setseq_128_srandom_r: state = 0, inc = 2 stream + 1; step; state += seed; step.
  increment_ = (static_cast<Uint128>(stream) << 1) | 1u;
  state_ = 0;
  NextU64();
  state_ += seed;
  NextU64();
}

std::uint64_t Pcg64Random::NextU64() {
  state_ = state_ * kPcgMultiplier + increment_;
  const std::uint64_t hi = static_cast<std::uint64_t>(state_ >> 64);
  const std::uint64_t lo = static_cast<std::uint64_t>(state_);
  const unsigned rot = static_cast<unsigned>(state_ >> 122);
  return std::rotr(hi ^ lo, static_cast<int>(rot));
}

double Pcg64Random::Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

std::unique_ptr<RandomStream> MakeRandomStream(RandomKind kind, std::int64_t seed) {
  if (kind == RandomKind::kQBasic) {
    return std::make_unique<QBasicRandom>(static_cast<double>(seed));
  }
  return std::make_unique<Pcg64Random>(static_cast<std::uint64_t>(seed));
}

double RhinehartGaussian(double u, double sd) {
  constexpr double kSingle1002432 = static_cast<double>(1.002432f);
  // noise=sd*1.9607D0*(n-.5D0)/((n+.002432D0)*(1.002432-n))^.203D0  [PMBC.BAS GAUSS]
  return sd * 1.9607 * (u - 0.5) / std::pow((u + 0.002432) * (kSingle1002432 - u), 0.203);
}

}  // namespace pmbc::model
