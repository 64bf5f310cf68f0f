// LABECOP's episode reuse across real steps (docs/solvers.md §LABECOP.8): the kept episodes'
// weights are one SIR correction with the real observation scaled to the ESS, the new root's
// Q̂ is the old depth-2 belief's, the store's invariants hold, and with the option off, or for
// a belief update() did not prepare, nothing changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "labecop/config.hpp"
#include "labecop/error.hpp"
#include "labecop/experiment.hpp"
#include "labecop/scenarios.hpp"
#include "labecop/simulator.hpp"
#include "labecop/solvers/labecop.hpp"
#include "light_dark_1d/light_dark_1d.hpp"
#include "thread_count_runs.hpp"

using namespace labecop;

namespace {

ParticleBelief sample_belief(const Model& m, std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  return SirFilter(m, {n, 10.0}).initial_belief(rng);
}

LabecopOptions reuse_options(double min_ess) {
  LabecopOptions o;
  o.c = 20.0;
  o.reuse_episodes = true;
  o.min_reuse_ess = min_ess;
  return o;
}

void expect_rel(double x, double want, const std::string& what) {
  EXPECT_NEAR(x, want, 1e-11 * std::max(1.0, std::abs(want))) << what;
}

struct Episode {
  std::vector<double> states;
  std::vector<int> actions;
};

std::vector<Episode> episodes_of(const LabecopPlanner& p) {
  std::vector<Episode> out(p.num_episodes());
  for (std::uint32_t e = 0; e < out.size(); ++e) p.stored_episode(e, out[e].states, out[e].actions);
  return out;
}

// The informative action (not "declare") the root tried most.
int most_tried(const Model& m, const LabecopPlanner& p) {
  int best = -1;
  for (int a = 0; a < m.num_actions(); ++a)
    if (m.is_observation_informative(a) && (best < 0 || p.root_weight(a) > p.root_weight(best)))
      best = a;
  return best;
}

// The hand computation of the reused weights: w0 · Z(o* | s_2, a*) of every old episode that
// took a* first and goes on past depth 2, in episode order.
struct Expected {
  std::vector<std::uint32_t> episode;
  std::vector<double> w;  // w0 · Z
  double sum = 0.0, ess = 0.0;
};

Expected expected_weights(const Model& m, LabecopPlanner& p, int action, double o) {
  Expected x;
  const auto w0 = p.extract({}, {});
  const std::vector<Episode> eps = episodes_of(p);
  double sum2 = 0.0;
  for (std::uint32_t e = 0; e < eps.size(); ++e) {
    if (eps[e].actions.size() < 2 || eps[e].actions[0] != action) continue;
    const std::vector<double> s2(eps[e].states.begin() + 1, eps[e].states.begin() + 2);
    const std::vector<double> obs{o};
    const double w = std::exp(w0[e].second + m.obs_log_density(s2, action, obs));
    x.episode.push_back(e);
    x.w.push_back(w);
    x.sum += w;
    sum2 += w * w;
  }
  x.ess = x.sum * x.sum / sum2;
  return x;
}

}  // namespace

