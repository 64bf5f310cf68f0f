#include "passage/passage.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "labecop/belief.hpp"
#include "labecop/error.hpp"
#include "labecop/scenarios.hpp"

using namespace labecop;

namespace {

constexpr double kFar = -100.0;  // an obstacle coordinate that never collides

std::vector<double> make_state(double x, double y, std::vector<double> obstacles,
                               double status = Passage::kAlive) {
  std::vector<double> s{x, y};
  s.insert(s.end(), obstacles.begin(), obstacles.end());
  s.push_back(status);
  return s;
}

// Discounted return of the open-loop lane policy (sideways to lane_x, then
// FORWARD) simulated through Model::step.
double simulate_lane_policy(const Passage& m, std::vector<double> s, double lane_x) {
  Rng rng(1);
  std::vector<double> next(s.size()), o(static_cast<std::size_t>(m.obs_dim()));
  double value = 0.0, discount = 1.0;
  for (int t = 0; t < 100; ++t) {
    const int a = s[0] < lane_x - 1e-9   ? Passage::kRight
                  : s[0] > lane_x + 1e-9 ? Passage::kLeft
                                         : Passage::kForward;
    const StepResult r = m.step(s, a, rng, next, o);
    value += discount * r.reward;
    discount *= m.discount();
    s.swap(next);
    if (r.terminal) return value;
  }
  ADD_FAILURE() << "the lane policy did not terminate";
  return value;
}

int lane_of_x(const Passage& m, double x) {
  for (int k = 0; k < m.num_lanes(); ++k)
    if (std::abs(m.lane_x(k) - x) < 1e-12) return k;
  return -1;
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

}  // namespace

TEST(Passage, DefaultsAreTheSpecValues) {
  Passage m;
  EXPECT_EQ(m.name(), "passage");
  EXPECT_EQ(m.state_dim(), 9);
  EXPECT_EQ(m.obs_dim(), 3);
  EXPECT_EQ(m.num_actions(), 4);
  EXPECT_EQ(m.action_name(0), "FORWARD");
  EXPECT_EQ(m.action_name(1), "LEFT");
  EXPECT_EQ(m.action_name(2), "RIGHT");
  EXPECT_EQ(m.action_name(3), "SCAN");
  EXPECT_THROW(m.action_name(4), Error);
  EXPECT_EQ(m.discount(), 0.95);
  EXPECT_EQ(m.max_steps(), 50);
  EXPECT_TRUE(m.has(Capability::deterministic_transitions));
  EXPECT_TRUE(m.is_observation_informative(Passage::kScan));
  for (int a : {Passage::kForward, Passage::kLeft, Passage::kRight})
    EXPECT_FALSE(m.is_observation_informative(a));
  EXPECT_DOUBLE_EQ(m.noise_sigma(1), 0.06);
  EXPECT_DOUBLE_EQ(m.noise_sigma(2), 0.18);
  EXPECT_DOUBLE_EQ(m.noise_sigma(4), 0.66);
}

TEST(Passage, RegisteredWithParameters) {
  Registry registry;
  register_native_scenarios(registry);
  const ScenarioInfo* info = registry.find_scenario("passage");
  ASSERT_NE(info, nullptr);
  ModelSpec spec;
  spec.scenario = "passage";
  auto model = registry.make_model(spec)->create();
  EXPECT_EQ(model->name(), "passage");
  EXPECT_FALSE(model->has(Capability::belief_leaf));  // default leaf: lane

  spec.params.set("leaf", std::string("lane_path_belief"));
  spec.params.set("backward_action", true);
  model = registry.make_model(spec)->create();
  ASSERT_TRUE(model->has(Capability::belief_leaf));
  EXPECT_NE(model->find<BeliefLeafFactory>()->make_belief_leaf(), nullptr);
  EXPECT_EQ(model->num_actions(), 5);

  ModelSpec bad;
  bad.scenario = "passage";
  bad.params.set("obstacle_x_min", std::vector<double>{1.0, 2.0});
  EXPECT_THROW(registry.make_model(bad), Error);
  ModelSpec inverted;
  inverted.scenario = "passage";
  inverted.params.set("obstacle_y_max", std::vector<double>{2.0, 3.5, 3.5});
  EXPECT_THROW(registry.make_model(inverted), Error);
}

TEST(Passage, InitialBeliefIsTheSpecPrior) {
  Passage m;
  Rng rng(3);
  std::vector<double> s(9);
  const double lo[3] = {1.25, 3.0, 4.75}, hi[3] = {3.25, 5.0, 6.75};
  std::array<double, 6> mean{};
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    m.sample_initial_state(rng, s);
    ASSERT_EQ(s[0], 4.0);
    ASSERT_EQ(s[1], 0.5);
    ASSERT_EQ(s[8], Passage::kAlive);
    for (int i = 0; i < 3; ++i) {
      ASSERT_GE(s[2 + 2 * i], lo[i]);
      ASSERT_LE(s[2 + 2 * i], hi[i]);
      ASSERT_GE(s[3 + 2 * i], 2.5);
      ASSERT_LE(s[3 + 2 * i], 3.5);
    }
    for (int c = 0; c < 6; ++c) mean[c] += s[2 + c] / n;
  }
  // Uniform means; std of a mean of U over width w is w / sqrt(12 n).
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mean[2 * i], 0.5 * (lo[i] + hi[i]), 4 * 2.0 / std::sqrt(12.0 * n));
    EXPECT_NEAR(mean[2 * i + 1], 3.0, 4 * 1.0 / std::sqrt(12.0 * n));
  }
}

// ---- geometry (docs/scenarios.md §Passage.3, §Passage.4) ---------------------

