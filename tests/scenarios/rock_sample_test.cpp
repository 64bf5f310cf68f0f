#include "rock_sample/rock_sample.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "labecop/leaf.hpp"
#include "labecop/registry.hpp"
#include "labecop/scenarios.hpp"

using namespace labecop;

namespace {

struct Stepped {
  double s[4];
  double o;
  StepResult r;
};

Stepped step(const RockSample& m, double x, double y, double mask, int a, Rng& rng) {
  Stepped out{};
  const double s[4] = {x, y, mask, 0.0};
  out.r = m.step(s, a, rng, out.s, {&out.o, 1});
  return out;
}

}  // namespace

TEST(RockSample, LayoutAndStartOf7x8MatchTheDespotCode) {
  RockSample m;
  EXPECT_EQ(m.num_actions(), 13);
  EXPECT_EQ(m.start(), std::make_pair(0, 3));
  const std::pair<int, int> rocks[8] = {{2, 0}, {0, 1}, {3, 1}, {6, 3},
                                        {2, 4}, {3, 4}, {5, 5}, {1, 6}};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(m.rock_position(i), rocks[i]);
    EXPECT_EQ(m.rock_at(rocks[i].first, rocks[i].second), i);
  }
  EXPECT_EQ(m.rock_at(0, 0), -1);
  EXPECT_EQ(m.action_name(4), "SAMPLE");
  EXPECT_EQ(m.action_name(12), "CHECK7");
}

TEST(RockSample, InitialBeliefIsRobotAtStartAndFairRocks) {
  RockSample m;
  Rng rng(3);
  double s[4];
  int good[8] = {};
  const int n = 8000;
  for (int k = 0; k < n; ++k) {
    m.sample_initial_state(rng, s);
    ASSERT_EQ(s[0], 0.0);
    ASSERT_EQ(s[1], 3.0);
    ASSERT_EQ(s[3], 0.0);
    const auto mask = static_cast<unsigned>(s[2]);
    ASSERT_LT(mask, 256u);
    for (int i = 0; i < 8; ++i) good[i] += (mask >> i) & 1u;
  }
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(good[i], n / 2, 4 * std::sqrt(n / 4.0));  // 4 sigma
}

TEST(RockSample, MovesWallsAndExit) {
  RockSample m;
  Rng rng(1);
  auto r = step(m, 0, 3, 0, RockSample::kNorth, rng);
  EXPECT_EQ(r.s[1], 4.0);
  EXPECT_EQ(r.r.reward, 0.0);
  EXPECT_EQ(r.o, RockSample::kNone);
  r = step(m, 0, 3, 0, RockSample::kWest, rng);  // into the west edge
  EXPECT_EQ(r.s[0], 0.0);
  EXPECT_EQ(r.r.reward, -100.0);
  EXPECT_FALSE(r.r.terminal);
  r = step(m, 3, 0, 0, RockSample::kSouth, rng);
  EXPECT_EQ(r.s[1], 0.0);
  EXPECT_EQ(r.r.reward, -100.0);
  r = step(m, 3, 6, 0, RockSample::kNorth, rng);
  EXPECT_EQ(r.s[1], 6.0);
  EXPECT_EQ(r.r.reward, -100.0);
  r = step(m, 5, 2, 0, RockSample::kEast, rng);
  EXPECT_EQ(r.s[0], 6.0);
  EXPECT_FALSE(r.r.terminal);
  r = step(m, 6, 2, 0, RockSample::kEast, rng);  // the exit
  EXPECT_EQ(r.r.reward, 10.0);
  EXPECT_TRUE(r.r.terminal);
  EXPECT_TRUE(m.is_terminal(r.s));
  EXPECT_EQ(r.s[0], 6.0);
}

TEST(RockSample, SampleRewardsAndTheRockTurnsBad) {
  RockSample m;
  Rng rng(1);
  const double mask = 0b1000;  // rock 3 at (6, 3) good, the others bad
  auto r = step(m, 6, 3, mask, RockSample::kSample, rng);
  EXPECT_EQ(r.r.reward, 10.0);
  EXPECT_EQ(r.s[2], 0.0);
  r = step(m, 6, 3, 0, RockSample::kSample, rng);
  EXPECT_EQ(r.r.reward, -10.0);
  r = step(m, 1, 3, mask, RockSample::kSample, rng);  // no rock here
  EXPECT_EQ(r.r.reward, -100.0);
  EXPECT_EQ(r.s[2], mask);
}