TEST(LabecopReuse, KeptWeightsAreOneSirCorrectionScaledToTheEss) {
  LightDark1D m;
  const ParticleBelief b = sample_belief(m, 50, 3);
  LabecopPlanner p(m, reuse_options(0.0), 5);
  p.plan(b, {0.0, 400}, 60);
  const int a = most_tried(m, p);
  const std::vector<Episode> old = episodes_of(p);
  // An observation near one kept state, so the weights differ but none is negligible.
  double o = 0.0;
  for (const Episode& e : old)
    if (e.actions.size() >= 2 && e.actions[0] == a) o = e.states[1] + 0.3;
  const Expected x = expected_weights(m, p, a, o);
  ASSERT_GE(x.episode.size(), 20u);
  const BeliefStats depth2 = p.belief_stats(std::vector<int>{a}, std::vector<double>{o});

  const ParticleBelief b2 = sample_belief(m, 40, 9);  // another particle count on purpose
  p.update(a, std::vector<double>{o}, b2);
  ASSERT_TRUE(p.check_invariants().empty()) << p.check_invariants();
  ASSERT_EQ(p.reused_episodes(), x.episode.size());
  expect_rel(p.reuse_ess(), x.ess, "ESS");
  EXPECT_GT(p.reuse_ess(), 1.5);
  EXPECT_LT(p.reuse_ess(), static_cast<double>(x.episode.size()) - 0.5);  // unequal weights

  // w0_k = ESS · ŵ_k, and each kept episode is the old one without its first step.
  const auto w0 = p.extract({}, {});
  ASSERT_EQ(w0.size(), x.episode.size());
  std::vector<double> states;
  std::vector<int> actions;
  for (std::size_t i = 0; i < w0.size(); ++i) {
    expect_rel(std::exp(w0[i].second), x.ess * x.w[i] / x.sum, "w0 " + std::to_string(i));
    p.stored_episode(static_cast<std::uint32_t>(i), states, actions);
    const Episode& e = old[x.episode[i]];
    EXPECT_EQ(states, std::vector<double>(e.states.begin() + 1, e.states.end())) << i;
    EXPECT_EQ(actions, std::vector<int>(e.actions.begin() + 1, e.actions.end())) << i;
  }
  // The new root's Q̂ and W are the old depth-2 belief's after (a*, o*), rescaled to the ESS.
  const double scale = std::exp(depth2.shift) * x.ess / x.sum;
  for (int c = 0; c < m.num_actions(); ++c) {
    const auto i = static_cast<std::size_t>(c);
    expect_rel(p.root_weight(c), depth2.wsum[i] * scale, "W(b', a) " + std::to_string(c));
    if (depth2.wsum[i] > 0.0)
      expect_rel(p.root_q(c), depth2.ssum[i] / depth2.wsum[i], "Q " + std::to_string(c));
    else
      EXPECT_TRUE(std::isnan(p.root_q(c))) << c;
  }

  // The next step plans on top: fresh episodes start at b2's particles with w0 = 1.
  p.plan(b2, {0.0, 100}, 59);
  EXPECT_EQ(p.last_stats().reused_episodes, static_cast<std::int64_t>(x.episode.size()));
  ASSERT_TRUE(p.check_invariants().empty()) << p.check_invariants();
  ASSERT_EQ(p.num_episodes(), x.episode.size() + 100);
  const auto all = p.extract({}, {});
  for (std::size_t e = x.episode.size(); e < all.size(); ++e) {
    EXPECT_EQ(all[e].second, 0.0) << e;
    p.stored_episode(static_cast<std::uint32_t>(e), states, actions);
    bool is_particle = false;
    for (std::size_t i = 0; i < b2.size(); ++i) is_particle |= b2.state(i)[0] == states[0];
    EXPECT_TRUE(is_particle) << e;
  }
}

