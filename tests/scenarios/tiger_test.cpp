#include "tiger/tiger.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "labecop/scenarios.hpp"
#include "tiger_oracle.hpp"

using namespace labecop;

TEST(Tiger, RewardsDependOnTheStateBeforeTheAction) {
  EXPECT_EQ(Tiger::reward(Tiger::kTigerLeft, Tiger::kListen), -1.0);
  EXPECT_EQ(Tiger::reward(Tiger::kTigerRight, Tiger::kListen), -1.0);
  EXPECT_EQ(Tiger::reward(Tiger::kTigerLeft, Tiger::kOpenLeft), -100.0);
  EXPECT_EQ(Tiger::reward(Tiger::kTigerLeft, Tiger::kOpenRight), 10.0);
  EXPECT_EQ(Tiger::reward(Tiger::kTigerRight, Tiger::kOpenLeft), 10.0);
  EXPECT_EQ(Tiger::reward(Tiger::kTigerRight, Tiger::kOpenRight), -100.0);
  Tiger m;
  Rng rng(3);
  double s = Tiger::kTigerRight, sn = -7, o = -7;
  const StepResult r = m.step({&s, 1}, Tiger::kOpenLeft, rng, {&sn, 1}, {&o, 1});
  EXPECT_EQ(r.reward, 10.0);
  EXPECT_FALSE(r.terminal);
  EXPECT_EQ(o, Tiger::kNone);
  EXPECT_TRUE(sn == 0.0 || sn == 1.0);
}

TEST(Tiger, ListenIsEightyFivePercentAccurateAndKeepsTheState) {
  Tiger m;
  Rng rng(11);
  const int n = 40000;
  for (double s : {0.0, 1.0}) {
    int correct = 0;
    for (int i = 0; i < n; ++i) {
      double sn = -1, o = -1;
      const StepResult r = m.step({&s, 1}, Tiger::kListen, rng, {&sn, 1}, {&o, 1});
      ASSERT_EQ(sn, s);
      ASSERT_EQ(r.reward, -1.0);
      ASSERT_TRUE(o == Tiger::kHearLeft || o == Tiger::kHearRight);
      correct += (o == Tiger::kHearLeft) == (s == Tiger::kTigerLeft);
    }
    // sd of the rate = sqrt(0.85 * 0.15 / n) = 0.0018; 4 sd.
    EXPECT_NEAR(static_cast<double>(correct) / n, 0.85, 0.0072);
  }
}

TEST(Tiger, OpeningResetsTheTigerUniformly) {
  Tiger m;
  Rng rng(12);
  const int n = 40000;
  int left = 0;
  for (int i = 0; i < n; ++i) {
    double s = static_cast<double>(i % 2), sn = -1, o = 0;
    m.step({&s, 1}, 1 + i % 2, rng, {&sn, 1}, {&o, 1});
    left += sn == Tiger::kTigerLeft;
  }
  EXPECT_NEAR(static_cast<double>(left) / n, 0.5, 0.01);  // sd 0.0025
  int start_left = 0;
  for (int i = 0; i < n; ++i) {
    double s = -1;
    m.sample_initial_state(rng, {&s, 1});
    start_left += s == 0.0;
  }
  EXPECT_NEAR(static_cast<double>(start_left) / n, 0.5, 0.01);
}

