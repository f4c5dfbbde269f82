// Statistics of a report: mean, sample standard deviation and Student's t interval over
// seeds, and the Student t quantile they need.
#pragma once

#include <span>

namespace pmbc::batch {

//! The Student t distribution's CDF P(T <= t) for `df` > 0 degrees of freedom [-]:
//!   P(T <= t) = 1 - I_x(df/2, 1/2) / 2 for t >= 0, x = df / (df + t^2)
//! with I_x the regularized incomplete beta function (continued fraction, Lentz); good to
//! about 1e-12 for df up to 1e6.
double StudentTCdf(double t, double df);

//! The t with P(T <= t) = p, for 0 < p < 1 and df > 0 (bisection on StudentTCdf) [-];
//! within 1e-10 relative of the table up to df = 1e6. StudentTQuantile(0.975, 3) = 3.182446...
double StudentTQuantile(double p, double df);

//! Mean, sample sd and a two-sided t interval of a sample.
struct SampleStats {
  int n = 0;
  double mean = 0.0;        //!< NaN when n = 0
  double sd = 0.0;          //!< sample sd, divisor n - 1; NaN when n < 2
  double half_width = 0.0;  //!< t_{(1+level)/2, n-1} sd / sqrt(n); NaN when n < 2
  [[nodiscard]] double low() const { return mean - half_width; }
  [[nodiscard]] double high() const { return mean + half_width; }
};

//! The statistics of `x` with a `level` (0.95) interval for the mean.
SampleStats Describe(std::span<const double> x, double level = 0.95);

}  // namespace pmbc::batch