TEST(LabecopReuse, WeightedBeliefGetsTheMeanFreshWeight) {
  LightDark1D m;
  LabecopPlanner p(m, reuse_options(0.0), 7);
  p.plan(sample_belief(m, 50, 4), {0.0, 400}, 60);
  const int a = most_tried(m, p);
  const Expected x = expected_weights(m, p, a, 2.0);
  ParticleBelief b2(1);
  const ParticleBelief base = sample_belief(m, 30, 8);
  double mean_w0 = 0.0;
  for (std::size_t i = 0; i < base.size(); ++i) {
    // A function of the state (the sample has repeated states); the heaviest is 3 here.
    const double lw = 3.0 - 0.05 * std::abs(base.state(i)[0] - base.state(0)[0]);
    b2.push_back(base.state(i), lw);
    mean_w0 += std::exp(lw - 3.0) / static_cast<double>(base.size());
  }
  p.update(a, std::vector<double>{2.0}, b2);
  ASSERT_TRUE(p.check_invariants().empty()) << p.check_invariants();
  // The reused set weighs as much as ESS fresh episodes would on average.
  double kept = 0.0;
  for (const auto& [e, lw] : p.extract({}, {})) kept += std::exp(lw);
  expect_rel(kept, x.ess * mean_w0, "reused mass");
  p.plan(b2, {0.0, 60}, 59);
  ASSERT_TRUE(p.check_invariants().empty()) << p.check_invariants();
  const auto all = p.extract({}, {});
  std::vector<double> states;
  std::vector<int> actions;
  for (std::size_t e = x.episode.size(); e < all.size(); ++e) {
    p.stored_episode(static_cast<std::uint32_t>(e), states, actions);
    for (std::size_t i = 0; i < b2.size(); ++i)
      if (b2.state(i)[0] == states[0]) {
        EXPECT_EQ(all[e].second, b2.log_weight(i) - 3.0) << e;
      }
  }
}

TEST(LabecopReuse, BelowTheMinimumEssNothingIsKept) {
  LightDark1D m;
  const ParticleBelief b = sample_belief(m, 50, 3);
  const ParticleBelief b2 = sample_belief(m, 50, 4);
  LabecopPlanner p(m, reuse_options(1e9), 5);
  LabecopPlanner fresh(m, reuse_options(1e9), 5);
  p.plan(b, {0.0, 300}, 60);
  fresh.plan(b, {0.0, 300}, 60);
  const int a = most_tried(m, p);
  p.update(a, std::vector<double>{1.0}, b2);
  EXPECT_EQ(p.reused_episodes(), 0u);
  EXPECT_GT(p.reuse_ess(), 1.0);
  EXPECT_LT(p.reuse_ess(), 1e9);
  p.plan(b2, {0.0, 200}, 59);
  fresh.plan(b2, {0.0, 200}, 59);
  EXPECT_EQ(p.last_stats().reused_episodes, 0);
  EXPECT_EQ(p.num_episodes(), 200u);
  for (int c = 0; c < m.num_actions(); ++c) {
    const double x = p.root_q(c), y = fresh.root_q(c);
    EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << c;
  }
}

// plan() reuses only what update() prepared: not with the option off, not for another belief
// or another step, not after reset(); each of these is the planner that never saw update().
TEST(LabecopReuse, OnlyThePreparedBeliefAndStepReuse) {
  LightDark1D m;
  const ParticleBelief b = sample_belief(m, 50, 3);
  const ParticleBelief b2 = sample_belief(m, 50, 4);
  const ParticleBelief b3 = sample_belief(m, 50, 5);
  struct Case {
    const char* what;
    bool reuse;
    const ParticleBelief* next;
    int steps_left;
    bool reset;
  };
  for (const Case& k :
       {Case{"reuse off", false, &b2, 59, false}, Case{"another belief", true, &b3, 59, false},
        Case{"another step", true, &b2, 58, false}, Case{"reset", true, &b2, 59, true}}) {
    LabecopOptions o = reuse_options(0.0);
    o.reuse_episodes = k.reuse;
    LabecopPlanner p(m, o, 5);
    LabecopPlanner never(m, o, 5);
    p.plan(b, {0.0, 300}, 60);
    never.plan(b, {0.0, 300}, 60);
    p.update(most_tried(m, p), std::vector<double>{1.0}, b2);
    if (k.reset) p.reset();
    const int x = p.plan(*k.next, {0.0, 300}, k.steps_left);
    const int y = never.plan(*k.next, {0.0, 300}, k.steps_left);
    EXPECT_EQ(x, y) << k.what;
    EXPECT_EQ(p.last_stats().reused_episodes, 0) << k.what;
    EXPECT_EQ(p.num_episodes(), never.num_episodes()) << k.what;
    for (int c = 0; c < m.num_actions(); ++c) {
      const double qx = p.root_q(c), qy = never.root_q(c);
      EXPECT_TRUE(qx == qy || (std::isnan(qx) && std::isnan(qy))) << k.what << " " << c;
    }
  }
}