TEST(Passage, LatticeLanesAndBorder) {
  Passage m;
  EXPECT_EQ(m.num_lanes(), 7);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(m.lane_x(k), k + 1.0);
  EXPECT_EQ(m.num_cells(), 35);  // lanes 1..7 x rows 0.5..4.5
  for (int c = 0; c < m.num_cells(); ++c) {
    const double y = m.cell_y(c);
    EXPECT_TRUE(y == 0.5 || y == 1.5 || y == 2.5 || y == 3.5 || y == 4.5);
  }
  EXPECT_EQ(m.cell_of(4.5, 0.5), -1);
  const int left_edge = m.cell_of(1.0, 2.5), right_edge = m.cell_of(7.0, 2.5);
  ASSERT_GE(left_edge, 0);
  ASSERT_GE(right_edge, 0);
  EXPECT_EQ(m.move_target(left_edge, Passage::kLeft), Passage::kMoveToBorder);
  EXPECT_EQ(m.move_target(right_edge, Passage::kRight), Passage::kMoveToBorder);
  EXPECT_EQ(m.move_target(m.cell_of(3.0, 4.5), Passage::kForward), Passage::kMoveToGoal);
  EXPECT_EQ(m.move_target(m.cell_of(3.0, 3.5), Passage::kForward), m.cell_of(3.0, 4.5));
}

TEST(Passage, SweptBoxCollisionCases) {
  Passage m;
  auto hits = [&](double x, double y, double x2, double y2, double ox, double oy) {
    const std::vector<double> obstacles{ox, oy, kFar, kFar, kFar, kFar};
    return m.move_collides(x, y, x2, y2, obstacles);
  };
  // FORWARD (4, 1.5) -> (4, 2.5): box [3.8, 4.2] x [1.3, 2.7]; obstacle side 1.
  EXPECT_TRUE(hits(4, 1.5, 4, 2.5, 4.69, 3.0));
  EXPECT_FALSE(hits(4, 1.5, 4, 2.5, 4.71, 3.0));
  EXPECT_TRUE(hits(4, 1.5, 4, 2.5, 3.31, 3.0));
  EXPECT_FALSE(hits(4, 1.5, 4, 2.5, 3.29, 3.0));
  EXPECT_TRUE(hits(4, 1.5, 4, 2.5, 4.0, 3.19));
  EXPECT_FALSE(hits(4, 1.5, 4, 2.5, 4.0, 3.21));
  // Sideways in the band: RIGHT (3, 2.5) -> (4, 2.5).
  EXPECT_TRUE(hits(3, 2.5, 4, 2.5, 3.5, 3.19));
  EXPECT_FALSE(hits(3, 2.5, 4, 2.5, 3.5, 3.21));
  EXPECT_TRUE(hits(3, 2.5, 4, 2.5, 4.69, 2.5));
  EXPECT_FALSE(hits(3, 2.5, 4, 2.5, 4.71, 2.5));
  // Border: the swept box must stay inside [0, 8] x [0, 6].
  EXPECT_TRUE(m.move_hits_border(1, 0.5, 0, 0.5));
  EXPECT_TRUE(m.move_hits_border(7, 1.5, 8, 1.5));
  EXPECT_TRUE(m.move_hits_border(4, 0.5, 4, -0.5));
  EXPECT_FALSE(m.move_hits_border(4, 4.5, 4, 5.5));
  EXPECT_FALSE(m.move_hits_border(6, 0.5, 7, 0.5));
}

TEST(Passage, TouchingIsNotACollision) {
  // Widths that are exact in binary, so touching is exactly representable.
  PassageConfig c;
  c.robot_half_width = 0.25;
  Passage m(c);
  auto hits = [&](double ox, double oy) {
    const std::vector<double> obstacles{ox, oy, kFar, kFar, kFar, kFar};
    return m.move_collides(4, 1.5, 4, 2.5, obstacles);  // box [3.75, 4.25] x [1.25, 2.75]
  };
  EXPECT_FALSE(hits(4.75, 2.0));
  EXPECT_FALSE(hits(3.25, 2.0));
  EXPECT_FALSE(hits(4.0, 3.25));
  EXPECT_TRUE(hits(4.0, 3.2421875));
  EXPECT_TRUE(hits(4.7421875, 2.0));
}

TEST(Passage, TheWholeSweepCountsNotOnlyTheEndpoints) {
  PassageConfig c;
  c.start_x = 1.0;
  c.step_length = 2.0;
  Passage m(c);
  const std::vector<double> obstacles{2.0, 0.9, kFar, kFar, kFar, kFar};
  EXPECT_FALSE(m.move_collides(1, 0.5, 1, 0.5, obstacles));  // start box alone
  EXPECT_FALSE(m.move_collides(3, 0.5, 3, 0.5, obstacles));  // end box alone
  EXPECT_TRUE(m.move_collides(1, 0.5, 3, 0.5, obstacles));   // the sweep between them
  Rng rng(1);
  const auto s = make_state(1, 0.5, obstacles);
  std::vector<double> next(s.size()), o(3);
  const StepResult r = m.step(s, Passage::kRight, rng, next, o);
  EXPECT_EQ(r.reward, -1000.0);
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(next[8], Passage::kCollided);
}

TEST(Passage, SafeRowsBandRowsAndBorder) {
  Passage m;
  Rng rng(11);
  std::vector<double> s(9);
  // The corners of every obstacle region, and random prior samples.
  std::vector<std::vector<double>> configs;
  const double xs[3][2] = {{1.25, 3.25}, {3.0, 5.0}, {4.75, 6.75}};
  for (int mask = 0; mask < 64; ++mask) {
    std::vector<double> o(6);
    for (int i = 0; i < 3; ++i) {
      o[2 * i] = xs[i][(mask >> (2 * i)) & 1];
      o[2 * i + 1] = (mask >> (2 * i + 1)) & 1 ? 3.5 : 2.5;
    }
    configs.push_back(o);
  }
  for (int k = 0; k < 5000; ++k) {
    m.sample_initial_state(rng, s);
    configs.emplace_back(s.begin() + 2, s.begin() + 8);
  }
  bool band_collision[2] = {false, false};
  for (const auto& o : configs)
    for (int lane = 1; lane < 7; ++lane) {
      for (double row : {0.5, 1.5, 4.5}) {
        ASSERT_FALSE(m.move_collides(lane, row, lane + 1, row, o)) << "row " << row;
        ASSERT_FALSE(m.move_collides(lane + 1, row, lane, row, o)) << "row " << row;
      }
      band_collision[0] |= m.move_collides(lane, 2.5, lane + 1, 2.5, o);
      band_collision[1] |= m.move_collides(lane, 3.5, lane + 1, 3.5, o);
    }
  EXPECT_TRUE(band_collision[0]);
  EXPECT_TRUE(band_collision[1]);
  // Beyond lane 1 or 7: the border, whatever the obstacles.
  for (double row : {0.5, 1.5, 2.5, 3.5, 4.5}) {
    EXPECT_TRUE(m.move_hits_border(1, row, 0, row));
    EXPECT_TRUE(m.move_hits_border(7, row, 8, row));
  }
}