TEST(RockSample, SensorFollowsTheEfficiencyDistance) {
  RockSample m;
  // Rock 3 at (6, 3) seen from (0, 3): distance 6, η = (1 + 2^(-6/20)) / 2.
  const double eta = 0.5 * (1.0 + std::pow(2.0, -0.3));
  EXPECT_NEAR(m.efficiency(0, 3, 3), eta, 1e-15);
  EXPECT_EQ(m.efficiency(6, 3, 3), 1.0);  // on the rock: always right
  EXPECT_NEAR(m.efficiency(0, 0, 3), 0.5 * (1.0 + std::pow(2.0, -std::hypot(6.0, 3.0) / 20.0)),
              1e-15);
  Rng rng(7);
  const int n = 40000;
  int good = 0;
  for (int k = 0; k < n; ++k) {
    auto r = step(m, 0, 3, 0b1000, RockSample::kFirstCheck + 3, rng);
    EXPECT_EQ(r.r.reward, 0.0);
    good += r.o == RockSample::kGood;
  }
  EXPECT_NEAR(good / double(n), eta, 4 * std::sqrt(eta * (1 - eta) / n));
  // Exact log Z: the reading's probability under the rock's status.
  const double s_good[4] = {0, 3, 0b1000, 0}, s_bad[4] = {0, 3, 0, 0};
  const double o_good = RockSample::kGood, o_bad = RockSample::kBad, o_none = RockSample::kNone;
  const int check3 = RockSample::kFirstCheck + 3;
  EXPECT_NEAR(m.obs_log_density(s_good, check3, {&o_good, 1}), std::log(eta), 1e-15);
  EXPECT_NEAR(m.obs_log_density(s_bad, check3, {&o_good, 1}), std::log(1 - eta), 1e-15);
  EXPECT_NEAR(m.obs_log_density(s_bad, check3, {&o_bad, 1}), std::log(eta), 1e-15);
  EXPECT_EQ(m.obs_log_density(s_bad, check3, {&o_none, 1}), -INFINITY);
  EXPECT_EQ(m.obs_log_density(s_bad, RockSample::kNorth, {&o_none, 1}), 0.0);
  EXPECT_EQ(m.obs_log_density(s_bad, RockSample::kNorth, {&o_good, 1}), -INFINITY);
  EXPECT_FALSE(m.is_observation_informative(RockSample::kSample));
  EXPECT_TRUE(m.is_observation_informative(check3));
}

TEST(RockSample, BoundsAreTheMdpValueAndTheEastPolicy) {
  RockSample m;
  const double g = 0.95;
  EXPECT_NEAR(m.mdp_value(0, 3, 0), 10 * std::pow(g, 6), 1e-12);  // nothing to sample
  EXPECT_NEAR(m.mdp_value(6, 3, 0b1000), 10 + 10 * g, 1e-12);     // sample, then exit
  EXPECT_NEAR(m.mdp_value(5, 3, 0b1000), g * (10 + 10 * g), 1e-12);
  // Rock 6 at (5, 5) from (5, 3): two moves north, sample, two moves east.
  EXPECT_NEAR(m.mdp_value(5, 3, 0b1000000), g * g * 10 + std::pow(g, 4) * 10, 1e-12);
  const double s[4] = {2, 3, 0b11111111, 0};
  EXPECT_NEAR(m.particle_lower_bound(s), 10 * std::pow(g, 4), 1e-12);
  EXPECT_EQ(m.particle_lower_bound_action(), RockSample::kEast);
  const double done[4] = {6, 3, 0, 1};
  EXPECT_EQ(m.despot_upper_bound(done), 0.0);
  EXPECT_EQ(m.particle_lower_bound(done), 0.0);
  // The upper bound dominates the lower bound everywhere, with equality when
  // no rock is good (then going EAST is optimal).
  for (int x = 0; x < 7; ++x)
    for (int y = 0; y < 7; ++y)
      for (unsigned mask = 0; mask < 256; ++mask) {
        const double st[4] = {double(x), double(y), double(mask), 0};
        ASSERT_GE(m.despot_upper_bound(st), m.particle_lower_bound(st) - 1e-12);
        if (mask == 0) {
          ASSERT_NEAR(m.despot_upper_bound(st), m.east_value(x), 1e-12);
        }
      }
  // Every rock good from the start: less than 8 samples and the exit undiscounted.
  EXPECT_LT(m.mdp_value(0, 3, 255), 90.0);
  EXPECT_GT(m.mdp_value(0, 3, 255), m.mdp_value(0, 3, 0b1000));
}

