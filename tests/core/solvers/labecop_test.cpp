#include "labecop/solvers/labecop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "labecop/simulator.hpp"
#include "light_dark_1d/light_dark_1d.hpp"

using namespace labecop;

namespace {

ParticleBelief sample_belief(const Model& m, std::size_t n, std::uint64_t seed) {
  SirFilter f(m, {n, 10.0});
  Rng rng(seed);
  return f.initial_belief(rng);
}

// Depth-counting chain: the state is the step index t, terminal at t = 3;
// rewards r(t, a) from a table; the observation is uninformative, so every
// weight is 1 and LABECOP is open-loop UCT over action sequences (docs/solvers.md §LABECOP.9).
class Chain final : public Model, public LeafHeuristic {
 public:
  static constexpr double kReward[3][2] = {{1.0, 0.0}, {0.0, 2.0}, {0.5, -1.0}};
  std::string name() const override { return "chain"; }
  int state_dim() const override { return 1; }
  int obs_dim() const override { return 1; }
  int num_actions() const override { return 2; }
  std::string action_name(int a) const override { return a ? "b" : "a"; }
  double discount() const override { return 0.9; }
  int max_steps() const override { return 10; }
  void sample_initial_state(Rng&, std::span<double> s) const override { s[0] = 0; }
  StepResult step(std::span<const double> s, int a, Rng&, std::span<double> sn,
                  std::span<double> o) const override {
    const int t = static_cast<int>(s[0]);
    sn[0] = t + 1;
    o[0] = 0;
    return {kReward[t][a], t + 1 == 3};
  }
  double obs_log_density(std::span<const double>, int, std::span<const double>) const override {
    return 0.0;
  }
  bool is_observation_informative(int) const override { return false; }
  bool is_terminal(std::span<const double> s) const override { return s[0] >= 3; }
  double heuristic(std::span<const double> s, int, int) const override {
    return s[0] >= 3 ? 0.0 : 0.25 * (s[0] + 1);
  }
};

}  // namespace

TEST(LabecopUcb, PicksTheLargestUpperBound) {
  BeliefStats st;
  st.reset(2);
  st.shift = 0;
  st.wsum = {2.0, 1.0};
  st.ssum = {10.0, 4.0};  // Q = 5 and 4
  st.wtot = 3.0;
  st.nplus = 3;
  Rng rng(1);
  std::vector<int> ties;
  // Scores: 5 + c·sqrt(ln 3 / 2) against 4 + c·sqrt(ln 3); they cross at c ≈ 3.26.
  for (double c : {0.0, 1.0, 3.0}) {
    const auto choice = select_action(st, c, rng, ties);
    EXPECT_EQ(choice.action, 0) << c;
    EXPECT_FALSE(choice.unvisited);
  }
  EXPECT_EQ(select_action(st, 3.5, rng, ties).action, 1);
  // An entry that ends at this belief counts in W(b) and N+ (decision D4, docs/solvers.md
  // §LABECOP.4): W̃ = W(b,a)/W(b)·N+ = wsum here, but ln N+ grows: 5 + 3·sqrt(ln4/2) = 7.50 < 4 +
  // 3·sqrt(ln 4) = 7.53.
  st.wtot = 4.0;
  st.nplus = 4;
  EXPECT_EQ(select_action(st, 3.0, rng, ties).action, 1);
}

TEST(LabecopUcb, ChoiceIsInvariantToTheWeightScale) {
  // Weights far below 1e-300 (likelihood products below 1e-400 are kept as
  // log-weights and shifted) give the same choice as their unit-scale twins.
  BeliefStats st;
  st.reset(3);
  st.shift = 0;
  st.wsum = {2.0, 1.0, 3.0};
  st.ssum = {10.0, 4.5, 9.0};
  st.wtot = 6.0;
  st.nplus = 6;
  BeliefStats tiny = st;
  for (auto* v : {&tiny.wsum, &tiny.ssum})
    for (double& x : *v) x *= 1e-300;
  tiny.wtot *= 1e-300;
  std::vector<int> ties;
  for (double c : {0.5, 2.0, 8.0}) {
    Rng r1(9), r2(9);
    EXPECT_EQ(select_action(st, c, r1, ties).action, select_action(tiny, c, r2, ties).action);
  }
}

