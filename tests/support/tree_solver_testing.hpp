// Tiny models and helpers shared by the tree solvers' tests (POMCP, ABT,
// DESPOT) and the solver runs on Passage.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "labecop/belief.hpp"
#include "labecop/planner.hpp"
#include "labecop/registry.hpp"
#include "labecop/simulator.hpp"
#include "run_summary.hpp"

namespace tree_testing {

using namespace labecop;

inline std::unique_ptr<Planner> make_planner(const std::string& name, const Model& model,
                                             const Params& params, std::uint64_t seed) {
  for (const auto& info : builtin_solvers())
    if (info.name == name) return info.create(model, params.resolved(info.params, name), seed);
  throw std::runtime_error("no solver " + name);
}

inline Params with_c(double c) {
  Params p;
  p.set("c", c);
  return p;
}

// Common parts of the toy models: 1-D state and observation, the observation
// is never informative (one branch per action), never terminal unless said.
class ToyModel : public Model {
 public:
  int state_dim() const override { return 1; }
  int obs_dim() const override { return 1; }
  std::string action_name(int a) const override { return std::to_string(a); }
  int max_steps() const override { return 100; }
  void sample_initial_state(Rng&, std::span<double> s) const override { s[0] = 0.0; }
  double obs_log_density(std::span<const double>, int, std::span<const double>) const override {
    return 0.0;
  }
  bool is_terminal(std::span<const double> s) const override { return s[0] >= 9.0; }
  bool is_observation_informative(int) const override { return false; }
};

// A bandit: reward rewards[a], the state never changes.
class Bandit final : public ToyModel, public LeafHeuristic {
 public:
  explicit Bandit(std::vector<double> rewards) : rewards_(std::move(rewards)) {}
  std::string name() const override { return "bandit"; }
  int num_actions() const override { return static_cast<int>(rewards_.size()); }
  double discount() const override { return 0.9; }
  StepResult step(std::span<const double> s, int a, Rng&, std::span<double> sn,
                  std::span<double> o) const override {
    sn[0] = s[0];
    o[0] = 0.0;
    return {rewards_[static_cast<std::size_t>(a)], false};
  }
  double heuristic(std::span<const double>, int, int) const override { return 0.0; }