TEST(Passage, LaneBlockingRuleAndOneLaneAlwaysFree) {
  Passage m;
  Rng rng(12);
  std::vector<double> s(9), next(9), o(3);
  for (int k = 0; k < 20000; ++k) {
    m.sample_initial_state(rng, s);
    int free_lanes = 0;
    for (int lane = 1; lane <= 7; ++lane) {
      // A straight FORWARD pass through the band: (lane, 1.5) -> (lane, 4.5).
      auto t = make_state(lane, 1.5, {s.begin() + 2, s.begin() + 8});
      bool collided = false;
      for (int step = 0; step < 3 && !collided; ++step) {
        collided = m.step(t, Passage::kForward, rng, next, o).reward == -1000.0;
        t.swap(next);
      }
      bool blocked = false;
      for (int i = 0; i < 3; ++i) blocked |= std::abs(lane - s[2 + 2 * i]) < 0.7;
      ASSERT_EQ(collided, blocked) << "lane " << lane;
      free_lanes += !blocked;
    }
    ASSERT_GE(free_lanes, 1);
  }
}

TEST(Passage, LaneFreeProbabilitiesUnderThePrior) {
  Passage m;
  const double spec[7] = {0.777, 0.303, 0.341, 0.299,
                          0.342, 0.300, 0.776};  // docs/scenarios.md §Passage.4 (MC)
  const double lo[3] = {1.25, 3.0, 4.75}, hi[3] = {3.25, 5.0, 6.75};
  const int start = m.cell_of(4.0, 0.5);
  for (int k = 0; k < 7; ++k) {
    const double lane = k + 1.0;
    double exact = 1.0;
    for (int i = 0; i < 3; ++i) {
      const double overlap =
          std::max(0.0, std::min(hi[i], lane + 0.7) - std::max(lo[i], lane - 0.7));
      exact *= 1.0 - overlap / (hi[i] - lo[i]);
    }
    // The lane policy from the start succeeds iff the lane is free.
    EXPECT_NEAR(m.lane_success_probability(start, k), exact, 1e-12) << "lane " << lane;
    // The table of docs/scenarios.md §Passage.4 is a 2e5-sample Monte Carlo: 4 standard errors ≈
    // 0.0042.
    EXPECT_NEAR(exact, spec[k], 0.0042) << "lane " << lane;
  }
  // Monte Carlo through step(), fixed seed, against that table.
  Rng rng(2024);
  const int n = 100000;
  std::array<int, 7> free_count{};
  std::vector<double> s(9);
  for (int r = 0; r < n; ++r) {
    m.sample_initial_state(rng, s);
    for (int k = 0; k < 7; ++k) {
      bool blocked = false;
      for (double y = 0.5; y < 4.5; y += 1.0)
        blocked |= m.move_collides(k + 1.0, y, k + 1.0, y + 1.0, {s.data() + 2, 6});
      free_count[k] += !blocked;
    }
  }
  for (int k = 0; k < 7; ++k) {
    const double p = free_count[k] / static_cast<double>(n);
    const double exact = m.lane_success_probability(start, k);
    EXPECT_NEAR(p, exact, 4 * std::sqrt(exact * (1 - exact) / n)) << "lane " << k + 1;
  }
}

// ---- POMDP: rewards, terminal conditions, observations -----------------------

TEST(Passage, RewardsAndTerminalConditions) {
  Passage m;
  Rng rng(5);
  std::vector<double> next(9), o(3);
  const std::vector<double> away{kFar, kFar, kFar, kFar, kFar, kFar};

  auto s = make_state(4, 0.5, {2, 3, 4, 3, 6, 3});
  StepResult r = m.step(s, Passage::kScan, rng, next, o);
  EXPECT_EQ(r.reward, -51.0);
  EXPECT_FALSE(r.terminal);
  EXPECT_EQ(next, s);  // SCAN does not move the robot
  for (double x : o) EXPECT_GT(x, 0.5);

  r = m.step(s, Passage::kLeft, rng, next, o);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_FALSE(r.terminal);
  EXPECT_EQ(next[0], 3.0);
  EXPECT_EQ(next[1], 0.5);
  EXPECT_EQ(o, std::vector<double>(3, Passage::kNullObservation));
  r = m.step(s, Passage::kRight, rng, next, o);
  EXPECT_EQ(next[0], 5.0);
  r = m.step(s, Passage::kForward, rng, next, o);
  EXPECT_EQ(next[1], 1.5);
  EXPECT_EQ(r.reward, -1.0);

  // Goal.
  s = make_state(4, 4.5, away);
  r = m.step(s, Passage::kForward, rng, next, o);
  EXPECT_EQ(r.reward, 1000.0);
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(next[8], Passage::kGoal);
  EXPECT_TRUE(m.is_terminal(next));
  EXPECT_FALSE(m.is_terminal(s));

  // Obstacle collision.
  s = make_state(4, 1.5, {4, 3, kFar, kFar, kFar, kFar});
  r = m.step(s, Passage::kForward, rng, next, o);
  EXPECT_EQ(r.reward, -1000.0);
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(next[8], Passage::kCollided);

  // A collision counts even if p' lies in G.
  s = make_state(4, 4.5, {4, 5.2, kFar, kFar, kFar, kFar});
  r = m.step(s, Passage::kForward, rng, next, o);
  EXPECT_EQ(r.reward, -1000.0);
  EXPECT_EQ(next[8], Passage::kCollided);

  // Border.
  s = make_state(1, 0.5, away);
  r = m.step(s, Passage::kLeft, rng, next, o);
  EXPECT_EQ(r.reward, -1000.0);
  EXPECT_TRUE(r.terminal);

  // A terminal state is absorbing.
  s = make_state(4, 5.5, away, Passage::kGoal);
  r = m.step(s, Passage::kForward, rng, next, o);
  EXPECT_EQ(r.reward, 0.0);
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(next, s);
  EXPECT_THROW(m.step(s, 4, rng, next, o), Error);
}

