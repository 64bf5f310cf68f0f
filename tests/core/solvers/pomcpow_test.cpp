#include "solvers/pomcpow.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <vector>

#include "labecop/registry.hpp"
#include "labecop/simulator.hpp"
#include "light_dark_1d/light_dark_1d.hpp"
#include "run_summary.hpp"
#include "tiger/tiger.hpp"
#include "tiger_oracle.hpp"

using namespace labecop;

namespace {

ParticleBelief initial_belief(const Model& m, std::size_t n, std::uint64_t seed) {
  SirFilter filter(m, {n, 10.0});
  Rng rng(seed);
  return filter.initial_belief(rng);
}

PomcpowOptions light_dark_options(double k_o) {
  PomcpowOptions o;
  o.c = 80.0;
  o.k_o = k_o;
  o.alpha_o = 0.01;
  return o;
}

// The best open-loop policy of LightDark1D (a fixed action sequence). Under
// one, the belief is the image of b0 = U{-30..30} under clamped shifts: the
// integers lo..hi, one particle each except the clamped masses at the two
// ends. A breadth-first search over these images finds, for each, the fewest
// moves that reach it; declaring there is the best sequence through it.
double best_open_loop_light_dark(const LightDark1D& m, int max_steps) {
  struct Image {
    int lo, hi, m_lo, m_hi;  // m_hi unused when lo == hi
  };
  auto key = [](const Image& b) {
    return (std::uint64_t(b.lo + 64) << 24) | (std::uint64_t(b.hi + 64) << 16) |
           (std::uint64_t(b.m_lo) << 8) | std::uint64_t(b.m_hi);
  };
  auto shift = [](const Image& b, int a) {
    // Expand to (position, mass), shift and clamp, merge the ends again.
    int mass[121] = {};
    for (int x = b.lo; x <= b.hi; ++x) {
      const int w = x == b.lo ? b.m_lo : (x == b.hi ? b.m_hi : 1);
      mass[std::clamp(x + a, -60, 60) + 60] += w;
    }
    Image out{std::clamp(b.lo + a, -60, 60), std::clamp(b.hi + a, -60, 60), 0, 0};
    out.m_lo = mass[out.lo + 60];
    out.m_hi = out.lo == out.hi ? 0 : mass[out.hi + 60];
    return out;
  };
  const double g = m.discount();
  double best = -(1 - std::pow(g, max_steps)) / (1 - g);  // never declare
  std::vector<Image> level{{-30, 30, 1, 1}};
  std::set<std::uint64_t> seen{key(level[0])};
  for (int n = 0; n < max_steps && !level.empty(); ++n) {
    std::vector<Image> next;
    for (const Image& b : level) {
      int at_zero = 0;
      if (b.lo == 0)
        at_zero = b.m_lo;
      else if (b.hi == 0)
        at_zero = b.m_hi;
      else if (b.lo < 0 && 0 < b.hi)
        at_zero = 1;
      const double p0 = at_zero / 61.0;
      best = std::max(best, -(1 - std::pow(g, n)) / (1 - g) + std::pow(g, n) * (200 * p0 - 100));
      for (int a : {-10, -1, 1, 10}) {
        const Image c = shift(b, a);
        if (seen.insert(key(c)).second) next.push_back(c);
      }
    }
    level.swap(next);
  }
  return best;
}

}  // namespace

TEST(Pomcpow, WideningGivesFloorKPlusOneChildrenAtAlpha001) {
  LightDark1D m;
  const ParticleBelief b = initial_belief(m, 1000, 1);
  for (auto [k_o, expected] : {std::pair{3.25, 4}, std::pair{1.0, 2}}) {
    PomcpowPlanner planner(m, light_dark_options(k_o), 7);
    planner.plan(b, Budget{0.0, 3000}, 100);
    const PlanStats& st = planner.last_stats();
    for (int a = 0; a < 5; ++a) {
      if (a == LightDark1D::kDeclare) {
        // A fixed observation: the exact-equality map keeps one child, and
        // every widening visit is a generation event of that child.
        EXPECT_EQ(planner.root_observation_children(a), 1);
        EXPECT_EQ(planner.root_generated_count(a), static_cast<std::int64_t>(st.root_weight[2]));
        continue;
      }
      ASSERT_GE(st.root_weight[static_cast<std::size_t>(a)], expected) << "action " << a;
      // Continuous observations never repeat: one child per generation event.
      EXPECT_EQ(planner.root_observation_children(a), expected) << "k_o " << k_o << " a " << a;
      EXPECT_EQ(planner.root_generated_count(a), expected);
    }
  }
}