 private:
  std::vector<double> rewards_;
};

// One action, reward 1 per step, a constant heuristic 5, discount 0.5.
class Chain final : public ToyModel, public LeafHeuristic {
 public:
  std::string name() const override { return "chain"; }
  int num_actions() const override { return 1; }
  double discount() const override { return 0.5; }
  StepResult step(std::span<const double> s, int, Rng&, std::span<double> sn,
                  std::span<double> o) const override {
    sn[0] = s[0] == 0.0 ? 1.0 : 0.0;  // alternate, so states never become terminal
    o[0] = 0.0;
    return {1.0, false};
  }
  double heuristic(std::span<const double>, int, int) const override { return 5.0; }
};

// Two stages, discount 0.5, heuristic 0. At t = 0: action 0 goes on (reward 0),
// action 1 ends the episode with -10. At t = 1: action 0 earns 1, action 1
// earns 0, and the episode ends.
class TwoStage final : public ToyModel, public LeafHeuristic {
 public:
  std::string name() const override { return "two_stage"; }
  int num_actions() const override { return 2; }
  double discount() const override { return 0.5; }
  StepResult step(std::span<const double> s, int a, Rng&, std::span<double> sn,
                  std::span<double> o) const override {
    o[0] = 0.0;
    if (s[0] == 0.0) {
      sn[0] = a == 0 ? 1.0 : 9.0;
      return {a == 0 ? 0.0 : -10.0, a != 0};
    }
    sn[0] = 9.0;
    return {a == 0 ? 1.0 : 0.0, true};
  }
  double heuristic(std::span<const double>, int, int) const override { return 0.0; }
};

inline ParticleBelief point_belief(double s, std::size_t n = 10) {
  ParticleBelief b(1);
  for (std::size_t i = 0; i < n; ++i) b.push_back(std::span<const double>(&s, 1));
  return b;
}

// The root statistics of one 10-episode search of TwoStage from its start.
inline PlanStats plan_two_stage(const std::string& solver, const Params& params,
                                std::uint64_t seed) {
  TwoStage m;
  auto planner = make_planner(solver, m, params, seed);
  planner->plan(point_belief(0.0), {0.0, 10}, 10);
  return planner->last_stats();
}

// Visit counts of UCB1 with +inf for unvisited actions on a deterministic
// bandit (each action once, then argmax r + c sqrt(ln N / n)).
inline std::vector<double> ucb1_reference_counts(const std::vector<double>& rewards, double c,
                                                 int episodes) {
  const std::size_t k = rewards.size();
  std::vector<double> n(k, 0.0);
  for (int t = 0; t < episodes; ++t) {
    std::size_t best = 0;
    double best_score = -1e300;
    for (std::size_t a = 0; a < k; ++a) {
      const double score =
          n[a] == 0 ? 1e300 : rewards[a] + c * std::sqrt(std::log(static_cast<double>(t)) / n[a]);
      if (score > best_score) {
        best_score = score;
        best = a;
      }
    }
    n[best] += 1;
  }
  return n;
}

// The best open-loop value of LightDark1D (docs/scenarios.md §LightDark.1) from b0 = U{-30..30}:
// any fixed move sequence maps s0 to clamp(s0 + c, L, U) for some (c, L, U)
// (clamped shifts compose that way), so a breadth-first search over those
// triples covers every move sequence. Declaring after T moves is worth
// -(1-g^T)/(1-g) + g^T (200 P - 100), P = Pr(position 0); never declaring is
// worth -(1-g^100)/(1-g). The search stops once even P = 1 could not beat the
// best value found (the bound falls with T).
inline double light_dark_best_open_loop(double g = 0.95) {
  using Triple = std::tuple<int, int, int>;
  auto canonical = [](int c, int lo, int hi) {
    // Only the values at s0 + c, s0 in [-30, 30], matter.
    const int nlo = std::max(lo, c - 30), nhi = std::min(hi, c + 30);
    if (nlo >= nhi) {
      const int v = std::clamp(c, lo, hi);  // a constant map
      return Triple{0, v, v};
    }
    return Triple{c, nlo, nhi};
  };
  auto p_zero = [](const Triple& t) {
    const auto [c, lo, hi] = t;
    int hits = 0;
    for (int s0 = -30; s0 <= 30; ++s0) hits += std::clamp(s0 + c, lo, hi) == 0;
    return hits / 61.0;
  };
  std::set<Triple> level{canonical(0, -60, 60)};
  double best = -(1.0 - std::pow(g, 100)) / (1.0 - g);
  const int moves[4] = {-10, -1, 1, 10};
  for (int t = 0; t < 100; ++t) {
    const double gt = std::pow(g, t);
    if (-(1.0 - gt) / (1.0 - g) + gt * 100.0 <= best) break;
    double p = 0.0;
    for (const auto& tr : level) p = std::max(p, p_zero(tr));
    best = std::max(best, -(1.0 - gt) / (1.0 - g) + gt * (200.0 * p - 100.0));
    std::set<Triple> next;
    for (const auto& [c, lo, hi] : level)
      for (int a : moves)
        next.insert(canonical(c + a, std::clamp(lo + a, -60, 60), std::clamp(hi + a, -60, 60)));
    level.swap(next);
  }
  return best;
}

using run_testing::RunSummary;
using run_testing::summarise;

// Runs 0 .. runs - 1 as `labecop-cli run` plays them at experiment seed 1 (run i seeded from
// derive_seed(1, i)), `episodes` per step; a run that ends in error fails the test. `exits`
// counts the runs that reached a terminal state.
struct SeededRuns {
  RunSummary summary;
  int exits = 0;
};
inline SeededRuns run_cli_seeds(const Registry& registry, const Model& model,
                                const std::string& solver, const Params& params, int runs,
                                std::int64_t episodes) {
  std::vector<double> returns;
  double steps = 0;
  SeededRuns out;
  for (int i = 0; i < runs; ++i) {
    const std::uint64_t run_seed = derive_seed(1, std::uint64_t(i));
    auto planner = registry.make_planner(solver, model, params, RunSeeds::of(run_seed).planner);
    SimOptions o;
    o.budget.episodes = episodes;
    const RunResult r = simulate_run(model, *planner, o, run_seed);
    EXPECT_NE(r.terminal_reason, "error") << r.error;
    returns.push_back(r.discounted_return);
    steps += r.steps;
    out.exits += r.terminal_reason == "terminal";
  }
  out.summary = summarise(returns, steps);
  return out;
}

// Same actions and statistics, bit for bit (NaN equals NaN).
inline void expect_identical_runs(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.trace.size(), b.trace.size());
  EXPECT_EQ(a.discounted_return, b.discounted_return);
  for (std::size_t t = 0; t < a.trace.size(); ++t) {
    const PlanStats &x = a.trace[t].plan, &y = b.trace[t].plan;
    EXPECT_EQ(a.trace[t].action, b.trace[t].action) << "step " << t;
    EXPECT_EQ(x.episodes, y.episodes);
    EXPECT_EQ(x.max_depth_reached, y.max_depth_reached);
    EXPECT_EQ(x.fallback_action, y.fallback_action);
    ASSERT_EQ(x.root_q.size(), y.root_q.size());
    for (std::size_t i = 0; i < x.root_q.size(); ++i) {
      EXPECT_TRUE(x.root_q[i] == y.root_q[i] ||
                  (std::isnan(x.root_q[i]) && std::isnan(y.root_q[i])));
      EXPECT_EQ(x.root_weight[i], y.root_weight[i]);
    }
  }
}

}  // namespace tree_testing
