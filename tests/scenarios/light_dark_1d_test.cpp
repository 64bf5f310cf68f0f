#include "light_dark_1d/light_dark_1d.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace labecop;

TEST(LightDark1D, FullyObservedValuesMatchTheSpec) {
  LightDark1D m;
  EXPECT_NEAR(m.fully_observed_value(0), 100.0, 1e-12);
  EXPECT_NEAR(m.fully_observed_value(1), 94.0, 1e-12);
  EXPECT_NEAR(m.fully_observed_value(-1), 94.0, 1e-12);
  EXPECT_NEAR(m.fully_observed_value(10), 94.0, 1e-12);
  EXPECT_NEAR(m.fully_observed_value(5), 72.85, 0.005);
  EXPECT_NEAR(m.fully_observed_value(45), 59.61, 0.005);  // n = 8 via the clamp
  double mean = 0.0;
  for (int s = -30; s <= 30; ++s) mean += m.fully_observed_value(s) / 61.0;
  EXPECT_NEAR(mean, 78.44, 0.005);
  EXPECT_EQ(m.fully_observed_value(m.terminal_state()), 0.0);
}

TEST(LightDark1D, StepRewardsAndClamp) {
  LightDark1D m;
  Rng rng(1);
  double s = 0, sn = 0, o = 0;
  auto r = m.step({&s, 1}, LightDark1D::kDeclare, rng, {&sn, 1}, {&o, 1});
  EXPECT_EQ(r.reward, 100.0);
  EXPECT_TRUE(r.terminal);
  EXPECT_TRUE(m.is_terminal({&sn, 1}));
  s = 3;
  r = m.step({&s, 1}, LightDark1D::kDeclare, rng, {&sn, 1}, {&o, 1});
  EXPECT_EQ(r.reward, -100.0);
  s = 55;
  r = m.step({&s, 1}, 4, rng, {&sn, 1}, {&o, 1});
  EXPECT_EQ(sn, 60.0);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_FALSE(r.terminal);
}

TEST(LightDark1D, DensityIsANormalisedGaussian) {
  LightDark1D m;
  const double s = 13.0;  // σ = 3.0001
  double integral = 0.0;
  const double h = 1e-3;
  for (double o = s - 40; o <= s + 40; o += h) integral += std::exp(m.obs_log_density({&s, 1}, 3, {&o, 1})) * h;
  EXPECT_NEAR(integral, 1.0, 1e-6);
  const double o = 14.0, sd = 3.0001;
  EXPECT_NEAR(m.obs_log_density({&s, 1}, 3, {&o, 1}),
              -0.5 / (sd * sd) - std::log(sd) - 0.5 * std::log(2 * std::numbers::pi), 1e-12);
  // The batch form agrees with the single form.
  double states[3] = {-5, 10, 61}, out[3];
  const double obs = 9.5;
  m.obs_log_density_batch(states, 1, {&obs, 1}, out);
  for (int i = 0; i < 3; ++i)
    EXPECT_DOUBLE_EQ(out[i], m.obs_log_density({&states[i], 1}, 1, {&obs, 1}));
}

TEST(LightDark1D, InitialBeliefIsUniformOverMinus30To30) {
  LightDark1D m;
  Rng rng(5);
  int lo = 0, hi = 0;
  double s;
  for (int i = 0; i < 61000; ++i) {
    m.sample_initial_state(rng, {&s, 1});
    ASSERT_GE(s, -30);
    ASSERT_LE(s, 30);
    ASSERT_EQ(s, std::round(s));
    lo += s == -30;
    hi += s == 30;
  }
  EXPECT_NEAR(lo, 1000, 130);
  EXPECT_NEAR(hi, 1000, 130);
}
