// The thesis's random stream (QuickBASIC RND and RANDOMIZE) and Rhinehart's Gaussian.
#include "model/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace pmbc::model {
namespace {

constexpr double kTwoTo24 = 16777216.0;

TEST(QBasicRandom, FreshRndGivesTheValuesOfARealQBasic) {
  QBasicRandom rng;  // [SPEC 1.6]: 11837123, 8949370, 9722709 (times 2^-24)
  EXPECT_EQ(rng.Uniform() * kTwoTo24, 11837123.0);
  EXPECT_EQ(rng.Uniform() * kTwoTo24, 8949370.0);
  EXPECT_EQ(rng.Uniform() * kTwoTo24, 9722709.0);
}

TEST(QBasicRandom, Randomize747SetsTheDocumentedState) {
  QBasicRandom rng(747.0);
  EXPECT_EQ(rng.state(), 0x188700u);
  EXPECT_EQ(rng.Uniform() * kTwoTo24, 5638595.0);
  EXPECT_EQ(rng.Uniform() * kTwoTo24, 1068410.0);
  EXPECT_EQ(rng.Uniform() * kTwoTo24, 12131925.0);
}

TEST(QBasicRandom, DifferentSeedsGiveDifferentStreams) {
  QBasicRandom a(747.0), b(137.0);
  EXPECT_NE(a.state(), b.state());
  EXPECT_NE(a.Uniform(), b.Uniform());
}

TEST(QBasicRandom, ValuesLieInTheUnitInterval) {
  QBasicRandom rng(3117.0);
  for (int i = 0; i < 100000; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(Pcg64Random, IsDeterministicPerSeedAndStream) {
  Pcg64Random a(42), b(42), c(43), d(42, 1);
  for (int i = 0; i < 10; ++i) {
    const std::uint64_t x = a.NextU64();
    EXPECT_EQ(x, b.NextU64());
    EXPECT_NE(x, c.NextU64());
    EXPECT_NE(x, d.NextU64());
  }
}

TEST(Pcg64Random, UniformHasTheMomentsOfAUniform) {
  Pcg64Random rng(747);
  constexpr int kN = 200000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / kN;
  const double var = sum2 / kN - mean * mean;
  constexpr double kMomentTol = 0.005;  // about 7 standard errors of the mean at n = 2e5
  EXPECT_NEAR(mean, 0.5, kMomentTol);
  EXPECT_NEAR(var, 1.0 / 12.0, kMomentTol);
}

TEST(RandomKind, ParsesItsNamesAndRejectsOthers) {
  EXPECT_EQ(ParseRandomKind("qbasic"), RandomKind::kQBasic);
  EXPECT_EQ(ParseRandomKind("pcg64"), RandomKind::kPcg64);
  EXPECT_THROW(ParseRandomKind("mt19937"), std::invalid_argument);
}

TEST(RhinehartGaussian, IsCentredAndHasRoughlyTheRequestedSd) {
  QBasicRandom rng(747.0);
  constexpr int kN = 200000;
  constexpr double kSd = 0.12;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double g = RhinehartGaussian(rng.Uniform(), kSd);
    sum += g;
    sum2 += g * g;
  }
  const double mean = sum / kN;
  const double sd = std::sqrt(sum2 / kN - mean * mean);
  // Rhinehart's formula approximates the normal inverse; its sd is within a few % of sd.
  constexpr double kSdRelTol = 0.05;
  EXPECT_NEAR(mean, 0.0, 0.002);
  EXPECT_NEAR(sd / kSd, 1.0, kSdRelTol);
  EXPECT_EQ(RhinehartGaussian(0.5, kSd), 0.0);
  EXPECT_LT(RhinehartGaussian(0.1, kSd), 0.0);
  EXPECT_GT(RhinehartGaussian(0.9, kSd), 0.0);
}

}  // namespace
}  // namespace pmbc::model