TEST(LabecopUcb, UnvisitedActionsComeFirstAndAtRandom) {
  BeliefStats st;
  st.reset(3);
  st.shift = 0;
  st.wsum = {0.0, 5.0, 0.0};
  st.ssum = {0.0, 100.0, 0.0};
  st.wtot = 5.0;
  st.nplus = 5;
  Rng rng(2);
  std::vector<int> ties;
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 2000; ++i) {
    const auto choice = select_action(st, 1.0, rng, ties);
    EXPECT_TRUE(choice.unvisited);
    ++counts[choice.action];
  }
  EXPECT_EQ(counts[1], 0);
  EXPECT_NEAR(counts[0], 1000, 100);
  // N+ = 0 makes every action unvisited.
  st.wsum = {1.0, 1.0, 1.0};
  st.nplus = 0;
  int seen[3] = {0, 0, 0};
  for (int i = 0; i < 300; ++i) {
    const auto choice = select_action(st, 1.0, rng, ties);
    EXPECT_TRUE(choice.unvisited);
    ++seen[choice.action];
  }
  for (int s : seen) EXPECT_GT(s, 50);
}

TEST(LabecopBackup, FoldsTheOwnSampleWithItsWeight) {
  BeliefStats st;
  st.reset(2);
  st.shift = 0.0;
  st.wsum = {1.0, 2.0};
  st.ssum = {10.0, 8.0};  // Q̂ = 10 and 4
  // Own sample at a = 1 with weight 2 and value 10: Q̂⁺(1) = (8 + 20) / 4 = 7 < 10.
  EXPECT_DOUBLE_EQ(backed_up_max(st, 1, std::log(2.0), 10.0), 10.0);
  // Weight 8, value 20: (8 + 160) / 10 = 16.8.
  EXPECT_NEAR(backed_up_max(st, 1, std::log(8.0), 20.0), 16.8, 1e-12);
  // The same with a huge shift: exp(self - shift) must not overflow.
  st.shift = 1000.0;
  EXPECT_NEAR(backed_up_max(st, 1, 1000.0 + std::log(8.0), 20.0), 16.8, 1e-12);
  // An own weight 800 log-units above every stored one dominates completely.
  EXPECT_DOUBLE_EQ(backed_up_max(st, 1, 1800.0, 20.0), 20.0);
  // No stored weight at all (N+ = 0): Q̂⁺ is the own value.
  BeliefStats empty;
  empty.reset(2);
  EXPECT_DOUBLE_EQ(backed_up_max(empty, 0, 3.0, -7.5), -7.5);
}

namespace {

// Recomputes every stored episode's values from scratch, in insertion order,
// with weights 1 (the Chain model), and returns the root Q per action.
std::vector<double> brute_force_root_q(LabecopPlanner& p, const Chain& m, bool bellman_max) {
  const double g = m.discount();
  struct Ep {
    std::vector<int> actions;
    std::vector<double> v;  // v[i] = V(h_(i+1))
  };
  std::vector<Ep> eps;
  std::vector<double> states;
  std::vector<int> actions;
  for (std::uint32_t e = 0; e < p.num_episodes(); ++e) {
    p.stored_episode(e, states, actions);
    const int len = static_cast<int>(actions.size());
    Ep ep{actions, std::vector<double>(static_cast<std::size_t>(len), 0.0)};
    const double last = states.back();
    double next = last >= 3 ? 0.0 : 0.25 * (last + 1);
    for (int i = len - 1; i >= 0; --i) {
      double x = next;
      if (i < len - 1 && bellman_max) {
        // Belief at depth i+2: earlier episodes sharing actions[0..i]; group by
        // their action at depth i+2, add the own sample, take the best mean.
        double sum[2] = {0, 0}, cnt[2] = {0, 0};
        for (const Ep& o : eps) {
          if (static_cast<int>(o.actions.size()) <= i + 1) continue;
          if (!std::equal(o.actions.begin(), o.actions.begin() + i + 1, actions.begin())) continue;
          sum[o.actions[static_cast<std::size_t>(i + 1)]] += o.v[static_cast<std::size_t>(i + 1)];
          cnt[o.actions[static_cast<std::size_t>(i + 1)]] += 1;
        }
        sum[actions[static_cast<std::size_t>(i + 1)]] += next;
        cnt[actions[static_cast<std::size_t>(i + 1)]] += 1;
        x = -INFINITY;
        for (int a = 0; a < 2; ++a)
          if (cnt[a] > 0) x = std::max(x, sum[a] / cnt[a]);
      }
      const double v = Chain::kReward[i][actions[static_cast<std::size_t>(i)]] + g * x;
      ep.v[static_cast<std::size_t>(i)] = v;
      next = v;
    }
    eps.push_back(ep);
  }
  std::vector<double> q(2, 0.0), n(2, 0.0);
  for (const Ep& e : eps) {
    q[static_cast<std::size_t>(e.actions[0])] += e.v[0];
    n[static_cast<std::size_t>(e.actions[0])] += 1;
  }
  for (int a = 0; a < 2; ++a) q[static_cast<std::size_t>(a)] /= n[static_cast<std::size_t>(a)];
  return q;
}

}  // namespace