// Depth cap (docs/solvers.md §LABECOP.8): a kept episode is one step shorter, so it fits under
// the next step's limit min(max_depth, steps left) without truncation.
TEST(LabecopReuse, KeptEpisodesFitTheNextDepthLimit) {
  LightDark1D m;
  const ParticleBelief b = sample_belief(m, 50, 3);
  LabecopPlanner p(m, reuse_options(0.0), 5);
  std::vector<double> states;
  std::vector<int> actions;
  for (int steps_left = 4; steps_left >= 2; --steps_left) {
    p.plan(b, {0.0, 300}, steps_left);
    if (steps_left < 4) {
      EXPECT_GT(p.last_stats().reused_episodes, 0) << steps_left;
    }
    for (std::uint32_t e = 0; e < p.num_episodes(); ++e) {
      p.stored_episode(e, states, actions);
      EXPECT_LE(actions.size(), static_cast<std::size_t>(steps_left)) << e;
    }
    ASSERT_TRUE(p.check_invariants().empty()) << p.check_invariants();
    p.update(most_tried(m, p), std::vector<double>{5.0}, b);
    EXPECT_GT(p.reused_episodes(), 0u) << steps_left;
  }
}

TEST(LabecopReuse, SameSeedSameRunsAndEpisodesAreReused) {
  LightDark1D m;
  SimOptions sim;
  sim.budget = {0.0, 300};
  sim.particles = 200;
  sim.max_steps = 15;
  sim.record_trace = true;
  RunResult r[2];
  for (RunResult& x : r) {
    LabecopPlanner p(m, reuse_options(10.0), 1);
    x = simulate_run(m, p, sim, 21);
  }
  EXPECT_EQ(r[0].discounted_return, r[1].discounted_return);
  ASSERT_EQ(r[0].trace.size(), r[1].trace.size());
  std::int64_t reused = 0;
  for (std::size_t t = 0; t < r[0].trace.size(); ++t) {
    EXPECT_EQ(r[0].trace[t].action, r[1].trace[t].action) << t;
    EXPECT_EQ(r[0].trace[t].plan.reused_episodes, r[1].trace[t].plan.reused_episodes) << t;
    reused += r[0].trace[t].plan.reused_episodes;
  }
  EXPECT_EQ(r[0].trace[0].plan.reused_episodes, 0);
  EXPECT_GT(reused, 0);
}

TEST(LabecopReuse, ExperimentRunnerGivesTheSameRunsOnOneAndTwoThreads) {
  run_testing::expect_same_runs_on_one_and_two_threads(R"(
[model]
scenario = "light_dark_1d"

[[solver]]
name = "labecop"
c = 20
reuse_episodes = true
min_reuse_ess = 5

[planning]
time_s = 0
episodes = 150
particles = 100

[experiment]
runs = 3
seed = 4
max_steps = 8
)",
                                                       3);
}

TEST(LabecopReuse, OptionsAreValidated) {
  const SolverInfo* info = nullptr;
  for (const SolverInfo& s : builtin_solvers())
    if (s.name == "labecop") info = &s;
  ASSERT_NE(info, nullptr);
  const Params defaults = Params().resolved(info->params, "labecop");
  EXPECT_EQ(defaults.boolean("reuse_episodes"), false);
  EXPECT_EQ(defaults.real("min_reuse_ess"), 10.0);
  Params p;
  p.set("min_reuse_ess", ParamValue(-1.0));
  try {
    (void)p.resolved(info->params, "labecop");
    FAIL() << "negative min_reuse_ess accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("min_reuse_ess"), std::string::npos) << e.what();
  }
}