TEST(Pomcpow, DepthCapRule) {
  LightDark1D m;
  const ParticleBelief b = initial_belief(m, 1000, 2);
  // Cut by the run: one step left, so a move is worth exactly its -1.
  PomcpowPlanner last_step(m, light_dark_options(3.25), 3);
  last_step.plan(b, Budget{0.0, 500}, 1);
  for (int a : {0, 1, 3, 4}) EXPECT_EQ(last_step.last_stats().root_q[std::size_t(a)], -1.0);
  EXPECT_EQ(last_step.last_stats().max_depth_reached, 1);
  // Cut by the solver's own max_depth: the heuristic V*(s') fills in.
  PomcpowOptions shallow = light_dark_options(3.25);
  shallow.max_depth = 1;
  PomcpowPlanner capped(m, shallow, 3);
  capped.plan(b, Budget{0.0, 500}, 100);
  EXPECT_EQ(capped.max_depth(), 1);
  for (int a : {0, 1, 3, 4}) {
    const double q = capped.last_stats().root_q[std::size_t(a)];
    EXPECT_GT(q, -1.0 + 0.95 * 50.0);  // V* >= 50 on [-40, 40]
    EXPECT_LT(q, -1.0 + 0.95 * 100.0);
  }
  // Default cap: ceil(ln 0.01 / ln 0.95) = 90.
  PomcpowPlanner deflt(m, light_dark_options(3.25), 3);
  EXPECT_EQ(deflt.max_depth(), 90);
}

TEST(Pomcpow, SameSeedAndEpisodeBudgetGiveIdenticalRuns) {
  LightDark1D m;
  SimOptions opt;
  opt.budget.episodes = 300;
  opt.particles = 500;
  std::vector<double> returns[2];
  std::vector<double> q[2];
  for (int rep = 0; rep < 2; ++rep)
    for (std::uint64_t run = 0; run < 3; ++run) {
      PomcpowPlanner planner(m, light_dark_options(3.25), RunSeeds::of(run).planner);
      opt.record_trace = true;
      const RunResult r = simulate_run(m, planner, opt, run);
      ASSERT_EQ(r.terminal_reason, "terminal") << r.error;
      returns[rep].push_back(r.discounted_return);
      for (const auto& step : r.trace)
        q[rep].insert(q[rep].end(), step.plan.root_q.begin(), step.plan.root_q.end());
    }
  EXPECT_EQ(returns[0], returns[1]);
  ASSERT_EQ(q[0].size(), q[1].size());
  for (std::size_t i = 0; i < q[0].size(); ++i)
    if (!std::isnan(q[0][i])) {
      EXPECT_EQ(q[0][i], q[1][i]);
    }
}

TEST(Pomcpow, FallbackWhenEveryRootSampleIsTerminal) {
  LightDark1D m;
  ParticleBelief b(1);
  const double done = m.terminal_state();
  b.push_back({&done, 1});
  PomcpowPlanner planner(m, light_dark_options(3.25), 1);
  const int a = planner.plan(b, Budget{0.0, 50}, 10);
  EXPECT_GE(a, 0);
  EXPECT_LT(a, 5);
  EXPECT_TRUE(planner.last_stats().fallback_action);
  EXPECT_EQ(planner.last_stats().terminal_samples, 50);
  EXPECT_EQ(planner.last_stats().episodes, 50);
}

TEST(Pomcpow, RegisteredWithTheSpecParameters) {
  Registry reg;
  const SolverInfo* info = reg.find_solver("pomcpow");
  ASSERT_NE(info, nullptr);
  for (const char* name : {"c", "k_o", "alpha_o", "max_depth"})
    EXPECT_NE(find_param(info->params, name), nullptr) << name;
  LightDark1D m;
  Params p;
  p.set("k_o", 1.0);
  auto planner = reg.make_planner("pomcpow", m, p, 5);
  const ParticleBelief b = initial_belief(m, 200, 3);
  planner->plan(b, Budget{0.0, 100}, 100);
  EXPECT_EQ(planner->last_stats().episodes, 100);
}

