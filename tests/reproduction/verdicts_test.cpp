// The page's decision rules (src/reproduction/verdicts.hpp) on cases worked by hand. Every
// expected number below is computed in the comment from the sample and the Student t table
// (two-sided 95 %: t(0.975, 1) = 12.7062, 2: 4.302653, 3: 3.182446, 4: 2.776445,
// 5: 2.570582), not from the code under test.
#include "reproduction/verdicts.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace pmbc::reproduction {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
//! The t table's values are printed to 6-7 digits.
constexpr double kTableTol = 1e-5;

//! Statistics typed in by hand (n, mean, sd, t half width of the mean).
batch::SampleStats Stats(int n, double mean, double sd, double half_width) {
  return {.n = n, .mean = mean, .sd = sd, .half_width = half_width};
}

TEST(WelchInterval, EqualSizesAndVariancesGiveTheIntegerDf) {
  // a = {1, 2, 3}: mean 2, s^2 = 1; b = {4, 5, 6}: mean 5, s^2 = 1.
  // va = vb = 1/3; df = (2/3)^2 / ((1/9)/2 + (1/9)/2) = (4/9) / (1/9) = 4;
  // half = t(0.975, 4) sqrt(2/3) = 2.776445 * 0.8164966 = 2.266958; center 5 - 2 = 3.
  const batch::SampleStats a = batch::Describe(std::vector<double>{1, 2, 3});
  const batch::SampleStats b = batch::Describe(std::vector<double>{4, 5, 6});
  const Interval w = WelchInterval(a, b);
  EXPECT_DOUBLE_EQ(w.center, 3.0);
  EXPECT_NEAR(w.df, 4.0, 1e-12);
  EXPECT_NEAR(w.half_width, 2.266958, kTableTol);
  EXPECT_NEAR(w.low(), 0.733042, kTableTol);
  EXPECT_FALSE(w.Contains(0.0));
}

TEST(WelchInterval, UnequalSizesAndVariancesUseWelchSatterthwaite) {
  // a = {0, 2}: mean 1, s^2 = 2, va = 2/2 = 1; b = {4, 8, 10, 12, 16}: mean 10, deviations
  // -6, -2, 0, 2, 6, s^2 = 80/4 = 20, vb = 20/5 = 4.
  // df = (1 + 4)^2 / (1^2/1 + 4^2/4) = 25 / 5 = 5 (the pooled df would be 5 too by chance,
  // but the pooled se would be sqrt(s_p^2 (1/2 + 1/5)) = sqrt(16.4 * 0.7) = 3.388, not
  // sqrt(5) = 2.236068); half = t(0.975, 5) sqrt(5) = 2.570582 * 2.236068 = 5.747996.
  const batch::SampleStats a = batch::Describe(std::vector<double>{0, 2});
  const batch::SampleStats b = batch::Describe(std::vector<double>{4, 8, 10, 12, 16});
  const Interval w = WelchInterval(a, b);
  EXPECT_DOUBLE_EQ(w.center, 9.0);
  EXPECT_NEAR(w.df, 5.0, 1e-12);
  EXPECT_NEAR(w.half_width, 5.747996, kTableTol);
  EXPECT_NEAR(w.high(), 14.747996, kTableTol);
}

TEST(WelchInterval, NeedsTwoRunsOnEachSide) {
  const Interval w = WelchInterval(Stats(1, 5.0, kNaN, kNaN), Stats(3, 2.0, 1.0, 2.484));
  EXPECT_DOUBLE_EQ(w.center, -3.0);
  EXPECT_TRUE(std::isnan(w.half_width));
  EXPECT_FALSE(w.Contains(-3.0));
}

TEST(PredictionInterval, OneRunFromFourIsWiderThanTheMeansInterval) {
  // {10, 12, 14, 16}: mean 13, s^2 = (9 + 1 + 1 + 9)/3 = 20/3, s = 2.581989;
  // half = t(0.975, 3) s sqrt(1 + 1/4) = 3.182446 * sqrt(20/3 * 5/4) = 3.182446 * 2.886751
  //      = 9.186930 (the mean's own interval: 3.182446 * 2.581989 / 2 = 4.108520).
  const batch::SampleStats s = batch::Describe(std::vector<double>{10, 12, 14, 16});
  const Interval p = PredictionInterval(s);
  EXPECT_DOUBLE_EQ(p.center, 13.0);
  EXPECT_DOUBLE_EQ(p.df, 3.0);
  EXPECT_NEAR(p.half_width, 9.186930, kTableTol);
  EXPECT_NEAR(p.low(), 3.813070, kTableTol);
  EXPECT_TRUE(std::isnan(PredictionInterval(Stats(1, 13.0, kNaN, kNaN)).half_width));
}