TEST(Passage, BackwardActionVariant) {
  PassageConfig c;
  c.backward_action = true;
  Passage m(c);
  EXPECT_EQ(m.num_actions(), 5);
  EXPECT_EQ(m.action_name(Passage::kBackward), "BACKWARD");
  EXPECT_FALSE(m.is_observation_informative(Passage::kBackward));
  Rng rng(1);
  std::vector<double> next(9), o(3);
  auto s = make_state(4, 1.5, {kFar, kFar, kFar, kFar, kFar, kFar});
  StepResult r = m.step(s, Passage::kBackward, rng, next, o);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_EQ(next[1], 0.5);
  s = next;
  r = m.step(s, Passage::kBackward, rng, next, o);
  EXPECT_EQ(r.reward, -1000.0);  // below row 0.5 is the border
  // With BACKWARD the fully observed search may go round an obstacle.
  EXPECT_EQ(m.move_target(m.cell_of(4, 1.5), 3), m.cell_of(4, 0.5));
}

TEST(Passage, NullObservationDensity) {
  Passage m;
  const auto s = make_state(4, 0.5, {2, 3, 4, 3, 6, 3});
  const std::vector<double> null(3, Passage::kNullObservation), other{0.0, 1.0, 0.0};
  for (int a : {Passage::kForward, Passage::kLeft, Passage::kRight}) {
    EXPECT_EQ(m.obs_log_density(s, a, null), 0.0);
    EXPECT_EQ(m.obs_log_density(s, a, other), -std::numeric_limits<double>::infinity());
  }
  std::vector<double> states = s;
  const auto t = make_state(5, 1.5, {2.5, 3.1, 4.2, 2.9, 6.1, 3.3});
  states.insert(states.end(), t.begin(), t.end());
  std::vector<double> out(2, 7.0);
  m.obs_log_density_batch(states, Passage::kLeft, null, out);
  EXPECT_EQ(out, std::vector<double>(2, 0.0));
  m.obs_log_density_batch({}, Passage::kLeft, null, {});  // an empty batch is fine
}

TEST(Passage, ScanDensityIsTheSpecGaussianAndNormalises) {
  Passage m;
  const auto s = make_state(4, 1.5, {2.5, 3.0, 4.0, 3.0, 5.5, 2.8});
  double d[3], sd[3];
  for (int i = 0; i < 3; ++i) {
    d[i] = std::hypot(4.0 - s[2 + 2 * i], 1.5 - s[3 + 2 * i]);
    sd[i] = 0.02 + 0.04 * d[i] * d[i];
  }
  // A closed-form value.
  const std::vector<double> o{2.0, 1.6, 2.1};
  double expected = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double z = (o[i] - d[i]) / sd[i];
    expected += -0.5 * z * z - std::log(sd[i] * std::sqrt(2 * std::numbers::pi));
  }
  EXPECT_NEAR(m.obs_log_density(s, Passage::kScan, o), expected, 1e-12);

  // The 3-D density integrates to 1 (midpoint rule over ±8σ per component).
  const int points = 120;
  double integral = 0.0, cell = 1.0;
  std::array<double, 3> lo{}, h{};
  for (int i = 0; i < 3; ++i) {
    lo[i] = d[i] - 8 * sd[i];
    h[i] = 16 * sd[i] / points;
    cell *= h[i];
  }
  std::vector<double> q(3);
  for (int a = 0; a < points; ++a)
    for (int b = 0; b < points; ++b)
      for (int c = 0; c < points; ++c) {
        q[0] = lo[0] + (a + 0.5) * h[0];
        q[1] = lo[1] + (b + 0.5) * h[1];
        q[2] = lo[2] + (c + 0.5) * h[2];
        integral += std::exp(m.obs_log_density(s, Passage::kScan, q)) * cell;
      }
  EXPECT_NEAR(integral, 1.0, 1e-6);

  // The batch form agrees with the single form.
  std::vector<double> states = s;
  const auto t = make_state(2, 0.5, {1.5, 3.4, 3.2, 2.6, 6.6, 3.1});
  states.insert(states.end(), t.begin(), t.end());
  std::vector<double> out(2);
  m.obs_log_density_batch(states, Passage::kScan, o, out);
  EXPECT_DOUBLE_EQ(out[0], m.obs_log_density(s, Passage::kScan, o));
  EXPECT_DOUBLE_EQ(out[1], m.obs_log_density(t, Passage::kScan, o));
}

TEST(Passage, GaussianPredictionIsTheScanDensity) {
  Passage m;
  const auto s = make_state(3, 1.5, {2.5, 3.2, 4.1, 2.7, 5.9, 3.4});
  std::vector<double> mean(3), sd(3);
  EXPECT_FALSE(m.predict_gaussian_observation(s, Passage::kForward, mean, sd));
  ASSERT_TRUE(m.predict_gaussian_observation(s, Passage::kScan, mean, sd));
  const std::vector<double> o{0.9, 1.4, 3.3};
  double log_z = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double z = (o[i] - mean[i]) / sd[i];
    log_z += -0.5 * z * z - std::log(sd[i]) - 0.5 * std::log(2 * std::numbers::pi);
  }
  EXPECT_NEAR(log_z, m.obs_log_density(s, Passage::kScan, o), 1e-12);
}

