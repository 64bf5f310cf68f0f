// The cap on LABECOP's reuse store (docs/solvers.md §LABECOP.8, max_reused_episodes): over the
// cap the kept episodes are thinned by systematic resampling. Two planners with one seed hold the
// same store before update(), so the capped store is compared with the uncapped one episode by
// episode: the kept mass is exact, each unit keeps floor or ceil of its share of the points,
// W(b', a) is unbiased over seeds and Q̂ stays close; without a cap nothing changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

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

LabecopOptions cap_options(std::int64_t cap, bool merge) {
  LabecopOptions o;
  o.c = 20.0;
  o.reuse_episodes = true;
  o.min_reuse_ess = 0.0;
  o.max_reused_episodes = cap;
  o.merge_histories = merge;
  return o;
}

// The informative action the root tried most (many kept episodes).
int most_tried(const Model& m, const LabecopPlanner& p) {
  int best = -1;
  for (int a = 0; a < m.num_actions(); ++a)
    if (m.is_observation_informative(a) && (best < 0 || p.root_weight(a) > p.root_weight(best)))
      best = a;
  return best;
}

struct Episode {
  std::vector<double> states;
  std::vector<int> actions;
  double w0 = 0.0;
  bool operator==(const Episode& o) const { return states == o.states && actions == o.actions; }
};

std::vector<Episode> kept_episodes(LabecopPlanner& p) {
  const auto w0 = p.extract({}, {});
  std::vector<Episode> out(p.num_episodes());
  for (std::uint32_t e = 0; e < out.size(); ++e) p.stored_episode(e, out[e].states, out[e].actions);
  for (const auto& [e, lw] : w0) out[e].w0 = std::exp(lw);
  return out;
}

// Two planners, one seed, `fresh` episodes from b, then update() with and without `cap`.
struct Pair {
  LightDark1D m;
  LabecopPlanner capped, uncapped;
  int action = 0;
  Pair(std::int64_t cap, bool merge, std::uint64_t seed, std::int64_t fresh)
      : capped(m, cap_options(cap, merge), seed), uncapped(m, cap_options(0, merge), seed) {
    const ParticleBelief b = sample_belief(m, 60, seed + 100);
    const ParticleBelief b2 = sample_belief(m, 50, seed + 200);
    capped.plan(b, {0.0, fresh}, 60);
    uncapped.plan(b, {0.0, fresh}, 60);
    action = most_tried(m, uncapped);
    const std::vector<double> o{1.5};
    capped.update(action, o, b2);
    uncapped.update(action, o, b2);
  }
};

double total_w0(const std::vector<Episode>& eps) {
  double w = 0.0;
  for (const Episode& e : eps) w += e.w0;
  return w;
}

}  // namespace

// Without merging every unit is one episode: at most `cap` are kept, the kept mass is the
// uncapped one, and each episode keeps floor or ceil of cap · its share (systematic resampling):
// the exact outcome for any offset u.
TEST(LabecopReuseCap, SystematicResamplingToTheCapKeepsTheMass) {
  for (const std::int64_t cap : {7, 40, 150}) {
    Pair p(cap, false, 5, 600);
    ASSERT_TRUE(p.capped.check_invariants().empty()) << p.capped.check_invariants();
    const std::vector<Episode> all = kept_episodes(p.uncapped);
    const std::vector<Episode> kept = kept_episodes(p.capped);
    ASSERT_EQ(p.capped.reused_before_cap(), all.size());
    ASSERT_GT(all.size(), static_cast<std::size_t>(cap) + 20) << cap;  // it did thin
    EXPECT_LE(kept.size(), static_cast<std::size_t>(cap));
    EXPECT_EQ(p.capped.reused_episodes(), kept.size());
    EXPECT_EQ(p.capped.reuse_ess(), p.uncapped.reuse_ess());
    const double total = total_w0(all);
    EXPECT_NEAR(total_w0(kept), total, 1e-11 * total) << cap;
    // Kept episodes are a subsequence of the uncapped ones, each with m · W / cap.
    const double point = total / static_cast<double>(cap);
    std::size_t j = 0;
    double points = 0.0;
    for (const Episode& e : all) {
      double m = 0.0;
      if (j < kept.size() && kept[j] == e) m = kept[j++].w0 / point;
      EXPECT_NEAR(m, std::round(m), 1e-9) << cap;
      const double share = static_cast<double>(cap) * e.w0 / total;
      EXPECT_TRUE(std::round(m) == std::floor(share) || std::round(m) == std::floor(share) + 1)
          << cap << ": " << m << " points for a share of " << share;
      points += std::round(m);
    }
    EXPECT_EQ(j, kept.size()) << "the kept episodes are not in their old order";
    EXPECT_EQ(points, static_cast<double>(cap));
  }
}

