// The statistics of repeated runs: every mean ± 95% interval that labecop
// reports (result summaries, tests, tools) comes from sample_stats.
#pragma once

#include <cstddef>
#include <span>

namespace labecop {

// Mean, sample standard deviation (n - 1 in the denominator), standard error
// std/√n and the 95% half-width t·std/√n of Student's t interval, t the 0.975
// quantile of t with n - 1 degrees of freedom (docs/results.md, "Intervals").
// With no value every field but n is NaN; with one, std, se and ci95 are NaN.
struct SampleStats {
  std::size_t n = 0;
  double mean = 0.0;
  double std = 0.0;
  double ci95 = 0.0;
  double se = 0.0;
};
SampleStats sample_stats(std::span<const double> values);

// The arithmetic mean, summed in order; NaN when there is no value.
double mean_of(std::span<const double> values);

// The middle value, or the mean of the two middle values; NaN when there is
// no value.
double median_of(std::span<const double> values);

// P(T > t) for Student's t with `dof` > 0 degrees of freedom, from the
// regularized incomplete beta function: 0.5·I_{ν/(ν+t²)}(ν/2, 1/2) for t ≥ 0.
double student_t_upper_tail(double t, double dof);

// The p quantile of Student's t with `dof` > 0 degrees of freedom (p in
// (0, 1)), found by bisection on student_t_upper_tail to full double
// precision; NaN for p or dof outside their ranges.
double student_t_quantile(double p, double dof);

}  // namespace labecop