TEST(LabecopBackup, BothModesMatchABruteForceReplayOnAChain) {
  Chain m;
  for (bool bm : {true, false}) {
    LabecopOptions o;
    o.c = 2.0;
    o.bellman_max = bm;
    LabecopPlanner p(m, o, 7);
    const ParticleBelief b = sample_belief(m, 1, 1);
    p.plan(b, {0.0, 200}, 10);
    ASSERT_EQ(p.num_episodes(), 200u);
    const auto q = brute_force_root_q(p, m, bm);
    EXPECT_NEAR(p.root_q(0), q[0], 1e-12) << (bm ? "bellman_max" : "monte_carlo");
    EXPECT_NEAR(p.root_q(1), q[1], 1e-12) << (bm ? "bellman_max" : "monte_carlo");
    EXPECT_TRUE(p.check_invariants().empty()) << p.check_invariants();
    // Z is constant, so every extracted weight is 1 and W̃(b, a) is a count:
    // the belief after action 0 holds one entry per episode that took it.
    std::vector<double> states;
    std::vector<int> actions;
    std::size_t with_prefix = 0;
    for (std::uint32_t e = 0; e < p.num_episodes(); ++e) {
      p.stored_episode(e, states, actions);
      with_prefix += actions[0] == 0;
    }
    const std::vector<int> prefix = {0};
    const std::vector<double> obs = {0.0};
    const auto extracted = p.extract(prefix, obs);
    EXPECT_EQ(extracted.size(), with_prefix);
    for (const auto& [episode, lw] : extracted) EXPECT_EQ(lw, 0.0);
    EXPECT_EQ(p.root_weight(0), static_cast<double>(with_prefix));
  }
}

TEST(LabecopBackup, FirstTwoEpisodesByHand) {
  // Episode 1: N+ = 0 at the root, a random action a, one step, leaf h(s=1) =
  // 0.5: V_1 = r(0, a) + 0.9 · 0.5. Episode 2 takes the other action likewise.
  Chain m;
  LabecopPlanner p(m, {}, 3);
  const ParticleBelief b = sample_belief(m, 1, 1);
  p.plan(b, {0.0, 2}, 10);
  EXPECT_DOUBLE_EQ(p.root_q(0), 1.0 + 0.9 * 0.5);
  EXPECT_DOUBLE_EQ(p.root_q(1), 0.0 + 0.9 * 0.5);
  EXPECT_EQ(p.root_weight(0), 1.0);
  EXPECT_EQ(p.root_weight(1), 1.0);
  // Episode 3 (UCB at the root picks a = 0, Q 1.45 vs 0.45 with equal bonus),
  // then at depth 2 the only entry has ended there (N+ = 1, no action weight):
  // a random action a2 and a leaf at t = 2 with h = 0.75.
  // Bellman max: V_2 = r(1, a2) + 0.9·0.75; V_1 = 1 + 0.9·V_2.
  p.plan(b, {0.0, 3}, 10);
  const double v_a2_0 = 1.0 + 0.9 * (0.0 + 0.9 * 0.75);
  const double v_a2_1 = 1.0 + 0.9 * (2.0 + 0.9 * 0.75);
  const double q0 = p.root_q(0);
  EXPECT_TRUE(std::abs(q0 - (1.45 + v_a2_0) / 2) < 1e-12 ||
              std::abs(q0 - (1.45 + v_a2_1) / 2) < 1e-12)
      << q0;
}

TEST(LabecopTrie, InvariantsHoldAfterManyEpisodes) {
  LightDark1D m;
  LabecopOptions o;
  o.c = 20.0;
  LabecopPlanner p(m, o, 11);
  const ParticleBelief b = sample_belief(m, 200, 2);
  p.begin(b, 100);
  for (int i = 0; i < 3000; ++i) {
    p.sample_episode();
    if (i % 500 == 0) {
      ASSERT_TRUE(p.check_invariants().empty()) << i << p.check_invariants();
    }
  }
  EXPECT_TRUE(p.check_invariants().empty()) << p.check_invariants();
  EXPECT_EQ(p.num_episodes(), 3000u);
  EXPECT_GT(p.num_nodes(), 10u);
}

namespace {
// Brute force (docs/solvers.md §LABECOP.9): filter all stored episodes by the action prefix and
// multiply the likelihoods of the given observations from scratch.
std::map<std::uint32_t, double> brute_force_extract(LabecopPlanner& p, const Model& m,
                                                    const std::vector<int>& acts,
                                                    const std::vector<double>& obs) {
  std::map<std::uint32_t, double> out;
  std::vector<double> states;
  std::vector<int> actions;
  for (std::uint32_t e = 0; e < p.num_episodes(); ++e) {
    p.stored_episode(e, states, actions);
    if (actions.size() < acts.size()) continue;
    if (!std::equal(acts.begin(), acts.end(), actions.begin())) continue;
    double lw = 0.0;  // unweighted root
    for (std::size_t i = 0; i < acts.size(); ++i)
      if (m.is_observation_informative(acts[i]))
        lw += m.obs_log_density({&states[i + 1], 1}, acts[i], {&obs[i], 1});
    if (lw > -INFINITY) out[e] = lw;
  }
  return out;
}
}  // namespace

