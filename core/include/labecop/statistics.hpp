// The statistics of repeated runs: every mean ± 95% interval that labecop
// reports (result summaries, tests, tools) comes from sample_stats.
#pragma once

#include <cstddef>
#include <span>

namespace labecop {

// Mean, sample standard deviation (n - 1 in the denominator) and the 95%
// half-width 1.96·std/√n of the normal approximation. With no value every
// field but n is NaN; with one, std and ci95 are NaN.
struct SampleStats {
  std::size_t n = 0;
  double mean = 0.0;
  double std = 0.0;
  double ci95 = 0.0;
};
SampleStats sample_stats(std::span<const double> values);

// The arithmetic mean, summed in order; NaN when there is no value.
double mean_of(std::span<const double> values);

// The middle value, or the mean of the two middle values; NaN when there is
// no value.
double median_of(std::span<const double> values);

}  // namespace labecop
