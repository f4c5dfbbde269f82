// The seeds of a study: SplitMix64, the seeds derived from {count, master}, the RANDOMIZE
// state of a qbasic seed, and FNV-1a 64. [docs/batch.md; SPEC 1.6]
#include "batch/study_seeds.hpp"

#include <cstdio>
#include <set>
#include <stdexcept>

namespace pmbc::batch {

std::uint32_t QBasicState(std::int64_t seed) {
  return model::QBasicRandom(static_cast<double>(seed)).state();
}

std::uint64_t SplitMix64(std::uint64_t master, std::uint64_t i) {
  std::uint64_t z = master + (i + 1) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::string Fnv1a64Hex(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<std::int64_t> DerivedSeeds(model::RandomKind kind, std::uint64_t master, int count) {
  std::vector<std::int64_t> seeds;
  std::set<std::uint64_t> seen;  // pcg64: seeds; qbasic: RANDOMIZE states
  for (std::uint64_t j = 0; static_cast<int>(seeds.size()) < count; ++j) {
    const std::int64_t s53 = static_cast<std::int64_t>(SplitMix64(master, j) >> 11);
    if (kind == model::RandomKind::kPcg64) {
      if (seen.insert(static_cast<std::uint64_t>(s53)).second) seeds.push_back(s53);
    } else {
      if (seen.size() >= 65536) {
        throw std::invalid_argument(
            "RANDOMIZE reaches only 65,536 states; ask for fewer qbasic seeds");
      }
      const std::int64_t s = s53 % 1000000;
      if (seen.insert(QBasicState(s)).second) seeds.push_back(s);
    }
  }
  return seeds;
}

}  // namespace pmbc::batch
