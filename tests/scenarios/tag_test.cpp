#include "tag/tag.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "labecop/registry.hpp"
#include "labecop/scenarios.hpp"

using namespace labecop;

namespace {

struct Stepped {
  double s[3];
  double o;
  StepResult r;
};

Stepped step(const Tag& m, int rob, int opp, int a, Rng& rng) {
  Stepped out{};
  const double s[3] = {double(rob), double(opp), 0.0};
  out.r = m.step(s, a, rng, out.s, {&out.o, 1});
  return out;
}

}  // namespace

TEST(Tag, FloorHas29CellsInReadingOrder) {
  Tag m;
  EXPECT_EQ(m.num_cells(), 29);
  EXPECT_EQ(m.cell_index(5, 0), 0);
  EXPECT_EQ(m.cell_index(7, 0), 2);
  EXPECT_EQ(m.cell_index(5, 1), 3);
  EXPECT_EQ(m.cell_index(7, 2), 8);
  EXPECT_EQ(m.cell_index(0, 3), 9);
  EXPECT_EQ(m.cell_index(9, 3), 18);
  EXPECT_EQ(m.cell_index(0, 4), 19);
  EXPECT_EQ(m.cell_index(9, 4), 28);
  EXPECT_EQ(m.cell_index(4, 0), -1);
  EXPECT_EQ(m.cell_index(8, 2), -1);
  EXPECT_EQ(m.distance(m.cell_index(0, 3), m.cell_index(5, 0)), 8);
  EXPECT_EQ(m.distance(m.cell_index(0, 4), m.cell_index(7, 0)), 11);
}

TEST(Tag, RobotMovesAndWalls) {
  Tag m;
  const int c52 = m.cell_index(5, 2);
  EXPECT_EQ(m.next_robot_cell(c52, Tag::kNorth), m.cell_index(5, 3));  // NORTH is +y
  EXPECT_EQ(m.next_robot_cell(c52, Tag::kWest), c52);                  // wall
  EXPECT_EQ(m.next_robot_cell(c52, Tag::kEast), m.cell_index(6, 2));
  EXPECT_EQ(m.next_robot_cell(m.cell_index(0, 3), Tag::kSouth), m.cell_index(0, 3));
  EXPECT_EQ(m.next_robot_cell(m.cell_index(9, 4), Tag::kNorth), m.cell_index(9, 4));
  EXPECT_EQ(m.next_robot_cell(c52, Tag::kTag), c52);
}

TEST(Tag, OpponentMovesAwayFromTheRobotsOldCell) {
  Tag m;
  auto dist = [&](int rx, int ry, int ox, int oy) {
    std::map<std::pair<int, int>, double> out;
    for (auto mv : m.opponent_moves(m.cell_index(rx, ry), m.cell_index(ox, oy)))
      out[m.cell(mv.cell)] += mv.p;
    return out;
  };
  // Different column and row: 0.4 further in x, 0.4 further in y (off the
  // floor here, so it stays), 0.2 stay.
  auto d = dist(0, 3, 2, 4);
  EXPECT_NEAR((d[{3, 4}]), 0.4, 1e-15);
  EXPECT_NEAR((d[{2, 4}]), 0.6, 1e-15);
  EXPECT_EQ(d.size(), 2u);
  // Same column: 0.2 to each side in x; away in y; 0.2 stay.
  d = dist(5, 0, 5, 3);
  EXPECT_NEAR((d[{6, 3}]), 0.2, 1e-15);
  EXPECT_NEAR((d[{4, 3}]), 0.2, 1e-15);
  EXPECT_NEAR((d[{5, 4}]), 0.4, 1e-15);
  EXPECT_NEAR((d[{5, 3}]), 0.2, 1e-15);
  // Same cell: both axes split, walls fold into staying.
  d = dist(5, 0, 5, 0);
  EXPECT_NEAR((d[{6, 0}]), 0.2, 1e-15);
  EXPECT_NEAR((d[{5, 1}]), 0.2, 1e-15);
  EXPECT_NEAR((d[{5, 0}]), 0.6, 1e-15);
  // Sorted by cell index (the DESPOT code's std::map order) and normalised.
  for (int r = 0; r < 29; ++r)
    for (int o = 0; o < 29; ++o) {
      double total = 0;
      int last = -1;
      for (auto mv : m.opponent_moves(r, o)) {
        total += mv.p;
        ASSERT_GT(mv.cell, last);
        last = mv.cell;
      }
      ASSERT_NEAR(total, 1.0, 1e-12);
    }
  // The sampled moves follow the distribution, and the robot's move does not
  // change it (positions before the move).
  Rng rng(5);
  const int n = 40000;
  std::map<std::pair<int, int>, int> counts;
  for (int k = 0; k < n; ++k) {
    auto st = step(m, m.cell_index(5, 0), m.cell_index(5, 3), Tag::kNorth, rng);
    ASSERT_EQ(st.s[0], m.cell_index(5, 1));
    ++counts[m.cell(int(st.s[1]))];
  }
  EXPECT_NEAR((counts[{5, 4}]) / double(n), 0.4, 0.01);
  EXPECT_NEAR((counts[{6, 3}]) / double(n), 0.2, 0.01);
  EXPECT_NEAR((counts[{4, 3}]) / double(n), 0.2, 0.01);
  EXPECT_NEAR((counts[{5, 3}]) / double(n), 0.2, 0.01);
}

