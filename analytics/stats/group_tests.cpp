#include "analytics/stats/group_tests.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "analytics/stats/summary.h"

namespace st::analytics {

namespace {

void CheckGroup(const std::vector<double>& v, std::size_t min_size, const char* name) {
  if (v.size() < min_size)
    throw std::invalid_argument(std::string("group ") + name + " needs at least " + std::to_string(min_size) +
                                " values, got " + std::to_string(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) throw std::invalid_argument(std::string("group ") + name + " value " + std::to_string(i) + " is not finite");
}

double BetaContinuedFraction(double x, double a, double b) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 500; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1) * (a + m2));
    d = 1 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1));
    d = 1 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1) < kEps) break;
  }
  return h;
}

double NormalTwoSidedP(double z) { return std::erfc(std::fabs(z) / std::sqrt(2.0)); }

}  // namespace

double RegularizedIncompleteBeta(double x, double a, double b) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * BetaContinuedFraction(x, a, b) / a;
  return 1 - front * BetaContinuedFraction(1 - x, b, a) / b;
}

double StudentTwoSidedP(double t, double df) {
  if (!std::isfinite(t)) return 0;
  return RegularizedIncompleteBeta(df / (df + t * t), df / 2, 0.5);
}

WelchResult WelchTTest(const std::vector<double>& a, const std::vector<double>& b) {
  CheckGroup(a, 2, "a");
  CheckGroup(b, 2, "b");
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  const double va = std::pow(StandardDeviation(a), 2) / na, vb = std::pow(StandardDeviation(b), 2) / nb;
  WelchResult r;
  const double diff = Mean(a) - Mean(b);
  if (va + vb == 0) {
    r.t = diff == 0 ? 0 : std::copysign(INFINITY, diff);
    r.df = na + nb - 2;
    r.p = diff == 0 ? 1 : 0;
    return r;
  }
  r.t = diff / std::sqrt(va + vb);
  r.df = (va + vb) * (va + vb) / (va * va / (na - 1) + vb * vb / (nb - 1));
  r.p = StudentTwoSidedP(r.t, r.df);
  return r;
}

MannWhitneyResult MannWhitneyU(const std::vector<double>& a, const std::vector<double>& b) {
  CheckGroup(a, 1, "a");
  CheckGroup(b, 1, "b");
  const std::size_t n1 = a.size(), n2 = b.size(), n = n1 + n2;
  std::vector<std::pair<double, int>> all;
  for (double v : a) all.emplace_back(v, 0);
  for (double v : b) all.emplace_back(v, 1);
  std::sort(all.begin(), all.end());
  double r1 = 0, tie_term = 0;
  bool ties = false;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && all[j].first == all[i].first) ++j;
    const double rank = (static_cast<double>(i + 1) + static_cast<double>(j)) / 2;  // mid-rank of i..j-1 (1-based)
    for (std::size_t k = i; k < j; ++k)
      if (all[k].second == 0) r1 += rank;
    const double t = static_cast<double>(j - i);
    if (j - i > 1) ties = true, tie_term += t * t * t - t;
    i = j;
  }
  MannWhitneyResult r;
  const double d1 = static_cast<double>(n1), d2 = static_cast<double>(n2), dn = static_cast<double>(n);
  r.u = r1 - d1 * (d1 + 1) / 2;
  const double mean_u = d1 * d2 / 2;
  if (!ties && n1 * n2 <= 400) {
    // Exact null distribution: count[m][u] = ways for m of the first group among the ranks considered.
    // f(i, j, u) = f(i - 1, j, u - j) + f(i, j - 1, u), built up over j with a table over (i, u).
    const std::size_t umax = n1 * n2;
    std::vector<std::vector<double>> f(n1 + 1, std::vector<double>(umax + 1, 0.0));
    for (std::size_t i = 0; i <= n1; ++i) f[i][0] = 1;  // j = 0
    for (std::size_t j = 1; j <= n2; ++j)
      for (std::size_t i = 1; i <= n1; ++i)
        for (std::size_t u = umax + 1; u-- > 0;) f[i][u] = (u >= j ? f[i - 1][u - j] : 0.0) + f[i][u];
    // The table above is updated in place over j; f[n1][u] now holds the counts for (n1, n2).
    const double total = std::accumulate(f[n1].begin(), f[n1].end(), 0.0);
    const double dev = std::fabs(r.u - mean_u);
    double tail = 0;
    for (std::size_t u = 0; u <= umax; ++u)
      if (std::fabs(static_cast<double>(u) - mean_u) >= dev - 1e-9) tail += f[n1][u];
    r.p = std::min(1.0, tail / total);
    r.exact = true;
    return r;
  }
  const double sigma = std::sqrt(d1 * d2 / 12 * ((dn + 1) - tie_term / (dn * (dn - 1))));
  if (sigma == 0) return r;
  const double z = (std::fabs(r.u - mean_u) - 0.5) / sigma;
  r.p = z <= 0 ? 1.0 : NormalTwoSidedP(z);
  return r;
}

double CohensD(const std::vector<double>& a, const std::vector<double>& b) {
  CheckGroup(a, 2, "a");
  CheckGroup(b, 2, "b");
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  const double pooled = std::sqrt(((na - 1) * std::pow(StandardDeviation(a), 2) + (nb - 1) * std::pow(StandardDeviation(b), 2)) / (na + nb - 2));
  const double diff = Mean(a) - Mean(b);
  if (pooled == 0) return diff == 0 ? 0 : std::copysign(INFINITY, diff);
  return diff / pooled;
}

}  // namespace st::analytics