TEST(RockSample, RegisteredWithSizeAndRockParameters) {
  Registry reg;
  register_native_scenarios(reg);
  const ScenarioInfo* info = reg.find_scenario("rock_sample");
  ASSERT_NE(info, nullptr);
  ModelSpec spec;
  spec.scenario = "rock_sample";
  spec.params.set("size", std::int64_t{5});
  spec.params.set("rocks", std::int64_t{7});
  auto model = reg.make_model(spec)->create();
  EXPECT_EQ(model->num_actions(), 12);
  const auto& rs = dynamic_cast<const RockSample&>(*model);
  EXPECT_EQ(rs.rock_position(6), std::make_pair(3, 4));  // the DESPOT 5x7 layout
  // A size without a published layout gets a seeded placement on distinct cells.
  spec.params.set("size", std::int64_t{6});
  spec.params.set("rocks", std::int64_t{9});
  auto general = reg.make_model(spec)->create();
  const auto& g = dynamic_cast<const RockSample&>(*general);
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < i; ++j) EXPECT_NE(g.rock_position(i), g.rock_position(j));
  EXPECT_EQ(g.start(), std::make_pair(0, 3));
}

TEST(RockSample, LegalRolloutPicksUniformlyAmongTheLegalActions) {
  RockSampleConfig c;
  c.leaf = RockSampleConfig::Leaf::legal_rollout;
  const RockSample m(c);
  EXPECT_FALSE(m.has(Capability::leaf_heuristic));
  Rng rng(5);
  auto frequencies = [&](double x, double y) {
    const double s[4] = {x, y, 255.0, 0.0};
    std::map<int, int> seen;
    for (int i = 0; i < 4000; ++i) ++seen[m.rollout_action(s, rng)];
    return seen;
  };
  // Corner (0, 0), no rock: EAST and NORTH only.
  auto corner = frequencies(0, 0);
  ASSERT_EQ(corner.size(), 2u);
  EXPECT_NEAR(corner[RockSample::kEast], 2000, 4 * std::sqrt(1000.0));
  EXPECT_NEAR(corner[RockSample::kNorth], 2000, 4 * std::sqrt(1000.0));
  // On rock 1 at (0, 1): EAST, NORTH, SOUTH and SAMPLE, never WEST or CHECK.
  auto on_rock = frequencies(0, 1);
  ASSERT_EQ(on_rock.size(), 4u);
  for (int a : {RockSample::kEast, RockSample::kNorth, RockSample::kSouth, RockSample::kSample})
    EXPECT_NEAR(on_rock[a], 1000, 4 * std::sqrt(750.0)) << a;
  // The east edge: EAST exits, so it stays legal.
  EXPECT_EQ(frequencies(6, 6).count(RockSample::kEast), 1u);

  // The leaf never pays for a wall; uniform rollouts from the same corner do.
  LeafEstimator legal(m, 90);
  const RockSample uniform_model;
  EXPECT_EQ(uniform_model.rollout_action(std::vector<double>{0, 0, 0, 0}, rng), -1);
  LeafEstimator uniform(uniform_model, 90);
  const std::vector<double> s{0, 0, 0.0, 0.0};  // every rock bad
  double legal_min = 0.0, legal_sum = 0.0, uniform_sum = 0.0;
  for (int i = 0; i < 200; ++i) {
    const double v = legal(s, RockSample::kEast, 2, rng);
    legal_min = std::min(legal_min, v);
    legal_sum += v;
    uniform_sum += uniform(s, RockSample::kEast, 2, rng);
  }
  // Without walls a step costs at most a bad sample (-10), so no rollout is
  // below -10 / (1 - γ) = -200; a single wall already costs -100.
  EXPECT_GE(legal_min, -200.0);
  EXPECT_GT(legal_sum / 200, -30.0);  // measured -10.6 (seed 5); uniform: -323
  EXPECT_LT(uniform_sum / 200, -100.0);
}
