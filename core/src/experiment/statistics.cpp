#include "labecop/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace labecop {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The continued fraction of the incomplete beta function, evaluated by the
// modified Lentz method (Press et al., Numerical Recipes, 3rd ed., §6.4).
double beta_continued_fraction(double a, double b, double x) {
  constexpr int kMaxTerms = 1000;
  constexpr double kEpsilon = 1e-16;
  constexpr double kTiny = 1e-300;
  auto guarded = [](double v) { return std::fabs(v) < kTiny ? kTiny : v; };
  double c = 1.0;
  double d = 1.0 / guarded(1.0 - (a + b) * x / (a + 1.0));
  double h = d;
  for (int m = 1; m <= kMaxTerms; ++m) {
    const double dm = static_cast<double>(m);
    const double even = dm * (b - dm) * x / ((a + 2.0 * dm - 1.0) * (a + 2.0 * dm));
    d = 1.0 / guarded(1.0 + even * d);
    c = guarded(1.0 + even / c);
    h *= d * c;
    const double odd = -(a + dm) * (a + b + dm) * x / ((a + 2.0 * dm) * (a + 2.0 * dm + 1.0));
    d = 1.0 / guarded(1.0 + odd * d);
    c = guarded(1.0 + odd / c);
    const double step = d * c;
    h *= step;
    if (std::fabs(step - 1.0) < kEpsilon) break;
  }
  return h;
}

// I_x(a, b), the regularized incomplete beta function.
double regularized_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  // The fraction converges fast below the mean of the beta distribution; above
  // it, the symmetry I_x(a, b) = 1 - I_{1-x}(b, a) is used.
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b;
}

}  // namespace

double mean_of(std::span<const double> values) {
  if (values.empty()) return kNaN;
  double total = 0.0;
  for (double x : values) total += x;
  return total / static_cast<double>(values.size());
}

double median_of(std::span<const double> values) {
  if (values.empty()) return kNaN;
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  const std::size_t mid = v.size() / 2;
  return v.size() % 2 ? v[mid] : 0.5 * (v[mid - 1] + v[mid]);
}

double student_t_upper_tail(double t, double dof) {
  if (!(dof > 0.0) || std::isnan(t)) return kNaN;
  const double half = 0.5 * regularized_beta(0.5 * dof, 0.5, dof / (dof + t * t));
  return t >= 0.0 ? half : 1.0 - half;
}

double student_t_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0) || !(dof > 0.0)) return kNaN;
  if (p == 0.5) return 0.0;
  // The upper tail probability q is searched for directly, so quantiles far
  // in the tails keep their relative precision.
  const double q = std::min(p, 1.0 - p);
  double lo = 0.0;
  double hi = 1.0;
  while (student_t_upper_tail(hi, dof) > q) {
    lo = hi;
    hi *= 2.0;
    if (!std::isfinite(hi)) return p < 0.5 ? -hi : hi;
  }
  for (int i = 0; i < 2000; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;  // adjacent doubles: as precise as it gets
    (student_t_upper_tail(mid, dof) > q ? lo : hi) = mid;
  }
  const double t = 0.5 * (lo + hi);
  return p < 0.5 ? -t : t;
}

SampleStats sample_stats(std::span<const double> values) {
  SampleStats s;
  s.n = values.size();
  s.mean = mean_of(values);
  if (s.n < 2) {
    s.std = s.ci95 = s.se = kNaN;
    return s;
  }
  double sq = 0.0;
  for (double x : values) sq += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(sq / static_cast<double>(s.n - 1));
  s.se = s.std / std::sqrt(static_cast<double>(s.n));
  s.ci95 = student_t_quantile(0.975, static_cast<double>(s.n - 1)) * s.se;
  return s;
}

}  // namespace labecop