TEST(LabecopExtraction, EqualsBruteForceReweighting) {
  LightDark1D m;
  LabecopOptions o;
  o.c = 20.0;
  LabecopPlanner p(m, o, 5);
  const ParticleBelief b = sample_belief(m, 100, 3);
  p.plan(b, {0.0, 2000}, 100);
  // Prefixes that many episodes share, with ordinary and extreme observations
  // (o = 500 makes the likelihood products far below 1e-400).
  std::vector<double> sts;
  std::vector<int> acts;
  int checked = 0;
  for (std::uint32_t e = 0; e < p.num_episodes() && checked < 40; e += 37) {
    p.stored_episode(e, sts, acts);
    for (std::size_t depth = 1; depth <= std::min<std::size_t>(acts.size(), 4); ++depth) {
      std::vector<int> prefix(acts.begin(), acts.begin() + static_cast<std::ptrdiff_t>(depth));
      for (double base : {0.0, 7.3, 500.0}) {
        std::vector<double> obs;
        for (std::size_t i = 0; i < depth; ++i)
          obs.push_back(sts[i + 1] + base + 0.1 * static_cast<double>(i));
        const auto trie = p.extract(prefix, obs);
        const auto brute = brute_force_extract(p, m, prefix, obs);
        ASSERT_EQ(trie.size(), brute.size());
        for (const auto& [episode, lw] : trie) {
          ASSERT_TRUE(brute.count(episode));
          ASSERT_TRUE(std::isfinite(lw));
          EXPECT_NEAR(lw, brute.at(episode), 1e-9 * std::max(1.0, std::abs(lw)));
        }
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 40);
}

TEST(LabecopPlan, SameSeedSameEpisodes) {
  LightDark1D m;
  const ParticleBelief b = sample_belief(m, 300, 4);
  LabecopOptions o;
  o.c = 20.0;
  LabecopPlanner p1(m, o, 99), p2(m, o, 99), p3(m, o, 100);
  const int a1 = p1.plan(b, {0.0, 1500}, 100);
  const int a2 = p2.plan(b, {0.0, 1500}, 100);
  p3.plan(b, {0.0, 1500}, 100);
  EXPECT_EQ(a1, a2);
  for (int a = 0; a < 5; ++a) {
    EXPECT_EQ(p1.last_stats().root_weight[static_cast<std::size_t>(a)],
              p2.last_stats().root_weight[static_cast<std::size_t>(a)]);
    const double q1 = p1.root_q(a), q2 = p2.root_q(a);
    EXPECT_TRUE(q1 == q2 || (std::isnan(q1) && std::isnan(q2)));
  }
  EXPECT_EQ(p1.last_stats().max_depth_reached, p2.last_stats().max_depth_reached);
  bool differs = false;
  for (int a = 0; a < 5; ++a) differs |= p1.root_weight(a) != p3.root_weight(a);
  EXPECT_TRUE(differs) << "another seed should sample other episodes";
}

TEST(LabecopPlan, EpisodeBudgetIsExactAndStatsAreFilled) {
  LightDark1D m;
  const ParticleBelief b = sample_belief(m, 100, 4);
  LabecopOptions o;
  o.c = 20.0;
  LabecopPlanner p(m, o, 1);
  const int a = p.plan(b, {0.0, 777}, 100);
  const PlanStats& st = p.last_stats();
  EXPECT_EQ(st.episodes, 777);
  EXPECT_EQ(st.action, a);
  EXPECT_FALSE(st.fallback_action);
  EXPECT_GE(st.max_depth_reached, 2);
  double total = 0.0;
  for (double w : st.root_weight) total += w;
  EXPECT_EQ(total, 777.0);  // every root weight is 1 and no root sample is terminal
  // With the whole b0 spread over -30..30, declaring (-100 likely) is worst.
  for (int x = 0; x < 5; ++x)
    if (x != LightDark1D::kDeclare) {
      EXPECT_GT(st.root_q[static_cast<std::size_t>(x)], st.root_q[LightDark1D::kDeclare]);
    }
}

TEST(LabecopPlan, DepthNeverPassesTheStepsLeft) {
  LightDark1D m;
  const ParticleBelief b = sample_belief(m, 100, 4);
  LabecopPlanner p(m, {}, 1);
  p.plan(b, {0.0, 500}, 3);
  EXPECT_LE(p.last_stats().max_depth_reached, 3);
  LabecopOptions o;
  o.max_depth = 2;
  LabecopPlanner q(m, o, 1);
  q.plan(b, {0.0, 500}, 100);
  EXPECT_LE(q.last_stats().max_depth_reached, 2);
}