TEST(CompareLevel, OneThesisFigureAgainstThePredictionInterval) {
  // pmbc {10, 12, 14, 16}: 13 +- 9.186930 = [3.813, 22.187] (above).
  const batch::SampleStats pmbc = batch::Describe(std::vector<double>{10, 12, 14, 16});
  // 22: inside; pmbc's mean against it: 100 (13/22 - 1) = -40.909 %.
  const LevelComparison in = CompareLevel(std::vector<double>{22.0}, pmbc);
  EXPECT_EQ(in.verdict, LevelVerdict::kConsistent);
  EXPECT_NEAR(in.relative_percent, -40.909091, 1e-5);
  // 23: outside, above pmbc's mean, so pmbc is lower (100 (13/23 - 1) = -43.478 %).
  const LevelComparison out = CompareLevel(std::vector<double>{23.0}, pmbc);
  EXPECT_EQ(out.verdict, LevelVerdict::kPmbcLower);
  EXPECT_NEAR(out.relative_percent, -43.478261, 1e-5);
  // 3.5: below 3.813, so pmbc is higher. A digit the OCR lost (NaN) is left out.
  EXPECT_EQ(CompareLevel(std::vector<double>{3.5, kNaN}, pmbc).verdict, LevelVerdict::kPmbcHigher);
}

TEST(CompareLevel, SeveralThesisRunsAgainstWelchsInterval) {
  // thesis {1, 2, 3} against pmbc {4, 5, 6}: 3 +- 2.266958 excludes 0 -> pmbc higher,
  // 100 (5/2 - 1) = +150 %. Against pmbc {2, 3, 4}: 1 +- 2.266958 contains 0 -> consistent.
  const std::vector<double> thesis = {1, 2, 3};
  const LevelComparison high = CompareLevel(thesis, batch::Describe(std::vector<double>{4, 5, 6}));
  EXPECT_EQ(high.verdict, LevelVerdict::kPmbcHigher);
  EXPECT_NEAR(high.relative_percent, 150.0, 1e-9);
  EXPECT_EQ(CompareLevel(thesis, batch::Describe(std::vector<double>{2, 3, 4})).verdict,
            LevelVerdict::kConsistent);
}

TEST(CompareLevel, IsNotJudgedWithoutAThesisFigureOrWithOneRun) {
  const batch::SampleStats one = Stats(1, 5.0, kNaN, kNaN);
  EXPECT_EQ(CompareLevel(std::vector<double>{5.0}, one).verdict, LevelVerdict::kNone);
  const batch::SampleStats two = Stats(2, 5.0, 1.0, 8.98);
  EXPECT_EQ(CompareLevel(std::vector<double>{kNaN}, two).verdict, LevelVerdict::kNone);
  EXPECT_EQ(ToString(LevelVerdict::kNone), "");
  EXPECT_EQ(ToString(LevelVerdict::kPmbcHigher), "pmbc higher");
}

TEST(InBand, FivePerCentOfFiveHundredIsTwentyFive) {
  // base 500: the 5 % band is +-25, the 10 % band +-50. Intervals as mean +- half width.
  EXPECT_EQ(InBand(Stats(3, 5.0, 1.0, 15.0), 500.0, kSlightBand),
            BandPosition::kInside);  // -10..20
  EXPECT_EQ(InBand(Stats(3, 0.0, 1.0, 25.0), 500.0, kSlightBand),
            BandPosition::kInside);  // -25..25: the edges count as inside
  EXPECT_EQ(InBand(Stats(3, 25.0, 1.0, 5.0), 500.0, kSlightBand), BandPosition::kAcross);  // 20..30
  EXPECT_EQ(InBand(Stats(3, 35.0, 1.0, 5.0), 500.0, kSlightBand),
            BandPosition::kOutside);  // 30..40
  EXPECT_EQ(InBand(Stats(3, -28.0, 1.0, 2.0), 500.0, kSlightBand),
            BandPosition::kOutside);  // -30..-26
  EXPECT_EQ(InBand(Stats(3, 35.0, 1.0, 5.0), 500.0, kInconsequentialBand),
            BandPosition::kInside);  // 30..40 within +-50
  EXPECT_EQ(InBand(Stats(3, 35.0, 1.0, 5.0), -500.0, kInconsequentialBand),
            BandPosition::kInside);  // the band is of |base|
  EXPECT_EQ(InBand(Stats(1, 0.0, kNaN, kNaN), 500.0, kSlightBand), BandPosition::kUnknown);
}

