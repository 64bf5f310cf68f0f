#include "labecop/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace labecop {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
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

SampleStats sample_stats(std::span<const double> values) {
  SampleStats s;
  s.n = values.size();
  s.mean = mean_of(values);
  if (s.n < 2) {
    s.std = s.ci95 = kNaN;
    return s;
  }
  double sq = 0.0;
  for (double x : values) sq += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(sq / static_cast<double>(s.n - 1));
  s.ci95 = 1.96 * s.std / std::sqrt(static_cast<double>(s.n));
  return s;
}

}  // namespace labecop
