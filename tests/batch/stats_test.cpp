// The statistics of a report: the Student t quantile against the table, and the mean, sample
// sd and 95 % t interval of a small hand-computed set.
#include "batch/stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace pmbc::batch {
namespace {

TEST(StudentT, QuantilesMatchTheTableToTenDigits) {
  // t_{0.975, df}, e.g. R's qt(0.975, df); for df = 1e6 the Cornish-Fisher series
  // z + (z^3 + z) / (4 df) + ... about z = 1.959963984540054 (exact there to 1e-17).
  const std::map<double, double> table = {{1, 12.7062047361747},
                                          {2, 4.30265272974946},
                                          {3, 3.18244630528371},
                                          {4, 2.77644510519779},
                                          {5, 2.57058183563631},
                                          {9, 2.26215716279820},
                                          {10, 2.22813885198627},
                                          {30, 2.04227245630124},
                                          {100, 1.98397151852355},
                                          {1e6, 1.959966356814107}};
  constexpr double kRelTol =
      1e-10;  // the CDF (incomplete beta) is good to about 1e-12 up to df = 1e6
  constexpr double kCdfTol = 1e-11;
  for (const auto& [df, t] : table) {
    EXPECT_NEAR(StudentTQuantile(0.975, df), t, kRelTol * t) << "df " << df;
    EXPECT_NEAR(StudentTCdf(t, df), 0.975, kCdfTol) << "df " << df;
  }
  EXPECT_EQ(StudentTCdf(0.0, 7.0), 0.5);
  EXPECT_NEAR(StudentTQuantile(0.025, 3.0), -3.18244630528371, 1e-9);
}

TEST(Describe, MeanSdAndIntervalOfASmallSet) {
  const std::vector<double> x = {1, 2, 3, 4};
  const SampleStats s = Describe(x);
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.sd, 1.2909944487358056, 1e-15);     // sqrt(5/3)
  EXPECT_NEAR(s.low(), 0.4457397432394776, 1e-12);  // 2.5 - 3.182446 sd / 2
  EXPECT_NEAR(s.high(), 4.554260256760522, 1e-12);
  const std::vector<double> one = {7};
  EXPECT_TRUE(std::isnan(Describe(one).sd));
  EXPECT_TRUE(std::isnan(Describe(one).half_width));
}

}  // namespace
}  // namespace pmbc::batch