// With merging a unit is a class of the new depth 2, n episodes with one history down to it;
// given m points it keeps min(m, n) of them, so the cap holds in episodes too; the mass is
// exact and the next plan builds on the thinned store.
TEST(LabecopReuseCap, MergedClassesAreThinnedToTheCap) {
  Pair p(30, true, 9, 800);
  ASSERT_TRUE(p.capped.check_invariants().empty()) << p.capped.check_invariants();
  const std::vector<Episode> all = kept_episodes(p.uncapped);
  const std::vector<Episode> kept = kept_episodes(p.capped);
  ASSERT_GT(all.size(), 100u);
  EXPECT_LE(kept.size(), 30u);
  EXPECT_EQ(p.capped.reused_before_cap(), all.size());
  EXPECT_NEAR(total_w0(kept), total_w0(all), 1e-11 * total_w0(all));
  // Every kept episode is one of the uncapped store's, with its history.
  std::size_t j = 0;
  for (const Episode& e : all)
    if (j < kept.size() && kept[j] == e) ++j;
  EXPECT_EQ(j, kept.size());
  // A unit's episodes share their first two states, first action and weight, so there are at
  // least as many units as such tuples (more when two root particles hold the same state).
  std::set<std::tuple<double, int, double, double>> units;
  for (const Episode& e : kept) {
    ASSERT_GE(e.states.size(), 2u);  // a kept episode goes on past the new root
    units.emplace(e.states[0], e.actions[0], e.states[1], e.w0);
  }
  EXPECT_LE(units.size(), 30u);
  const ParticleBelief b2 = sample_belief(p.m, 50, 9 + 200);
  p.capped.plan(b2, {0.0, 200}, 59);
  ASSERT_TRUE(p.capped.check_invariants().empty()) << p.capped.check_invariants();
  EXPECT_EQ(p.capped.last_stats().reused_episodes, static_cast<std::int64_t>(kept.size()));
  EXPECT_EQ(p.capped.num_episodes(), kept.size() + 200);
}

// W(b', a) and Σ w·V at the root are unbiased: per action, over 120 seeds, the mean
// capped-minus-uncapped difference (a share of W(b'), and of W(b') times the value range) is
// within 4 standard errors of 0, and each seed's is within a few %; Q̂(b', a) of the most
// weighted action stays close.
TEST(LabecopReuseCap, RootStatisticsStayCloseToTheUncappedOnes) {
  constexpr int kActions = 5, kSeeds = 120;
  constexpr double kRange = 140.0;  // LightDark1D's returns span about -40..100
  for (const bool merge : {false, true}) {
    double sum[2][kActions] = {}, sum2[2][kActions] = {}, worst_q = 0.0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      Pair p(60, merge, static_cast<std::uint64_t>(seed), 400);
      ASSERT_GT(p.capped.reused_before_cap(), 60u);
      double total = 0.0;
      for (int a = 0; a < kActions; ++a) total += p.uncapped.root_weight(a);
      int heaviest = 0;
      for (int a = 0; a < kActions; ++a) {
        const auto ssum = [a](const LabecopPlanner& x) {
          return x.root_weight(a) > 0.0 ? x.root_q(a) * x.root_weight(a) : 0.0;
        };
        const double d[2] = {(p.capped.root_weight(a) - p.uncapped.root_weight(a)) / total,
                             (ssum(p.capped) - ssum(p.uncapped)) / (total * kRange)};
        for (int k = 0; k < 2; ++k) {
          sum[k][a] += d[k];
          sum2[k][a] += d[k] * d[k];
        }
        if (p.uncapped.root_weight(a) > p.uncapped.root_weight(heaviest)) heaviest = a;
      }
      worst_q =
          std::max(worst_q, std::abs(p.capped.root_q(heaviest) - p.uncapped.root_q(heaviest)));
    }
    int tested = 0;
    for (int k = 0; k < 2; ++k)
      for (int a = 0; a < kActions; ++a) {
        const double mean = sum[k][a] / kSeeds, rms = std::sqrt(sum2[k][a] / kSeeds);
        const double se = std::sqrt((sum2[k][a] / kSeeds - mean * mean) / kSeeds);
        const std::string what = (k == 0 ? "W(b', " : "Σ w·V(b', ") + std::to_string(a) + ")";
        EXPECT_LT(rms, 0.03) << merge << " " << what;  // 0.004-0.008 at this commit
        if (se == 0.0) continue;                       // an action the kept episodes never took
        ++tested;
        EXPECT_LT(std::abs(mean), 4.0 * se) << merge << " " << what << ": " << mean << " ± " << se;
      }
    EXPECT_GE(tested, 6) << merge;
    EXPECT_LT(worst_q, 5.0) << merge;
  }
}

