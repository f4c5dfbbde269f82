// Random streams passed explicitly to the plant (no hidden RANDOMIZE), and the thesis's
// Gaussian. [W89 App. C; SPEC 1.6]
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/name_table.hpp"

namespace pmbc::model {

//! A deterministic stream of uniform numbers on [0, 1) [-].
class RandomStream {
 public:
  virtual ~RandomStream() = default;
  //! The next uniform number on [0, 1) [-].
  virtual double Uniform() = 0;
};

//! QuickBASIC 4.x's RND and RANDOMIZE, exactly (as FreeBASIC's and QB64's
//! QuickBASIC-compatible runtimes document them). [SPEC 1.6]
//!   RND:        s = (s * 16598013 + 12820163) mod 2^24,  returns s / 2^24 (a single)
//!   RANDOMIZE n: m = upper 32 bits of n as an IEEE-754 double; m ^= m >> 16;
//!               s = ((m AND 0xFFFF) << 8) OR (s AND 0xFF)
//! Period 2^24; RANDOMIZE reaches only 65,536 states.
class QBasicRandom final : public RandomStream {
 public:
  //! The state of a fresh QuickBASIC run (no RANDOMIZE) [-].
  static constexpr std::uint32_t kInitialState = 327680;

  QBasicRandom() = default;
  //! RANDOMIZE (seed) applied to a fresh state.
  explicit QBasicRandom(double seed) { Randomize(seed); }

  void Randomize(double seed);
  double Uniform() override;
  std::uint32_t state() const { return state_; }

 private:
  std::uint32_t state_ = kInitialState;
};

//! 128-bit unsigned integer (a GCC and Clang extension, marked so -Wpedantic accepts it).
__extension__ typedef unsigned __int128 Uint128;

//! PCG64 (PCG XSL RR 128/64, O'Neill 2014; the generator numpy calls PCG64), with a
//! stream selector, for studies over more seeds than the QuickBASIC stream can keep
//! apart. Uniform() returns the upper 53 bits times 2^-53.
class Pcg64Random final : public RandomStream {
 public:
  explicit Pcg64Random(std::uint64_t seed, std::uint64_t stream = 0);
  std::uint64_t NextU64();
  double Uniform() override;

 private:
  Uint128 state_ = 0;
  Uint128 increment_ = 1;
};

//! Which random stream a run draws from.
enum class RandomKind { kQBasic, kPcg64 };
inline constexpr NameTable<RandomKind> kRandomNames{
    {{RandomKind::kQBasic, "qbasic"}, {RandomKind::kPcg64, "pcg64"}}};

//! Parses "qbasic" or "pcg64"; throws std::invalid_argument naming the choices.
inline RandomKind ParseRandomKind(const std::string& name) {
  return kRandomNames.Parse(name, "random stream");
}
inline std::string ToString(RandomKind kind) { return std::string(kRandomNames.Name(kind)); }

//! A stream of `kind` seeded with `seed` (RANDOMIZE seed for kQBasic).
std::unique_ptr<RandomStream> MakeRandomStream(RandomKind kind, std::int64_t seed);

//! Rhinehart's approximately Gaussian number of standard deviation sd from a uniform u on
//! (0, 1), as PMBC.BAS's GAUSS computes it. [W89 App. C]
//!   noise = sd * 1.9607 (u - 0.5) / ((u + 0.002432)(1.002432 - u))^0.203
//! The listing writes 1.002432 without a D suffix: a single-precision literal.
double RhinehartGaussian(double u, double sd);

}  // namespace pmbc::model