TEST(Passage, ScanSamplerMatchesTheDensity) {
  Passage m;
  const auto s = make_state(4, 1.5, {2.5, 3.0, 4.0, 3.0, 5.5, 2.8});
  double d[3], sd[3];
  for (int i = 0; i < 3; ++i) {
    d[i] = std::hypot(4.0 - s[2 + 2 * i], 1.5 - s[3 + 2 * i]);
    sd[i] = m.noise_sigma(d[i]);
  }
  Rng rng(77);
  const int n = 100000, bins = 20;
  std::vector<double> next(9), o(3);
  std::array<double, 3> sum{}, sum_sq{};
  double cross01 = 0.0, cross12 = 0.0;
  std::vector<std::array<int, 3>> histogram(bins, {0, 0, 0});
  for (int k = 0; k < n; ++k) {
    m.step(s, Passage::kScan, rng, next, o);
    double z[3];
    for (int i = 0; i < 3; ++i) {
      z[i] = (o[i] - d[i]) / sd[i];
      sum[i] += z[i];
      sum_sq[i] += z[i] * z[i];
      // Equiprobable bins under the density's own normal law.
      const int bin = std::min(bins - 1, static_cast<int>(normal_cdf(z[i]) * bins));
      ++histogram[bin][i];
    }
    cross01 += z[0] * z[1];
    cross12 += z[1] * z[2];
  }
  for (int i = 0; i < 3; ++i) {
    const double mean = sum[i] / n, var = sum_sq[i] / n - mean * mean;
    EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(n)) << "component " << i;
    EXPECT_NEAR(var, 1.0, 4.0 * std::sqrt(2.0 / n)) << "component " << i;
    double chi2 = 0.0;
    const double expected = static_cast<double>(n) / bins;
    for (const auto& row : histogram) chi2 += (row[i] - expected) * (row[i] - expected) / expected;
    EXPECT_LT(chi2, 43.82) << "component " << i;  // χ²(19) at 99.9 %
  }
  EXPECT_NEAR(cross01 / n, 0.0, 4.0 / std::sqrt(n));  // independent components
  EXPECT_NEAR(cross12 / n, 0.0, 4.0 / std::sqrt(n));
}

TEST(Passage, ObservationBoundsCoverTheRanges) {
  Passage m;
  std::vector<double> lo(3), hi(3);
  m.observation_bounds(lo, hi);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(lo[i], 0.0);
    EXPECT_GT(hi[i], 4.0);
    EXPECT_LT(hi[i], 10.0);  // the diagonal of F
  }
  // Farthest from obstacle 1's region [1.25, 3.25] x [2.5, 3.5]: the corner (7.8, 0.2).
  EXPECT_NEAR(hi[0], std::hypot(7.8 - 1.25, 0.2 - 3.5), 1e-12);
}

TEST(Passage, SameSeedSameObservations) {
  Passage m;
  const auto s = make_state(4, 0.5, {2, 3, 4, 3, 6, 3});
  Rng a(9), b(9);
  std::vector<double> next(9), oa(3), ob(3);
  for (int k = 0; k < 10; ++k) {
    m.step(s, Passage::kScan, a, next, oa);
    m.step(s, Passage::kScan, b, next, ob);
    EXPECT_EQ(oa, ob);
  }
}

// ---- leaf values and reference values (docs/scenarios.md §Passage.4-§Passage.6) ---

TEST(Passage, FullyObservedPathReturns) {
  Passage m;
  // docs/scenarios.md §Passage.4: shortest path through lane k has |k - 4| + 5 moves.
  EXPECT_NEAR(m.path_return(5, true), 810.8, 0.05);
  EXPECT_NEAR(m.path_return(6, true), 769.3, 0.05);
  EXPECT_NEAR(m.path_return(7, true), 729.8, 0.05);
  EXPECT_NEAR(m.path_return(8, true), 692.3, 0.05);
  EXPECT_NEAR(m.path_return(5, false), -818.22, 0.005);  // docs/scenarios.md §Passage.6
  EXPECT_NEAR(m.path_return(6, false), -778.31, 0.005);
  EXPECT_EQ(m.path_return(1, false), -1000.0);
}

TEST(Passage, NoScanReferenceValueIsExact) {
  Passage m;
  const double g = 0.95;
  auto ret = [&](int n, double last) {
    return -(1 - std::pow(g, n - 1)) / (1 - g) + last * std::pow(g, n - 1);
  };
  // docs/scenarios.md §Passage.6: lane 1 is blocked iff X_1 < 1.7 (0.225); then collision on move 5
  // when Y_1 < 3.2 (0.7), else on move 6.
  const double reference =
      0.775 * ret(8, 1000) + 0.225 * (0.7 * ret(5, -1000) + 0.3 * ret(6, -1000));
  EXPECT_NEAR(reference, 355.1, 0.05);
  const int start = m.cell_of(4.0, 0.5);
  EXPECT_NEAR(m.lane_value(start, lane_of_x(m, 1.0)), reference, 1e-9);
  EXPECT_NEAR(m.lane_value(start, lane_of_x(m, 7.0)), reference, 1e-9);
  const auto s0 = make_state(4.0, 0.5, {2, 3, 4, 3, 6, 3});
  EXPECT_NEAR(m.prior_lane_value(s0), reference, 1e-9);  // lanes 1 and 7 are the best
  EXPECT_NEAR(m.heuristic(s0, Passage::kScan, 1), reference, 1e-9);

  // Monte Carlo of the policy through step(): 2e5 runs, fixed seed.
  Rng rng(355);
  const int n = 200000;
  std::vector<double> s(9);
  double sum = 0.0, sum_sq = 0.0;
  for (int r = 0; r < n; ++r) {
    m.sample_initial_state(rng, s);
    const double v = simulate_lane_policy(m, s, 1.0);
    sum += v;
    sum_sq += v * v;
  }
  const double mean = sum / n, se = std::sqrt((sum_sq / n - mean * mean) / n);
  EXPECT_NEAR(mean, reference, 4 * se);
  EXPECT_LT(4 * se, 6.0);
}

TEST(Passage, LaneValuesMatchMonteCarloOfTheLanePolicy) {
  Passage m;
  Rng rng(31);
  const int n = 20000;
  std::vector<double> s(9);
  // From the start, from a safe row off-centre, and from inside the band
  // (where sideways moves can collide too).
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{4, 0.5}, {2, 1.5}, {5, 2.5}}) {
    const int cell = m.cell_of(x, y);
    ASSERT_GE(cell, 0);
    for (int lane = 0; lane < m.num_lanes(); ++lane) {
      double sum = 0.0, sum_sq = 0.0;
      for (int r = 0; r < n; ++r) {
        m.sample_initial_state(rng, s);
        s[0] = x;
        s[1] = y;
        const double v = simulate_lane_policy(m, s, m.lane_x(lane));
        sum += v;
        sum_sq += v * v;
      }
      const double mean = sum / n, se = std::sqrt(std::max(0.0, sum_sq / n - mean * mean) / n);
      EXPECT_NEAR(m.lane_value(cell, lane), mean, 4 * se + 1e-9)
          << "cell (" << x << ", " << y << ") lane " << m.lane_x(lane);
    }
  }
  // Lane 4 from the start in closed form: free with 0.3; else the collision is
  // on move 2 (Y_2 < 3.2) or move 3.
  const double g = 0.95;
  const double lane4 =
      0.3 * m.path_return(5, true) + 0.7 * (0.7 * (-1 - 1000 * g) + 0.3 * (-1 - g - 1000 * g * g));
  EXPECT_NEAR(m.lane_value(m.cell_of(4, 0.5), lane_of_x(m, 4.0)), lane4, 1e-9);
}

