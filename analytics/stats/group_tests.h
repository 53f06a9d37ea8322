// Two-group comparison of one metric: Welch's t-test, the Mann-Whitney U test and Cohen's d.
//   Welch: t = (m1 - m2) / sqrt(s1^2/n1 + s2^2/n2), Welch-Satterthwaite degrees of freedom
//          df = (s1^2/n1 + s2^2/n2)^2 / ((s1^2/n1)^2/(n1-1) + (s2^2/n2)^2/(n2-1)), two-sided p from Student's t.
//   Mann-Whitney: U1 = R1 - n1(n1+1)/2 with mid-ranks for ties; two-sided p exact (no ties, n1 n2 <= 400)
//          or from the normal approximation with tie and continuity corrections.
//   Cohen's d: (m1 - m2) / s_pooled, s_pooled^2 = ((n1-1)s1^2 + (n2-1)s2^2) / (n1 + n2 - 2).
// Thread-safety: free functions on values; safe from any thread.
#pragma once
#include <vector>

namespace st::analytics {

struct WelchResult {
  double t = 0, df = 0, p = 1;
};
struct MannWhitneyResult {
  double u = 0;  // U of the first group
  double p = 1;
  bool exact = false;
};

// Each throws std::invalid_argument when a group has fewer than 2 values (Mann-Whitney: 1) or a value is not finite.
WelchResult WelchTTest(const std::vector<double>& a, const std::vector<double>& b);
MannWhitneyResult MannWhitneyU(const std::vector<double>& a, const std::vector<double>& b);
double CohensD(const std::vector<double>& a, const std::vector<double>& b);

// Two-sided p of Student's t with df degrees of freedom: I_{df/(df+t^2)}(df/2, 1/2).
double StudentTwoSidedP(double t, double df);
// Regularised incomplete beta I_x(a, b) by its continued fraction (Lentz).
double RegularizedIncompleteBeta(double x, double a, double b);

}  // namespace st::analytics
