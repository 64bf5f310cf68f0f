// LABECOP's classes of identical histories (docs/labecop.md §Classes): the same
// per-depth statistics as one entry per episode, to rounding; the underflowed
// action that is visited; rollouts that end with the run.
#include <gtest/gtest.h>

#include <cmath>

#include "labecop/solvers/labecop.hpp"
#include "light_dark_1d/light_dark_1d.hpp"

using namespace labecop;

namespace {

ParticleBelief sample_belief(const Model& m, std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  return SirFilter(m, {n, 10.0}).initial_belief(rng);
}

void expect_close(double merged, double plain, const std::string& what) {
  // Sums of the same terms in another order: a few ulps per term.
  EXPECT_NEAR(merged, plain, 1e-12 * std::max(1.0, std::abs(plain))) << what;
}

}  // namespace

TEST(LabecopMerge, SameStatisticsAsOneEntryPerEpisode) {
  LightDark1D m;  // deterministic moves: episodes from one particle merge
  const ParticleBelief b = sample_belief(m, 50, 3);
  LabecopOptions o;
  o.c = 20.0;
  LabecopPlanner merged(m, o, 5);
  o.merge_histories = false;
  LabecopPlanner plain(m, o, 5);
  merged.plan(b, {0.0, 1500}, 60);
  plain.plan(b, {0.0, 1500}, 60);
  ASSERT_TRUE(merged.check_invariants().empty()) << merged.check_invariants();
  ASSERT_TRUE(plain.check_invariants().empty()) << plain.check_invariants();
  // Both sampled the same episodes (rounding never flipped a choice) ...
  std::vector<double> s1, s2;
  std::vector<int> a1, a2;
  for (std::uint32_t e = 0; e < plain.num_episodes(); ++e) {
    merged.stored_episode(e, s1, a1);
    plain.stored_episode(e, s2, a2);
    ASSERT_EQ(a1, a2) << e;
    ASSERT_EQ(s1, s2) << e;
  }
  // ... into fewer classes (4347 against 7311 here).
  EXPECT_LT(merged.num_classes() * 10, plain.num_classes() * 7) << merged.num_classes();
  for (int a = 0; a < m.num_actions(); ++a) expect_close(merged.root_q(a), plain.root_q(a), "Q");

  int checked = 0;
  for (std::uint32_t e = 0; e < plain.num_episodes(); e += 29) {
    plain.stored_episode(e, s2, a2);
    for (std::size_t depth = 1; depth <= std::min<std::size_t>(a2.size(), 5); ++depth) {
      const std::vector<int> prefix(a2.begin(), a2.begin() + static_cast<std::ptrdiff_t>(depth));
      for (double offset : {0.0, 3.1, 80.0}) {
        std::vector<double> obs;
        for (std::size_t i = 0; i < depth; ++i) obs.push_back(s2[i + 1] + offset);
        const BeliefStats x = merged.belief_stats(prefix, obs);
        const BeliefStats y = plain.belief_stats(prefix, obs);
        const std::string where = "episode " + std::to_string(e) + " depth " +
                                  std::to_string(depth) + " offset " + std::to_string(offset);
        EXPECT_EQ(x.nplus, y.nplus) << where;
        EXPECT_EQ(x.shift, y.shift) << where;  // a maximum: no rounding
        expect_close(x.wtot, y.wtot, where);
        for (std::size_t a = 0; a < y.wsum.size(); ++a) {
          expect_close(x.wsum[a], y.wsum[a], where);
          expect_close(x.ssum[a], y.ssum[a], where);
          EXPECT_EQ(x.underflowed[a], y.underflowed[a]) << where;
        }
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 100);
}

TEST(LabecopMerge, WithoutMergingEveryEpisodeIsItsOwnClass) {
  LightDark1D m;
  const ParticleBelief b = sample_belief(m, 50, 3);
  LabecopOptions o;
  o.c = 20.0;
  o.merge_histories = false;
  LabecopPlanner p(m, o, 5);
  p.plan(b, {0.0, 400}, 60);
  std::size_t steps = 0;
  std::vector<double> s;
  std::vector<int> a;
  for (std::uint32_t e = 0; e < p.num_episodes(); ++e) {
    p.stored_episode(e, s, a);
    steps += a.size();
  }
  EXPECT_EQ(p.num_classes(), steps);
}

TEST(LabecopUcb, AnUnderflowedActionIsVisitedAndTakenFirst) {
  BeliefStats st;
  st.reset(3);
  st.nplus = 10;
  st.wtot = 2.0;
  st.wsum = {1.0, 0.0, 1.0};
  st.ssum = {5.0, 0.0, 9.0};
  Rng rng(1);
  std::vector<int> ties;
  // W(b, 1) = 0 with no entry: unvisited, the episode ends with a leaf.
  ActionChoice choice = select_action(st, 1.0, rng, ties);
  EXPECT_EQ(choice.action, 1);
  EXPECT_TRUE(choice.unvisited);
  // W(b, 1) = 0 because every weight underflowed: visited, with an unbounded bonus.
  st.underflowed[1] = 1;
  for (int i = 0; i < 20; ++i) {
    choice = select_action(st, 1.0, rng, ties);
    EXPECT_EQ(choice.action, 1);
    EXPECT_FALSE(choice.unvisited);
  }
}

namespace {

// A walk on the integers without heuristic, so leaves are random rollouts; counts steps.
class CountingWalk final : public Model {
 public:
  mutable std::size_t steps = 0;
  std::string name() const override { return "counting_walk"; }
  int state_dim() const override { return 1; }
  int obs_dim() const override { return 1; }
  int num_actions() const override { return 2; }
  std::string action_name(int a) const override { return a ? "right" : "left"; }
  double discount() const override { return 0.95; }
  int max_steps() const override { return 100; }
  void sample_initial_state(Rng&, std::span<double> s) const override { s[0] = 0; }
  StepResult step(std::span<const double> s, int a, Rng&, std::span<double> sn,
                  std::span<double> o) const override {
    ++steps;
    sn[0] = s[0] + (a ? 1.0 : -1.0);
    o[0] = 0.0;
    return {sn[0], false};
  }
  double obs_log_density(std::span<const double>, int, std::span<const double>) const override {
    return 0.0;
  }
  bool is_observation_informative(int) const override { return false; }
  bool is_terminal(std::span<const double>) const override { return false; }
};

}  // namespace

TEST(LabecopPlan, RolloutsEndWithTheRun) {
  CountingWalk m;
  LabecopPlanner p(m, {}, 2);  // max_depth 90 from γ = 0.95
  const ParticleBelief b = sample_belief(m, 1, 1);
  for (const int steps_left : {1, 2, 3}) {
    m.steps = 0;
    p.plan(b, {0.0, 200}, steps_left);
    // Descent plus rollout never pass the steps left; without the cap a rollout takes up to 90.
    EXPECT_LE(m.steps, 200u * static_cast<std::size_t>(steps_left)) << steps_left;
    EXPECT_GE(m.steps, 200u) << steps_left;
  }
}