TEST(Passage, LaneLeafReadsOnlyThePosition) {
  Passage m;
  const auto a = make_state(3, 1.5, {2, 3, 4, 3, 6, 3});
  const auto b = make_state(3, 1.5, {1.3, 2.6, 4.9, 3.4, 5.0, 2.5});
  EXPECT_EQ(m.heuristic(a, Passage::kForward, 3), m.heuristic(b, Passage::kLeft, 7));
  EXPECT_EQ(m.heuristic(make_state(3, 5.5, {2, 3, 4, 3, 6, 3}, Passage::kGoal), 0, 2), 0.0);
  EXPECT_EQ(m.heuristic(make_state(3, 2.5, {2, 3, 4, 3, 6, 3}, Passage::kCollided), 0, 2), 0.0);
  EXPECT_THROW(m.heuristic(make_state(3.5, 1.5, {2, 3, 4, 3, 6, 3}), 0, 2), Error);
  // In the goal row every lane path is one move; from lane 4 FORWARD is free.
  EXPECT_NEAR(m.heuristic(make_state(4, 4.5, {2, 3, 4, 3, 6, 3}), 0, 2), 1000.0, 1e-9);
}

TEST(Passage, FullyObservedValue) {
  PassageConfig c;
  c.leaf = PassageLeaf::fo_value;
  Passage m(c);
  const std::vector<double> away{kFar, kFar, kFar, kFar, kFar, kFar};
  EXPECT_NEAR(m.heuristic(make_state(4, 0.5, away), 0, 1), m.path_return(5, true), 1e-9);
  // Lane 4 blocked, lane 3 free: one sideways move.
  EXPECT_NEAR(m.fully_observed_value(make_state(4, 0.5, {1.25, 3, 4, 3, 6.75, 3})),
              m.path_return(6, true), 1e-9);
  // Lanes 3, 4, 5 blocked: two sideways moves.
  EXPECT_NEAR(m.fully_observed_value(make_state(4, 0.5, {3.0, 3, 4, 3, 5.0, 3})),
              m.path_return(7, true), 1e-9);
  EXPECT_EQ(m.fully_observed_value(make_state(4, 0.5, away, Passage::kCollided)), 0.0);
  EXPECT_EQ(m.make_belief_leaf(), nullptr);

  // Wide obstacles can block every lane: no path, the collision reward.
  PassageConfig wide;
  wide.obstacle_half_width = 1.5;
  Passage w(wide);
  EXPECT_EQ(w.fully_observed_value(make_state(4, 0.5, {2.5, 3, 4.5, 3, 6.5, 3})), -1000.0);

  // The oracle row of docs/scenarios.md §Passage.6: E[V_FO] under b0 = 769.2.
  Rng rng(769);
  const int n = 20000;
  std::vector<double> s(9);
  double sum = 0.0, sum_sq = 0.0;
  for (int r = 0; r < n; ++r) {
    m.sample_initial_state(rng, s);
    const double v = m.fully_observed_value(s);
    sum += v;
    sum_sq += v * v;
  }
  const double mean = sum / n, se = std::sqrt((sum_sq / n - mean * mean) / n);
  EXPECT_NEAR(mean, 769.2, 4 * se + 0.1);
}

// ---- belief-level leaf (docs/scenarios.md §Passage.5, lane_path_belief) -------

namespace {

// Brute force: weight each root particle by the SCAN likelihoods along the
// history and by surviving its moves, through Model::step and obs_log_density;
// then the best weighted lane-policy return from the final position.
double brute_force_path_belief(const Passage& m, const ParticleBelief& root,
                               const std::vector<int>& actions, const std::vector<double>& obs) {
  std::vector<double> lane_sum(static_cast<std::size_t>(m.num_lanes()), 0.0), log_w;
  std::vector<std::vector<double>> final_states;
  Rng rng(1);
  for (std::size_t p = 0; p < root.size(); ++p) {
    std::vector<double> s(root.state(p).begin(), root.state(p).end()), next(s.size()), o(3);
    double lw = root.log_weight(p);
    for (std::size_t t = 0; t < actions.size(); ++t) {
      const StepResult r = m.step(s, actions[t], rng, next, o);
      s.swap(next);
      if (r.terminal) {
        lw = -std::numeric_limits<double>::infinity();
        break;
      }
      if (actions[t] == Passage::kScan)
        lw += m.obs_log_density(s, Passage::kScan, {obs.data() + 3 * t, 3});
    }
    log_w.push_back(lw);
    final_states.push_back(s);
  }
  const double mx = *std::max_element(log_w.begin(), log_w.end());
  double total = 0.0;
  for (std::size_t p = 0; p < root.size(); ++p) {
    const double w = std::exp(log_w[p] - mx);
    if (w == 0.0) continue;
    total += w;
    for (int k = 0; k < m.num_lanes(); ++k)
      lane_sum[k] += w * simulate_lane_policy(m, final_states[p], m.lane_x(k));
  }
  return *std::max_element(lane_sum.begin(), lane_sum.end()) / total;
}

PassageConfig path_belief_config() {
  PassageConfig c;
  c.leaf = PassageLeaf::lane_path_belief;
  return c;
}

}  // namespace

TEST(PassagePathBelief, HeuristicStaysTheLaneValue) {
  Passage m(path_belief_config());
  Passage plain;
  const auto s = make_state(2, 1.5, {2, 3, 4, 3, 6, 3});
  EXPECT_EQ(m.heuristic(s, 0, 2), plain.heuristic(s, 0, 2));
  EXPECT_NE(m.make_belief_leaf(), nullptr);
}