// Tiger with a leaf value of 0 (it reads nothing): Tiger has no heuristic,
// and random-rollout leaves (opening doors at random, about -45 a step) swamp
// the differences the decisions turn on.
class TigerZeroLeaf final : public Model, public LeafHeuristic {
 public:
  explicit TigerZeroLeaf(int horizon) : tiger_(TigerConfig{horizon, 0.95}) {}
  std::string name() const override { return "tiger_zero_leaf"; }
  int state_dim() const override { return 1; }
  int obs_dim() const override { return 1; }
  int num_actions() const override { return 3; }
  std::string action_name(int a) const override { return tiger_.action_name(a); }
  double discount() const override { return 0.95; }
  int max_steps() const override { return tiger_.max_steps(); }
  void sample_initial_state(Rng& rng, std::span<double> s) const override {
    tiger_.sample_initial_state(rng, s);
  }
  StepResult step(std::span<const double> s, int a, Rng& rng, std::span<double> sn,
                  std::span<double> o) const override {
    return tiger_.step(s, a, rng, sn, o);
  }
  double obs_log_density(std::span<const double> sn, int a,
                         std::span<const double> o) const override {
    return tiger_.obs_log_density(sn, a, o);
  }
  bool is_terminal(std::span<const double>) const override { return false; }
  bool is_observation_informative(int a) const override { return a == Tiger::kListen; }
  double heuristic(std::span<const double>, int, int) const override { return 0.0; }

 private:
  Tiger tiger_;
};

ParticleBelief tiger_belief(int left, int right) {
  ParticleBelief b(1);
  const double l = Tiger::kTigerLeft, r = Tiger::kTigerRight;
  for (int i = 0; i < left; ++i) b.push_back({&l, 1});
  for (int i = 0; i < right; ++i) b.push_back({&r, 1});
  return b;
}

// The particles of B(h) after LISTEN from the uniform belief. Keeping the
// matched child in the repeat case (the paper, docs/solvers.md §POMCPOW.3) weights each
// particle by Z although its observation was already drawn from Z: the child
// of HEAR-LEFT holds TIGER-LEFT with weight 0.85^2 / (0.85^2 + 0.15^2) =
// 0.9698 instead of the posterior 0.85. Drawing from generated(ha) instead
// (POMCPOW.jl) gives the posterior.
TEST(Pomcpow, RepeatCaseWeightsOfInformativeDiscreteObservations) {
  TigerZeroLeaf m(10);
  const ParticleBelief b = tiger_belief(500, 500);
  for (bool resample : {false, true}) {
    PomcpowOptions o;
    o.c = 1e6;  // visit the actions evenly: LISTEN gets a third of the samples
    o.resample_repeat = resample;
    PomcpowPlanner planner(m, o, 21);
    planner.plan(b, Budget{0.0, 60000}, 1);
    ASSERT_EQ(planner.root_observation_children(Tiger::kListen), 2);
    for (int child = 0; child < 2; ++child) {
      // Which child heard left: the one whose particles are mostly TIGER-LEFT.
      const double left = planner.root_child_weight_fraction(
          Tiger::kListen, child, [](std::span<const double> s) { return s[0] == 0.0; });
      const double expected = resample ? 0.85 : 0.85 * 0.85 / (0.85 * 0.85 + 0.15 * 0.15);
      EXPECT_NEAR(std::max(left, 1 - left), expected, 0.01) << "resample " << resample;
    }
  }
}

// Wherever the exact oracle's best action wins by at least 5 (net count k of
// left-minus-right hearings, n steps left), POMCPOW picks it and ranks it first:
// it listens while unsure and opens the door away from the tiger once sure.
TEST(Pomcpow, TigerListensUntilConfidentThenOpensTheRightDoor) {
  TigerZeroLeaf m(10);
  tiger_oracle::Oracle oracle(0.95);
  PomcpowOptions o;
  o.c = 300.0;
  o.resample_repeat = true;
  int checked = 0, opens = 0;
  for (int k = -4; k <= 4; ++k)
    for (int steps = 1; steps <= 5; ++steps) {
      const auto q = oracle.q(k, steps);
      const int best = static_cast<int>(std::max_element(q.begin(), q.end()) - q.begin());
      double second = -1e300;
      for (int a = 0; a < 3; ++a)
        if (a != best) second = std::max(second, q[std::size_t(a)]);
      if (q[std::size_t(best)] - second < 5.0) continue;
      const int left = static_cast<int>(std::lround(1000 * tiger_oracle::Oracle::p_left(k)));
      PomcpowPlanner planner(m, o, 100 + std::uint64_t(k + 4) * 10 + std::uint64_t(steps));
      EXPECT_EQ(planner.plan(tiger_belief(left, 1000 - left), Budget{0.0, 20000}, steps), best)
          << "k " << k << " steps " << steps;
      const auto& qh = planner.last_stats().root_q;
      EXPECT_EQ(std::max_element(qh.begin(), qh.end()) - qh.begin(), best);
      ++checked;
      opens += best != Tiger::kListen;
    }
  EXPECT_GE(checked, 20);
  EXPECT_GE(opens, 6);
  // Whole runs: a door opens only after a net count of two, on the quiet side.
  SimOptions opt;
  opt.budget.episodes = 20000;
  opt.record_trace = true;
  double total = 0;
  const int runs = 10;
  for (std::uint64_t run = 0; run < runs; ++run) {
    PomcpowPlanner planner(m, o, RunSeeds::of(run).planner);
    const RunResult r = simulate_run(m, planner, opt, run);
    ASSERT_NE(r.terminal_reason, "error") << r.error;
    total += r.discounted_return;
    int k = 0;
    for (const auto& st : r.trace) {
      if (st.action == Tiger::kListen) {
        k += st.observation[0] == Tiger::kHearLeft ? 1 : -1;
        continue;
      }
      EXPECT_GE(std::abs(k), 2) << "run " << run << " step " << (&st - r.trace.data());
      EXPECT_EQ(st.action, k > 0 ? Tiger::kOpenRight : Tiger::kOpenLeft) << "run " << run;
      k = 0;
    }
  }
  std::printf("POMCPOW Tiger H=10: mean %.2f over %d runs (V*_10 = %.4f)\n", total / runs, runs,
              oracle.value(0, 10));
}

