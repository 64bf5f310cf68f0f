// Student's t quantiles against published values and closed forms, and the
// intervals sample_stats builds from them.
#include "labecop/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

using namespace labecop;

// Two-sided 95% and 99% quantiles as tabulated (R's qt, 10 significant digits).
TEST(StudentT, QuantilesMatchPublishedValues) {
  struct Known {
    double p, dof, t;
  };
  const Known known[] = {{0.975, 1, 12.70620474},   {0.975, 2, 4.302652730},
                         {0.975, 4, 2.776445105},   {0.975, 9, 2.262157163},
                         {0.975, 29, 2.045229642},  {0.975, 99, 1.984216952},
                         {0.975, 999, 1.962341461}, {0.995, 10, 3.169272673},
                         {0.95, 2, 2.919985580},    {0.9995, 3, 12.92397863}};
  for (const Known& k : known) {
    EXPECT_NEAR(student_t_quantile(k.p, k.dof), k.t, 1e-9 * k.t) << k.p << " " << k.dof;
    EXPECT_NEAR(student_t_quantile(1.0 - k.p, k.dof), -k.t, 1e-9 * k.t);
  }
}

// ν = 1 is the Cauchy distribution, ν = 2 has a closed-form quantile too.
TEST(StudentT, QuantilesMatchClosedFormsAcrossP) {
  for (double p = 0.001; p < 1.0; p += 0.0137) {
    EXPECT_NEAR(student_t_quantile(p, 1), std::tan(std::numbers::pi * (p - 0.5)),
                1e-12 * (1 + std::fabs(std::tan(std::numbers::pi * (p - 0.5)))))
        << p;
    const double two = (2 * p - 1) / std::sqrt(2 * p * (1 - p));
    EXPECT_NEAR(student_t_quantile(p, 2), two, 1e-12 * (1 + std::fabs(two))) << p;
  }
  EXPECT_EQ(student_t_quantile(0.5, 7), 0.0);
}

TEST(StudentT, TailInvertsTheQuantile) {
  for (double dof : {1.0, 3.5, 17.0, 400.0})
    for (double p : {0.6, 0.9, 0.975, 0.999999})
      EXPECT_NEAR(student_t_upper_tail(student_t_quantile(p, dof), dof), 1 - p, 1e-12 * (1 - p))
          << dof << " " << p;
  EXPECT_DOUBLE_EQ(student_t_upper_tail(0.0, 5), 0.5);
}

TEST(StudentT, OutOfRangeArgumentsAreNaN) {
  EXPECT_TRUE(std::isnan(student_t_quantile(0.0, 3)));
  EXPECT_TRUE(std::isnan(student_t_quantile(1.0, 3)));
  EXPECT_TRUE(std::isnan(student_t_quantile(0.9, 0)));
  EXPECT_TRUE(std::isnan(student_t_upper_tail(1.0, -1)));
}

TEST(SampleStats, CiIsStudentTHalfWidth) {
  const std::vector<double> v = {1.0, 2.0, 3.0, 4.0, 5.0};
  const SampleStats s = sample_stats(v);
  EXPECT_EQ(s.n, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(2.5));  // sample std (n - 1)
  EXPECT_DOUBLE_EQ(s.se, std::sqrt(2.5) / std::sqrt(5.0));
  EXPECT_NEAR(s.ci95, 2.776445105 * std::sqrt(0.5), 1e-9);
  const std::vector<double> one = {3.0};
  EXPECT_TRUE(std::isnan(sample_stats(one).ci95));
  EXPECT_TRUE(std::isnan(sample_stats(one).se));
  EXPECT_TRUE(std::isnan(sample_stats({}).mean));
}
