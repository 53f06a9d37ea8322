// Welch t, Mann-Whitney U and Cohen's d against closed forms and an independent numerical integration.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "analytics/stats/group_tests.h"

namespace st::analytics {
namespace {

// Two-sided p of Student's t by Simpson integration of the density: independent of the incomplete beta.
double IntegratedStudentP(double t, double df) {
  const auto pdf = [df](double x) {
    return std::exp(std::lgamma((df + 1) / 2) - std::lgamma(df / 2)) / std::sqrt(df * std::numbers::pi) *
           std::pow(1 + x * x / df, -(df + 1) / 2);
  };
  const int n = 20000;
  const double a = 0, b = std::fabs(t), h = (b - a) / n;
  double s = pdf(a) + pdf(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * pdf(a + i * h);
  return 1 - 2 * s * h / 3;
}

TEST_CASE("Welch's t-test matches the closed form and the integrated t distribution", "[stats]") {
  const std::vector<double> a = {1, 2, 3, 4, 5}, b = {2, 4, 6, 8, 10};
  const auto r = WelchTTest(a, b);
  // means 3 and 6, variances 2.5 and 10: se^2 = 0.5 + 2, df = 2.5^2 / (0.5^2/4 + 2^2/4).
  CHECK(r.t == Approx(-3 / std::sqrt(2.5)).epsilon(1e-12));
  CHECK(r.df == Approx(6.25 / (0.0625 + 1.0)).epsilon(1e-12));
  CHECK(r.p == Approx(IntegratedStudentP(r.t, r.df)).epsilon(1e-6));
  CHECK(StudentTwoSidedP(0, 7) == Approx(1));
  CHECK(StudentTwoSidedP(12.706204736, 1) == Approx(0.05).epsilon(1e-6));  // the textbook t(0.975, 1)
  CHECK_THROWS_AS(WelchTTest({1}, b), std::invalid_argument);
  CHECK_THROWS_AS(WelchTTest({1, NAN}, b), std::invalid_argument);
}

TEST_CASE("Mann-Whitney U is exact for small untied samples and corrected for ties otherwise", "[stats]") {
  const auto separated = MannWhitneyU({1, 2, 3}, {4, 5, 6});
  CHECK(separated.u == 0);
  CHECK(separated.exact);
  CHECK(separated.p == Approx(2.0 / 20));  // 2 of the C(6,3) = 20 orderings are as extreme
  const auto mixed = MannWhitneyU({1, 3, 5, 7}, {2, 4, 6, 8});
  CHECK(mixed.u == 6);  // R1 = 16, U1 = 16 - 10
  // Ties: U by counting pairs (ties count half), p from the normal approximation with the tie correction
  // (groups of 3 at value 2 and 4 at value 3) and the continuity correction.
  const std::vector<double> a = {1, 2, 2, 3, 3, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18};
  const std::vector<double> b = {2, 3, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38};
  double pairs = 0;
  for (double x : a)
    for (double y : b) pairs += x > y ? 1.0 : x == y ? 0.5 : 0.0;
  const auto tied = MannWhitneyU(a, b);
  CHECK_FALSE(tied.exact);
  CHECK(tied.u == Approx(pairs));
  const double n1 = 21, n2 = 21, n = 42, ties = (3 * 3 * 3 - 3) + (4 * 4 * 4 - 4);
  const double sigma = std::sqrt(n1 * n2 / 12 * ((n + 1) - ties / (n * (n - 1))));
  CHECK(tied.p == Approx(std::erfc((std::fabs(pairs - n1 * n2 / 2) - 0.5) / sigma / std::sqrt(2.0))).epsilon(1e-12));
}

TEST_CASE("Cohen's d divides the mean difference by the pooled standard deviation", "[stats]") {
  CHECK(CohensD({1, 2, 3, 4, 5}, {2, 4, 6, 8, 10}) == Approx(-3 / 2.5));  // pooled variance (4*2.5 + 4*10)/8
  CHECK(CohensD({1, 1}, {1, 1}) == 0);
}

}  // namespace
}  // namespace st::analytics