TEST(Pomcpow, BeatsTheBestOpenLoopPolicyOnLightDark1D) {
  LightDark1D m;
  const double open_loop = best_open_loop_light_dark(m, 100);
  EXPECT_NEAR(open_loop, 35.60, 0.01);  // +10 x9 to the clamp, -10 x6, declare
  SimOptions opt;
  opt.budget.episodes = 10000;
  opt.particles = 1000;
  // Measured: 53.05 +- 4.56 over these 40 runs (100 runs: 58.4 +- 3.0).
  const run_testing::RunSummary s =
      run_testing::run_seeded(m, opt, 40, [&](std::uint64_t planner_seed) {
        return std::make_unique<PomcpowPlanner>(m, light_dark_options(3.25), planner_seed);
      });
  std::printf("POMCPOW LightDark1D: %.2f +- %.2f over %d runs (open loop %.2f)\n", s.mean, s.ci95,
              s.runs, open_loop);
  EXPECT_GT(s.mean, open_loop + 10.0);
}

namespace {

// Tiger where opening a door ends the run, known only from step()'s flag:
// is_terminal says false for every state, as a host model without an
// is_terminal callback does. No heuristic: leaves are random rollouts.
class TigerEndsOnOpen final : public Model {
 public:
  std::string name() const override { return "tiger_ends_on_open"; }
  int state_dim() const override { return 1; }
  int obs_dim() const override { return 1; }
  int num_actions() const override { return 3; }
  std::string action_name(int a) const override { return std::to_string(a); }
  double discount() const override { return 0.95; }
  int max_steps() const override { return 10; }
  void sample_initial_state(Rng&, std::span<double> s) const override { s[0] = 0.0; }
  StepResult step(std::span<const double> s, int a, Rng& rng, std::span<double> sn,
                  std::span<double> o) const override {
    sn[0] = s[0];
    if (a == Tiger::kListen) {
      o[0] = rng.uniform() < 0.85 ? s[0] : 1.0 - s[0];
      return {-1.0, false};
    }
    o[0] = 0.0;
    const bool eaten = (a == Tiger::kOpenLeft) == (s[0] == Tiger::kTigerLeft);
    return {eaten ? -100.0 : 10.0, true};
  }
  double obs_log_density(std::span<const double> sn, int a,
                         std::span<const double> o) const override {
    if (a != Tiger::kListen) return 0.0;
    return std::log(o[0] == sn[0] ? 0.85 : 0.15);
  }
  bool is_terminal(std::span<const double>) const override { return false; }
  bool is_observation_informative(int a) const override { return a == Tiger::kListen; }
};

}  // namespace

// The value of a terminal action is its one reward: nothing is simulated past
// a state that step() called terminal, whatever is_terminal says.
TEST(Pomcpow, TerminalFlagOfStepEndsTheSimulationWithoutIsTerminal) {
  const TigerEndsOnOpen m;
  const double left = Tiger::kTigerLeft;
  ParticleBelief b(1);
  for (int i = 0; i < 20; ++i) b.push_back({&left, 1});
  const Registry reg;
  for (const char* solver : {"pomcpow", "pomcp", "abt", "labecop"}) {
    auto planner = reg.make_planner(solver, m, Params{}, 5);
    planner->plan(b, Budget{0.0, 3000}, 10);
    const PlanStats& stats = planner->last_stats();
    ASSERT_EQ(stats.root_q.size(), 3u) << solver;
    EXPECT_EQ(stats.root_q[Tiger::kOpenRight], 10.0) << solver;
    EXPECT_EQ(stats.root_q[Tiger::kOpenLeft], -100.0) << solver;
  }
}