TEST(Tiger, ObservationLogDensities) {
  Tiger m;
  const double left = 0, right = 1, hl = Tiger::kHearLeft, hr = Tiger::kHearRight;
  EXPECT_DOUBLE_EQ(m.obs_log_density({&left, 1}, Tiger::kListen, {&hl, 1}), std::log(0.85));
  EXPECT_DOUBLE_EQ(m.obs_log_density({&left, 1}, Tiger::kListen, {&hr, 1}), std::log(0.15));
  EXPECT_DOUBLE_EQ(m.obs_log_density({&right, 1}, Tiger::kListen, {&hr, 1}), std::log(0.85));
  EXPECT_DOUBLE_EQ(m.obs_log_density({&right, 1}, Tiger::kListen, {&hl, 1}), std::log(0.15));
  const double none = Tiger::kNone, odd = 0.5;
  EXPECT_EQ(m.obs_log_density({&left, 1}, Tiger::kListen, {&odd, 1}),
            -std::numeric_limits<double>::infinity());
  for (int a : {1, 2}) {
    EXPECT_EQ(m.obs_log_density({&left, 1}, a, {&none, 1}), 0.0);
    EXPECT_EQ(m.obs_log_density({&right, 1}, a, {&none, 1}), 0.0);
    EXPECT_FALSE(m.is_observation_informative(a));
  }
  EXPECT_TRUE(m.is_observation_informative(Tiger::kListen));
  EXPECT_FALSE(m.is_terminal({&left, 1}));
  EXPECT_FALSE(m.has(Capability::leaf_heuristic));  // none is defined (docs/scenarios.md §Tiger.1):
                                                    // solvers use random rollouts
}

TEST(Tiger, ExactOptimalValuesMatchTheSpecTable) {
  tiger_oracle::Oracle oracle(0.95);
  const std::pair<int, double> table[] = {
      {1, -1.0000},  {2, -1.9500},  {3, 2.3098},   {4, 1.7955},   {5, 2.7631},
      {6, 4.4285},   {7, 4.5843},   {8, 5.3240},   {9, 6.4236},   {10, 6.6934},
      {11, 7.4189},  {12, 8.1834},  {13, 8.5227},  {14, 9.1621},  {15, 9.7284},
      {20, 11.8796}, {50, 17.7598}, {90, 19.1643}, {100, 19.2474}};
  for (auto [h, v] : table) EXPECT_NEAR(oracle.value(0, h), v, 5e-5 + 1e-12) << "H = " << h;
  EXPECT_NEAR(oracle.value(0, 15), 9.7284247447, 1e-9);  // pomdp-solve via AI-Toolbox
  tiger_oracle::Oracle undiscounted(1.0);
  const double gamma1[] = {-1, -2, 2.72, 2.4213, 3.6092};
  for (int h = 1; h <= 5; ++h) EXPECT_NEAR(undiscounted.value(0, h), gamma1[h - 1], 5e-5 + 1e-12);
}

// Ties the model's generative step to the oracle: the oracle's optimal policy,
// played on Tiger::step, earns V*_H on average.
TEST(Tiger, OptimalPolicyOnTheModelEarnsTheExactValue) {
  Tiger m;
  tiger_oracle::Oracle oracle(0.95);
  Rng rng(2024);
  const int horizon = 5, runs = 40000;
  double sum = 0, sum_sq = 0;
  for (int run = 0; run < runs; ++run) {
    double s = 0, sn = 0, o = 0, ret = 0, discount = 1;
    m.sample_initial_state(rng, {&s, 1});
    int k = 0;
    for (int t = 0; t < horizon; ++t) {
      const int a = oracle.action(k, horizon - t);
      const StepResult r = m.step({&s, 1}, a, rng, {&sn, 1}, {&o, 1});
      ret += discount * r.reward;
      discount *= m.discount();
      k = a == Tiger::kListen ? k + (o == Tiger::kHearLeft ? 1 : -1) : 0;
      s = sn;
    }
    sum += ret;
    sum_sq += ret * ret;
  }
  const double mean = sum / runs, sd = std::sqrt(sum_sq / runs - mean * mean);
  EXPECT_NEAR(mean, 2.7631, 4 * sd / std::sqrt(runs)) << "sd " << sd;
}

TEST(Tiger, IsRegisteredWithItsParameters) {
  Registry registry;
  register_native_scenarios(registry);
  const ScenarioInfo* info = registry.find_scenario("tiger");
  ASSERT_NE(info, nullptr);
  Params p;
  p.set("max_steps", std::int64_t{7});
  const auto factory = info->make_factory(p.resolved(info->params, "tiger"));
  const auto model = factory->create();
  EXPECT_EQ(model->max_steps(), 7);
  EXPECT_EQ(model->discount(), 0.95);
  EXPECT_EQ(model->num_actions(), 3);
  EXPECT_EQ(model->action_name(0), "listen");
}