TEST(PassagePathBelief, EqualsBruteForceOnHistories) {
  Passage m(path_belief_config());
  Rng rng(8);
  ParticleBelief root(9);
  std::vector<double> s(9);
  for (int k = 0; k < 300; ++k) {
    m.sample_initial_state(rng, s);
    root.push_back(s, 0.1 * (k % 7));         // weighted, to exercise root weights
    if (k % 5 == 0) root.push_back(s, -0.3);  // duplicates are merged
  }
  auto leaf = m.make_belief_leaf();
  leaf->prepare(root);
  EXPECT_EQ(static_cast<PassagePathBeliefLeaf&>(*leaf).distinct_particles(), 300u);

  // A "true" world to draw SCAN readings from.
  const auto truth = make_state(4, 0.5, {2.9, 2.7, 4.4, 3.3, 5.2, 2.9});
  const std::vector<std::vector<int>> histories = {
      {},
      {Passage::kScan},
      {Passage::kForward, Passage::kScan},
      {Passage::kForward, Passage::kScan, Passage::kLeft, Passage::kScan},
      {Passage::kRight, Passage::kForward, Passage::kScan, Passage::kForward},
      {Passage::kLeft, Passage::kLeft, Passage::kForward, Passage::kForward, Passage::kScan},
      {Passage::kLeft, Passage::kLeft, Passage::kLeft, Passage::kForward, Passage::kForward,
       Passage::kForward},
  };
  for (const auto& actions : histories) {
    std::vector<double> t = truth, next(9), o(3), obs;
    for (int a : actions) {
      m.step(t, a, rng, next, o);
      obs.insert(obs.end(), o.begin(), o.end());
      t.swap(next);
    }
    if (m.is_terminal(t)) continue;
    const double expected = brute_force_path_belief(m, root, actions, obs);
    const double got = leaf->value(t, actions, obs, static_cast<int>(actions.size()) + 1);
    EXPECT_NEAR(got, expected, 1e-9 * std::max(1.0, std::abs(expected)))
        << "history of " << actions.size() << " actions";
  }
}

TEST(PassagePathBelief, PriorParticlesGiveThePriorLaneValue) {
  Passage m(path_belief_config());
  Rng rng(9);
  ParticleBelief root(9);
  std::vector<double> s(9);
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    m.sample_initial_state(rng, s);
    root.push_back(s);
  }
  auto leaf = m.make_belief_leaf();
  leaf->prepare(root);
  m.sample_initial_state(rng, s);
  // The lane-1 return has std ≈ 640 under the prior; 4 standard errors ≈ 18.
  EXPECT_NEAR(leaf->value(s, {}, {}, 1), m.prior_lane_value(s), 18.0);
}

TEST(PassagePathBelief, AnInformativeScanRaisesTheValue) {
  Passage m(path_belief_config());
  // Two worlds, 100 particles each. A: obstacles at x = 3, 4, 5 block lanes
  // 3-5. B: x = 3, 5, 6 leave lane 4 free. Lane 2 is free in both.
  ParticleBelief root(9);
  for (int k = 0; k < 100; ++k) {
    root.push_back(make_state(4, 0.5, {3, 3, 4, 3, 5, 3}));
    root.push_back(make_state(4, 0.5, {3, 3, 5, 3, 6, 3}));
  }
  auto leaf = m.make_belief_leaf();
  leaf->prepare(root);
  EXPECT_EQ(static_cast<PassagePathBeliefLeaf&>(*leaf).distinct_particles(), 2u);
  const auto at = make_state(4, 1.5, {3, 3, 5, 3, 6, 3});  // world B, after FORWARD
  std::vector<double> history_obs(3, Passage::kNullObservation);
  // Without a SCAN the safe choice is lane 2: two sideways moves, four FORWARD.
  EXPECT_NEAR(leaf->value(at, std::vector<int>{Passage::kForward}, history_obs, 2),
              m.path_return(6, true), 1e-9);
  // A noise-free reading of world B from (4, 1.5) makes A about 1e-6 as likely:
  // straight up lane 4 (four moves).
  for (int i = 0; i < 3; ++i)
    history_obs.push_back(std::hypot(4.0 - at[2 + 2 * i], 1.5 - at[3 + 2 * i]));
  const std::vector<int> actions{Passage::kForward, Passage::kScan};
  EXPECT_NEAR(leaf->value(at, actions, history_obs, 3), m.path_return(4, true), 0.1);
  EXPECT_NEAR(leaf->value(at, actions, history_obs, 3),
              brute_force_path_belief(m, root, actions, history_obs), 1e-9);
}

TEST(PassagePathBelief, EdgeCases) {
  Passage m(path_belief_config());
  ParticleBelief root(9);
  // Every particle blocks lane 4 with obstacle 2.
  for (int k = 0; k < 50; ++k)
    root.push_back(make_state(4, 0.5, {1.25 + 0.01 * k, 3.0, 4.0, 3.0, 6.75, 3.0}));
  auto leaf = m.make_belief_leaf();
  leaf->prepare(root);
  const std::vector<double> null(6, Passage::kNullObservation);
  // The episode survived a move that every root particle says collides.
  const auto in_band = make_state(4, 2.5, {2, 3, 5, 3, 6, 3});
  EXPECT_EQ(leaf->value(in_band, std::vector<int>{Passage::kForward, Passage::kForward}, null, 3),
            m.prior_lane_value(in_band));
  // Terminal: 0.
  EXPECT_EQ(leaf->value(make_state(4, 2.5, {2, 3, 4, 3, 6, 3}, Passage::kCollided),
                        std::vector<int>{Passage::kForward, Passage::kForward}, null, 3),
            0.0);
  // A history that does not lead to s_last is a caller bug.
  EXPECT_THROW(leaf->value(in_band, std::vector<int>{Passage::kForward}, null, 2), Error);
  // Empty root: the prior lane value.
  leaf->prepare(ParticleBelief(9));
  const auto s0 = make_state(4, 0.5, {2, 3, 4, 3, 6, 3});
  EXPECT_EQ(leaf->value(s0, {}, {}, 1), m.prior_lane_value(s0));
}