TEST(ThesisClaim, WithinFivePerCentIsSlight) {
  // base 500: |change| <= 25 is slight.
  EXPECT_EQ(ThesisClaim(20.0, 500.0), Claim::kSlight);
  EXPECT_EQ(ThesisClaim(-25.0, 500.0), Claim::kSlight);
  EXPECT_EQ(ThesisClaim(30.0, 500.0), Claim::kHigher);
  EXPECT_EQ(ThesisClaim(-30.0, 500.0), Claim::kLower);
  // Table 6.4's every error: 609.6 - 586.1 = 23.5 <= 0.05 * 586.1 = 29.3.
  EXPECT_EQ(ThesisClaim(609.6 - 586.1, 586.1), Claim::kSlight);
}

TEST(JudgeTrend, DirectionFromWhereTheIntervalExcludesZero) {
  // d = {3, 4, 5}: mean 4, sd 1, half = 4.302653 / sqrt(3) = 2.484138 -> [1.516, 6.484].
  const batch::SampleStats up = batch::Describe(std::vector<double>{3, 4, 5});
  ASSERT_NEAR(up.half_width, 2.484138, kTableTol);
  EXPECT_EQ(JudgeTrend(up, Claim::kHigher, 100.0, kSlightBand), TrendVerdict::kAgrees);
  EXPECT_EQ(JudgeTrend(up, Claim::kLower, 100.0, kSlightBand), TrendVerdict::kDisagrees);
  // d = {1, 2, 3}: 2 +- 2.484138 = [-0.484, 4.484] contains 0.
  const batch::SampleStats both = batch::Describe(std::vector<double>{1, 2, 3});
  EXPECT_EQ(JudgeTrend(both, Claim::kHigher, 100.0, kSlightBand), TrendVerdict::kUnresolved);
  EXPECT_EQ(JudgeTrend(both, Claim::kLower, 100.0, kSlightBand), TrendVerdict::kUnresolved);
  // d = {-5, -4, -3}: [-6.484, -1.516] -> lower.
  const batch::SampleStats down = batch::Describe(std::vector<double>{-5, -4, -3});
  EXPECT_EQ(JudgeTrend(down, Claim::kLower, 100.0, kSlightBand), TrendVerdict::kAgrees);
}

TEST(JudgeTrend, SlightClaimsAgainstTheBand) {
  // d = {3, 4, 5}: [1.516, 6.484]. Base 200: +-10 (5 %) holds it -> agrees; base 100: +-5
  // crosses 6.484 -> unresolved; base 20: +-1 lies wholly below 1.516 -> disagrees;
  // base 100 with the 10 % band (+-10) -> agrees.
  const batch::SampleStats d = batch::Describe(std::vector<double>{3, 4, 5});
  EXPECT_EQ(JudgeTrend(d, Claim::kSlight, 200.0, kSlightBand), TrendVerdict::kAgrees);
  EXPECT_EQ(JudgeTrend(d, Claim::kSlight, 100.0, kSlightBand), TrendVerdict::kUnresolved);
  EXPECT_EQ(JudgeTrend(d, Claim::kSlight, 20.0, kSlightBand), TrendVerdict::kDisagrees);
  EXPECT_EQ(JudgeTrend(d, Claim::kSlight, 100.0, kInconsequentialBand), TrendVerdict::kAgrees);
}

TEST(JudgeTrend, IsNotJudgedFromOnePair) {
  EXPECT_EQ(JudgeTrend(Stats(1, 4.0, kNaN, kNaN), Claim::kHigher, 100.0, kSlightBand),
            TrendVerdict::kNone);
  EXPECT_EQ(ToString(TrendVerdict::kNone), "-");
  EXPECT_EQ(ToString(TrendVerdict::kUnresolved), "unresolved");
}

}  // namespace
}  // namespace pmbc::reproduction
