// Tests of the ion product of water Kw(T) against Table A.1 of the thesis. [W89 App. A]
#include "model/water.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <sstream>

namespace pmbc::model {
namespace {

//! One row of Table A.1: temperature [K] and -log10 Kw [-] (CRC, 1983). [W89 App. A]
struct TableA1Row {
  double temperature_k;
  double pkw;
};

// Table A.1 transcribed from Appendix A. The OCR's 308 K entry reads 13.6081: it is the
// CRC's 13.6801 with two digits swapped [SPEC 3], and is transcribed as 13.6801.
constexpr std::array<TableA1Row, 14> kTableA1{{
    {273.0, 14.9435},
    {278.0, 14.7338},
    {283.0, 14.5346},
    {288.0, 14.3463},
    {293.0, 14.1669},
    {297.0, 14.0000},
    {298.0, 13.9965},
    {303.0, 13.8330},
    {308.0, 13.6801},
    {313.0, 13.5348},
    {318.0, 13.3960},
    {323.0, 13.2617},
    {328.0, 13.1369},
    {333.0, 13.0171},
}};

// The thesis's "0.2 %" is the 297 K row: the fit gives 14.0298 against 14.0000 (0.21 %).
constexpr double kPkw297RelTol = 0.0025;  // 0.21 % at 297 K [W89 App. A, SPEC 3]
// Every other row is within 0.07 % (the worst, 273 K, is 0.062 %). [SPEC 3]
constexpr double kPkwOtherRelTol = 0.0007;
// Kw is formed as (10)^(-C1-C2 T-C3 T^2) while Pkw sums C1 + C2 T + C3 T^2: the two orders
// of summation differ by a few ulps of pKw ~ 14, i.e. ~1e-15 * ln(10) * 14 in Kw.
constexpr double kKwFromPkwRelTol = 1e-13;

TEST(Water, PkwWithinQuarterPercentOfTableA1) {
  double worst_rel = 0.0;
  double worst_t = 0.0;
  double worst_table = 0.0;
  double worst_fit = 0.0;
  for (const TableA1Row& row : kTableA1) {
    const double fit = Pkw(row.temperature_k);
    const double rel = std::abs(fit - row.pkw) / row.pkw;
    const double tol = row.temperature_k == 297.0 ? kPkw297RelTol : kPkwOtherRelTol;
    EXPECT_LE(rel, tol) << "T = " << row.temperature_k << " K: Pkw = " << fit
                        << ", Table A.1 = " << row.pkw;
    if (rel > worst_rel) {
      worst_rel = rel;
      worst_t = row.temperature_k;
      worst_table = row.pkw;
      worst_fit = fit;
    }
  }
  std::ostringstream os;
  os << "worst row T = " << worst_t << " K: Pkw = " << worst_fit << " vs Table A.1 " << worst_table
     << ", relative error " << 100.0 * worst_rel << " %";
  std::cout << "[Water] " << os.str() << "\n";
  RecordProperty("worst_pkw_row", os.str());
}

TEST(Water, PkwWithinSevenHundredthsPercentAwayFrom297K) {
  double worst_rel = 0.0;
  double worst_t = 0.0;
  for (const TableA1Row& row : kTableA1) {
    if (row.temperature_k == 297.0) continue;
    const double rel = std::abs(Pkw(row.temperature_k) - row.pkw) / row.pkw;
    EXPECT_LE(rel, kPkwOtherRelTol) << "T = " << row.temperature_k << " K";
    if (rel > worst_rel) {
      worst_rel = rel;
      worst_t = row.temperature_k;
    }
  }
  std::cout << "[Water] worst row other than 297 K: T = " << worst_t << " K, relative error "
            << 100.0 * worst_rel << " %\n";
}

TEST(Water, The297KRowIsTheThesisTwoTenthsPercent) {
  // The thesis's own statement: "deviates only 0.2% from tabulated data" at 297 K.
  constexpr double kThesis297Rel = 0.0021;     // 0.030 / 14.0000, as SPEC 3 gives it
  constexpr double kThesis297RelTol = 0.0001;  // the thesis rounds to one digit; SPEC to two
  const double rel = std::abs(Pkw(297.0) - 14.0) / 14.0;
  EXPECT_NEAR(rel, kThesis297Rel, kThesis297RelTol);
}

TEST(Water, WaterIonProductIsTenToMinusPkw) {
  for (double t = 263.0; t <= 353.0; t += 0.5) {
    const double expected = std::pow(10.0, -Pkw(t));
    EXPECT_NEAR(WaterIonProduct(t) / expected, 1.0, kKwFromPkwRelTol) << "T = " << t << " K";
  }
}

TEST(Water, WaterIonProductAt298KIsNearOneTimesTenToMinus14) {
  // pKw(298 K) = 13.99616 by the fit, so Kw = 1.0089e-14.
  constexpr double kKw298 = 1.00888e-14;
  constexpr double kKw298RelTol = 1e-4;  // five printed digits of kKw298
  EXPECT_NEAR(WaterIonProduct(298.0) / kKw298, 1.0, kKw298RelTol);
}

TEST(Water, CoefficientsAreTheListingValues) {
  // PMBC.BAS: c1 = 38.42818 (Appendix A's text prints 38.42828), c2, c3. [SPEC 1.7]
  const WaterCoefficients c;
  EXPECT_EQ(c.c1, 38.42818);
  EXPECT_EQ(c.c2, -0.1305219);
  EXPECT_EQ(c.c3, 0.00016287);
  // The text's C1 shifts pKw by exactly 1e-4 everywhere.
  constexpr double kShiftTol = 1e-12;  // rounding of pKw ~ 14 in double
  EXPECT_NEAR(Pkw(298.0, WaterCoefficients{.c1 = 38.42828}) - Pkw(298.0), 1e-4, kShiftTol);
}

TEST(Water, FitRangeIs273To333K) {
  EXPECT_TRUE(InsideWaterFitRange(273.0));
  EXPECT_TRUE(InsideWaterFitRange(298.0));
  EXPECT_TRUE(InsideWaterFitRange(333.0));
  EXPECT_FALSE(InsideWaterFitRange(272.9));
  EXPECT_FALSE(InsideWaterFitRange(333.1));
  EXPECT_FALSE(InsideWaterFitRange(std::nan("")));
}

TEST(Water, PkwDecreasesWithTemperatureOverTheFitRange) {
  // dpKw/dT = C2 + 2 C3 T < 0 for T < 400.7 K: water dissociates more when hot.
  for (double t = kWaterFitMinK; t < kWaterFitMaxK; t += 1.0) {
    EXPECT_GT(Pkw(t), Pkw(t + 1.0)) << "T = " << t << " K";
  }
}

}  // namespace
}  // namespace pmbc::model
