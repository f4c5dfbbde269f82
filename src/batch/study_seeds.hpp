// The seeds of a study: seeds derived from {count, master} (SplitMix64, Steele, Lea and Flood
// 2014), the RANDOMIZE state a qbasic seed gives, and the FNV-1a 64 hash of case ids.
// [docs/batch.md; SPEC 1.6]
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "model/random.hpp"

namespace pmbc::batch {

//! Seeds for {count, master}: pcg64: the (i+1)-th output of SplitMix64 seeded with master,
//! shifted right by 11 bits (so it fits a scenario's seed, below 2^53); qbasic: the same
//! outputs modulo 1000000, skipping any whose RANDOMIZE state an earlier seed already has.
std::vector<std::int64_t> DerivedSeeds(model::RandomKind kind, std::uint64_t master, int count);

//! The (i+1)-th output of SplitMix64 (Steele, Lea and Flood 2014) seeded with `master`.
std::uint64_t SplitMix64(std::uint64_t master, std::uint64_t i);

//! The state RANDOMIZE `seed` gives the QuickBASIC stream: two seeds with one state draw
//! the same numbers. [SPEC 1.6]
std::uint32_t QBasicState(std::int64_t seed);

//! FNV-1a 64 of `text`, as 16 lowercase hex digits.
std::string Fnv1a64Hex(std::string_view text);

}  // namespace pmbc::batch