TEST(Tag, RewardsTerminalAndObservations) {
  Tag m;
  Rng rng(2);
  const int a = m.cell_index(3, 3), b = m.cell_index(6, 4);
  auto st = step(m, a, a, Tag::kTag, rng);
  EXPECT_EQ(st.r.reward, 10.0);
  EXPECT_TRUE(st.r.terminal);
  EXPECT_TRUE(m.is_terminal(st.s));
  EXPECT_EQ(st.s[0], a);  // no transition on a catch
  EXPECT_EQ(st.s[1], a);
  EXPECT_EQ(st.o, 29.0);
  st = step(m, a, b, Tag::kTag, rng);
  EXPECT_EQ(st.r.reward, -10.0);
  EXPECT_FALSE(st.r.terminal);
  EXPECT_EQ(st.s[0], a);
  st = step(m, a, b, Tag::kEast, rng);
  EXPECT_EQ(st.r.reward, -1.0);
  EXPECT_EQ(st.s[0], m.cell_index(4, 3));
  EXPECT_EQ(st.o, st.s[0]);  // the robot sees its own cell
  // Deterministic observation: log Z is 0 or -inf.
  const double s1[3] = {double(a), double(b), 0}, s2[3] = {double(a), double(a), 0};
  const double oa = a, same = 29;
  EXPECT_EQ(m.obs_log_density(s1, 0, {&oa, 1}), 0.0);
  EXPECT_EQ(m.obs_log_density(s1, 0, {&same, 1}), -INFINITY);
  EXPECT_EQ(m.obs_log_density(s2, 0, {&same, 1}), 0.0);
  EXPECT_EQ(m.obs_log_density(s2, 0, {&oa, 1}), -INFINITY);
}

TEST(Tag, InitialBeliefIsUniformOverAllPairs) {
  Tag m;
  Rng rng(9);
  std::vector<int> counts(29 * 29, 0);
  const int n = 841 * 50;
  double s[3];
  for (int k = 0; k < n; ++k) {
    m.sample_initial_state(rng, s);
    ++counts[std::size_t(s[0] * 29 + s[1])];
  }
  int same = 0;
  for (int c = 0; c < 29; ++c) same += counts[std::size_t(c * 29 + c)];
  EXPECT_NEAR(same / double(n), 29.0 / 841.0, 0.004);
  for (int c : counts) ASSERT_GT(c, 10);
}

TEST(Tag, BoundsShortestPathModeMdpAndTrivial) {
  Tag m;
  const double g = 0.95;
  const int a = m.cell_index(3, 3), b = m.cell_index(4, 3);
  const double same[3] = {double(a), double(a), 0}, next[3] = {double(a), double(b), 0};
  EXPECT_NEAR(m.despot_upper_bound(same), 10.0, 1e-12);
  EXPECT_NEAR(m.despot_upper_bound(next), -1 + 10 * g, 1e-12);
  EXPECT_NEAR(m.particle_lower_bound(next), -20.0, 1e-12);
  const double done[3] = {double(a), double(a), 1};
  EXPECT_EQ(m.despot_upper_bound(done), 0.0);
  EXPECT_EQ(m.particle_lower_bound(done), 0.0);
  // The SP bound is above the MDP value, which is above the trivial bound.
  for (int r = 0; r < 29; ++r)
    for (int o = 0; o < 29; ++o) {
      const double s[3] = {double(r), double(o), 0};
      ASSERT_GE(m.despot_upper_bound(s), m.mdp_value(r, o) - 1e-9);
      ASSERT_GE(m.mdp_value(r, o), -20.0);
    }
  EXPECT_EQ(m.mdp_action(a, a), Tag::kTag);
  EXPECT_NEAR(m.mdp_value(a, a), 10.0, 1e-12);
  // MODE-MDP: the MDP action of the heaviest state, not a per-particle action.
  const double states[9] = {double(a), double(b), 0,         double(a), double(a),
                            0,         double(a), double(a), 0};
  const double w2[3] = {0.2, 0.4, 0.4};
  EXPECT_EQ(m.default_policy_action(states, w2), Tag::kTag);
  const double w1[3] = {0.9, 0.05, 0.05};
  EXPECT_EQ(m.default_policy_action(states, w1), m.mdp_action(a, b));
  EXPECT_NE(m.mdp_action(a, b), Tag::kTag);
}

TEST(Tag, Registered) {
  Registry reg;
  register_native_scenarios(reg);
  ModelSpec spec;
  spec.scenario = "tag";
  auto model = reg.make_model(spec)->create();
  EXPECT_EQ(model->num_actions(), 5);
  EXPECT_EQ(model->max_steps(), 90);
  EXPECT_EQ(model->discount(), 0.95);
}