// Off (0) or above the kept count, the store is the uncapped one bit for bit, over whole runs;
// the default cap (the fresh episodes of the last plan) thins when the store outgrows it.
TEST(LabecopReuseCap, OffOrLargeCapChangesNothing) {
  LightDark1D m;
  SimOptions sim;
  sim.budget = {0.0, 300};
  sim.particles = 200;
  sim.max_steps = 12;
  sim.record_trace = true;
  RunResult r[3];
  const std::int64_t caps[] = {0, 1000000, LabecopOptions::kCapFreshEpisodes};
  for (int i = 0; i < 3; ++i) {
    LabecopOptions o = cap_options(caps[i], true);
    o.min_reuse_ess = 5.0;
    LabecopPlanner p(m, o, 3);
    r[i] = simulate_run(m, p, sim, 17);
  }
  ASSERT_EQ(r[0].trace.size(), r[1].trace.size());
  EXPECT_EQ(r[0].discounted_return, r[1].discounted_return);
  std::int64_t reused = 0;
  for (std::size_t t = 0; t < r[0].trace.size(); ++t) {
    EXPECT_EQ(r[0].trace[t].action, r[1].trace[t].action) << t;
    EXPECT_EQ(r[0].trace[t].plan.reused_episodes, r[1].trace[t].plan.reused_episodes) << t;
    EXPECT_EQ(r[0].trace[t].plan.root_q, r[1].trace[t].plan.root_q) << t;
    reused += r[0].trace[t].plan.reused_episodes;
  }
  EXPECT_GT(reused, 0);
  // With the default cap no step starts from more kept episodes than the last plan's 300.
  for (const auto& step : r[2].trace) EXPECT_LE(step.plan.reused_episodes, 300);
}

// In real runs the uncapped store outgrows a step's budget (the executed action gets most
// episodes, and kept ones are kept again); the default cap, the last plan's fresh episodes,
// holds step after step, and the thinned store keeps its invariants, with and without merging.
TEST(LabecopReuseCap, DefaultCapHoldsStepAfterStep) {
  LightDark1D m;
  SimOptions sim;
  sim.budget = {0.0, 1000};
  sim.particles = 500;
  sim.max_steps = 20;
  sim.record_trace = true;
  for (const bool merge : {false, true}) {
    std::int64_t most[2] = {0, 0};
    for (const std::int64_t cap : {std::int64_t{0}, LabecopOptions::kCapFreshEpisodes}) {
      LabecopOptions o = cap_options(cap, merge);
      o.min_reuse_ess = 5.0;
      LabecopPlanner p(m, o, 3);
      const RunResult r = simulate_run(m, p, sim, 17);
      ASSERT_TRUE(p.check_invariants().empty()) << p.check_invariants();
      for (const auto& step : r.trace)
        most[cap != 0] = std::max(most[cap != 0], step.plan.reused_episodes);
    }
    EXPECT_GT(most[0], 1500) << merge;  // uncapped
    EXPECT_LT(most[1], most[0]) << merge;
    EXPECT_LE(most[1], 1000) << merge;
  }
}

TEST(LabecopReuseCap, SameSeedSameRunsOnOneAndTwoThreads) {
  run_testing::expect_same_runs_on_one_and_two_threads(R"(
[model]
scenario = "light_dark_1d"

[[solver]]
name = "labecop"
label = "merged"
c = 20
reuse_episodes = true
min_reuse_ess = 2
max_reused_episodes = 25

[[solver]]
name = "labecop"
label = "unmerged"
c = 20
reuse_episodes = true
min_reuse_ess = 2
max_reused_episodes = 25
merge_histories = false

[planning]
time_s = 0
episodes = 150
particles = 100

[experiment]
runs = 3
seed = 4
max_steps = 8
)",
                                                       6);
}

TEST(LabecopReuseCap, BadCapsAreRefusedNamingTheKey) {
  const SolverInfo* info = nullptr;
  for (const SolverInfo& s : builtin_solvers())
    if (s.name == "labecop") info = &s;
  ASSERT_NE(info, nullptr);
  const Params defaults = Params().resolved(info->params, "labecop");
  EXPECT_EQ(defaults.integer("max_reused_episodes"), -1);
  for (const ParamValue& bad : {ParamValue(std::int64_t{-2}), ParamValue(2.5), ParamValue(true)}) {
    Params p;
    p.set("max_reused_episodes", bad);
    try {
      (void)p.resolved(info->params, "labecop");
      ADD_FAILURE() << "accepted a bad max_reused_episodes";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("max_reused_episodes"), std::string::npos) << e.what();
    }
  }
}
