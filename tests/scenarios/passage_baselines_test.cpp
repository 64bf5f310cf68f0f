// POMCP and POMCPOW on Passage, one planning step from (1, 1.5), in front of
// lane 1, under the obstacle prior (docs/passage.md). FORWARD is right there:
// the blind pass is worth 440.6 exactly, every other action less. Outcomes of
// ±1000 need a UCB constant near the reward range; with the paper's c, one
// early collision sample starves FORWARD. This is why scenarios/passage.toml
// gives both solvers c = 1000.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "labecop/belief.hpp"
#include "passage/passage.hpp"
#include "tree_solver_testing.hpp"

using namespace labecop;

namespace {

ParticleBelief prior_at(const Passage& m, double x, double y) {
  ParticleBelief belief(m.state_dim());
  Rng rng(7);
  std::vector<double> s(static_cast<std::size_t>(m.state_dim()));
  for (int k = 0; k < 1000; ++k) {
    m.sample_initial_state(rng, s);
    s[0] = x;
    s[1] = y;
    belief.push_back(s);
  }
  return belief;
}

Params solver_params(const std::string& solver, double c) {
  Params p;
  p.set("c", c);
  if (solver == "pomcp") {
    p.set("discretisation.kind", std::string("distance"));
    p.set("discretisation.threshold", 0.1);
  } else {
    p.set("k_o", 15.25);
    p.set("alpha_o", 0.01);
  }
  return p;
}

struct Choices {
  int forward = 0;
  std::vector<double> q_forward;
};

Choices plan_from_lane_one(const std::string& solver, double c, std::int64_t episodes, int seeds) {
  const Passage m;
  const ParticleBelief belief = prior_at(m, 1.0, 1.5);
  Choices out;
  for (int seed = 1; seed <= seeds; ++seed) {
    auto planner = tree_testing::make_planner(solver, m, solver_params(solver, c),
                                              static_cast<std::uint64_t>(seed));
    if (planner->plan(belief, {0.0, episodes}, m.max_steps()) == Passage::kForward) ++out.forward;
    out.q_forward.push_back(planner->last_stats().root_q[Passage::kForward]);
  }
  std::printf("%s c %.0f, %lld episodes: FORWARD on %d of %d seeds\n", solver.c_str(), c,
              static_cast<long long>(episodes), out.forward, seeds);
  return out;
}

}  // namespace

TEST(PassageBaselines, POMCPEntersTheBandWithCNearTheRewardRange) {
  // Measured: c 1000 10 of 10, the paper's c 400 2 of 10.
  EXPECT_GE(plan_from_lane_one("pomcp", 1000.0, 3000, 10).forward, 9);
  EXPECT_LE(plan_from_lane_one("pomcp", 400.0, 3000, 10).forward, 4);
  // With more episodes Q̂(FORWARD) converges to the blind pass (measured 437-445).
  const Passage m;
  const double blind_pass = m.lane_value(m.cell_of(1.0, 1.5), 0);
  ASSERT_NEAR(blind_pass, 440.6, 0.05);
  const Choices long_run = plan_from_lane_one("pomcp", 1000.0, 30000, 5);
  EXPECT_EQ(long_run.forward, 5);
  for (double q : long_run.q_forward) EXPECT_NEAR(q, blind_pass, 25.0);
}

TEST(PassageBaselines, POMCPOWEntersTheBandWithCNearTheRewardRange) {
  // Measured: c 1000 8 of 10, the paper's c 500 1 of 10.
  EXPECT_GE(plan_from_lane_one("pomcpow", 1000.0, 3000, 10).forward, 7);
  EXPECT_LE(plan_from_lane_one("pomcpow", 500.0, 3000, 10).forward, 3);
}