TEST(Passage, DespotBoundsBracketAndMatchTheLanePolicy) {
  Passage m;
  double r_min = 0.0, r_max = 0.0;
  m.reward_bounds(r_min, r_max);
  EXPECT_EQ(r_min, -1000.0);
  EXPECT_EQ(r_max, 1000.0);
  Rng rng(7);
  std::vector<double> s(9);
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{4, 0.5}, {2, 1.5}, {6, 2.5}}) {
    const int cell = m.cell_of(x, y);
    ASSERT_GE(cell, 0);
    const double lane_x = m.lane_x(m.best_lane(cell));
    EXPECT_NEAR(m.lane_value(cell, m.best_lane(cell)),
                m.prior_lane_value(make_state(x, y, {2, 3, 4, 3, 6, 3})), 1e-12);
    double sum = 0.0;
    const int n = 4000;
    for (int r = 0; r < n; ++r) {
      m.sample_initial_state(rng, s);
      s[0] = x;
      s[1] = y;
      // The particle bound is the lane policy's return on this particle's own
      // obstacles, which never beats the fully observed value.
      const double lower = m.particle_lower_bound(s);
      EXPECT_NEAR(lower, simulate_lane_policy(m, s, lane_x), 1e-9);
      EXPECT_LE(lower, m.despot_upper_bound(s) + 1e-9);
      sum += lower;
    }
    // Averaged over the prior it is the lane value (checked against Monte
    // Carlo above), within 4 standard errors of a ±1000 return.
    EXPECT_NEAR(sum / n, m.prior_lane_value(s), 4 * 1000.0 / std::sqrt(n));
    // The default policy starts that same lane path.
    const int a = m.state_policy_action(s);
    EXPECT_EQ(a, x < lane_x ? Passage::kRight : x > lane_x ? Passage::kLeft : Passage::kForward);
  }
  // From the start the best lane is an outer one (the no-SCAN policy of docs/scenarios.md
  // §Passage.6).
  const double start_lane = m.lane_x(m.best_lane(m.cell_of(4, 0.5)));
  EXPECT_TRUE(start_lane == 1.0 || start_lane == 7.0) << start_lane;
  EXPECT_EQ(m.particle_lower_bound(make_state(3, 5.5, {2, 3, 4, 3, 6, 3}, Passage::kGoal)), 0.0);
  EXPECT_EQ(m.despot_upper_bound(make_state(3, 5.5, {2, 3, 4, 3, 6, 3}, Passage::kGoal)), 0.0);
  // Boxed in: every move collides, so V_FO is -1000, but SCANning or
  // crashing later is worth more; the upper bound is -1/(1-γ) = -20.
  const auto boxed = make_state(6, 2.5, {5, 2.5, 6, 3.5, 7, 2.5});
  EXPECT_EQ(m.fully_observed_value(boxed), -1000.0);
  EXPECT_NEAR(m.despot_upper_bound(boxed), -20.0, 1e-9);
  EXPECT_EQ(m.particle_lower_bound(boxed), -1000.0);
}

TEST(Passage, LaneRolloutLeafIsTheLanePolicyOnTheStatesObstacles) {
  PassageConfig c;
  c.leaf = PassageLeaf::lane_rollout;
  const Passage m(c);
  // From the start the prior picks lane 1 (lanes 1 and 7 tie; the first
  // wins). Obstacle 1 at X = 1.5, Y = 2.6 blocks it: the lane policy (3 LEFT
  // moves, then FORWARD) collides on its 5th move, 1.5 -> 2.5.
  const int cell = m.cell_of(4, 0.5);
  ASSERT_EQ(m.lane_x(m.best_lane(cell)), 1.0);
  const auto blocked = make_state(4, 0.5, {1.5, 2.6, 4, 3, 6, 3});
  const auto free = make_state(4, 0.5, {2.5, 3.0, 4, 3, 6, 3});
  EXPECT_NEAR(m.heuristic(blocked, Passage::kForward, 1), m.path_return(5, false), 1e-9);
  EXPECT_NEAR(m.heuristic(free, Passage::kForward, 1), m.path_return(8, true), 1e-9);
  EXPECT_EQ(m.state_policy_action(free), Passage::kLeft);
  EXPECT_EQ(m.heuristic(make_state(4, 5.5, {2, 3, 4, 3, 6, 3}, Passage::kGoal), 0, 2), 0.0);
}

// Why the averaging solvers need lane_rollout (docs/results.md, Passage): along
// the lane policy's own path, r + γ·leaf(next) must equal leaf(now) for the
// leaf to be consistent. The rollout satisfies it exactly, particle by
// particle. The prior's lane value does not know that the move into the band
// was survived and charges the band again: one step of lookahead makes lane 1
// look about 220 worse than the leaf promised before the step (441 -> 218).
TEST(Passage, LaneRolloutIsConsistentAlongItsPathTheLaneValueIsNot) {
  PassageConfig c;
  c.leaf = PassageLeaf::lane_rollout;
  const Passage rollout(c);
  c.leaf = PassageLeaf::lane;
  const Passage lane(c);
  Rng rng(11);
  std::vector<double> s(9), next(9), o(3);
  const int n = 20000;
  double lane_now = 0.0, lane_ahead = 0.0;
  for (int k = 0; k < n; ++k) {
    rollout.sample_initial_state(rng, s);
    s[0] = 1.0;  // in front of the band in lane 1, where both leaves go FORWARD
    s[1] = 1.5;
    ASSERT_EQ(rollout.state_policy_action(s), Passage::kForward);
    const StepResult r = rollout.step(s, Passage::kForward, rng, next, o);
    const double ahead_rollout =
        r.reward + rollout.discount() * rollout.heuristic(next, Passage::kForward, 2);
    ASSERT_NEAR(ahead_rollout, rollout.heuristic(s, Passage::kForward, 1), 1e-9);
    lane_now += lane.heuristic(s, Passage::kForward, 1) / n;
    lane_ahead += (r.reward + lane.discount() * lane.heuristic(next, Passage::kForward, 2)) / n;
  }
  // V_lane(1, 1.5) is exact; the one-step value has MC error ≈ 640 / √n ≈ 5.
  EXPECT_NEAR(lane_now, lane.lane_value(lane.cell_of(1.0, 1.5), lane_of_x(lane, 1.0)), 1e-9);
  std::printf("lane leaf at (1, 1.5): %.1f now, %.1f one step ahead\n", lane_now, lane_ahead);
  EXPECT_LT(lane_ahead, lane_now - 150.0);
}
