// What LABECOP's Bellman-max backup (docs/solvers.md §LABECOP.5) sees below a
// SCAN at every step of Passage runs, at two episode budgets: a study tool
// for docs/results.md §"Does LABECOP get worse with more episodes?".
//
//   passage_backup_probe RUNS OBS [E1=1000] [E2=4000] [max|mc] [min_ess=5] [fresh=0] [scan]
//
// Runs 0..RUNS-1 of seed 2 (the slow test's), lane_path_belief leaf, c = 1000,
// rejuvenation 10, replayed as the CLI plays them at E1. At every step, fresh
// planners at E1 and E2 search the run's belief; for each budget it prints the
// mean root Q̂ of every action, and, over OBS SCAN readings per step
// drawn from the root particles (the same readings at both budgets), the
// belief the trie extracts below SCAN: N+, its effective sample size
// ESS = (Σw)²/Σw², the ESS of the action the max picks, the backed-up max
// over actions and the weighted mean over all of them. The own sample is left
// out (its value is not known here); its weight share is printed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "labecop/agent.hpp"
#include "labecop/rng.hpp"
#include "labecop/simulator.hpp"
#include "labecop/solvers/labecop.hpp"
#include "passage/passage.hpp"

using namespace labecop;

namespace {

struct Sums {
  double n = 0, nplus = 0, ess = 0, ess_own = 0, own_share = 0, ess_argmax = 0, share_argmax = 0;
  double max = 0, mean = 0, max_qualified = 0;
  double twin = 0, root_twin = 0;  // Q̂_A(argmax_A) - Q̂_B(argmax_A), B an independent search
  double fresh_tree = 0, fresh_root = 0;  // in-tree max below SCAN, fresh search's root max
  int fresh_count = 0;
  double root_twin_scan = 0;  // root_twin at the steps where search A picks SCAN
  int scan_picked = 0;
  int count = 0, twin_count = 0;
};

double ess_of(const std::vector<double>& logw) {
  if (logw.empty()) return 0.0;
  const double m = *std::max_element(logw.begin(), logw.end());
  double s = 0.0, s2 = 0.0;
  for (double l : logw) {
    const double w = std::exp(l - m);
    s += w;
    s2 += w * w;
  }
  return s * s / s2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: passage_backup_probe RUNS OBS [E1] [E2] [max|mc] [min_ess]\n");
    return 2;
  }
  const int runs = std::atoi(argv[1]);
  const int num_obs = std::atoi(argv[2]);
  const long long budgets[2] = {argc > 3 ? std::atoll(argv[3]) : 1000,
                                argc > 4 ? std::atoll(argv[4]) : 4000};
  const bool mc = argc > 5 && std::string(argv[5]) == "mc";
  const double min_ess = argc > 6 ? std::atof(argv[6]) : 5.0;
  // Readings per step that also get a fresh search (same budget) on the root
  // belief re-weighted by the reading: the value the next real step would see.
  const int num_fresh = argc > 7 ? std::atoi(argv[7]) : 0;
  // "scan": only at the steps where the run (at E1) scans.
  const bool scan_steps_only = argc > 8 && std::string(argv[8]) == "scan";
  PassageConfig config;
  config.leaf = PassageLeaf::lane_path_belief;
  const Passage model(config);
  LabecopOptions options;
  options.c = 1000.0;
  options.bellman_max = !mc;
  const int num_actions = model.num_actions();
  const int scan = Passage::kScan;
  std::vector<double> root_q[2], root_w[2];
  Sums sums[2];
  for (auto& q : root_q) q.assign(static_cast<std::size_t>(num_actions), 0.0);
  for (auto& w : root_w) w.assign(static_cast<std::size_t>(num_actions), 0.0);
  std::vector<double> next(static_cast<std::size_t>(model.state_dim()));
  std::vector<double> obs(static_cast<std::size_t>(model.obs_dim()));
  std::vector<double> states;
  std::vector<double> states_scratch(static_cast<std::size_t>(model.obs_dim()));
  std::vector<int> actions;
  int steps = 0;
  for (int run = 0; run < runs; ++run) {
    const std::uint64_t run_seed = derive_seed(2, static_cast<std::uint64_t>(run));
    const RunSeeds seeds = RunSeeds::of(run_seed);
    // The run as simulate_run plays it at the first budget (the same seeds).
    LabecopPlanner actor(model, options, seeds.planner);
    Agent agent(model, actor, seeds.filter, model.max_steps(), kDefaultMaxProposalFactor, 10);
    agent.reset(1000);
    Rng world_rng(seeds.world);
    std::vector<double> world(static_cast<std::size_t>(model.state_dim()));
    model.sample_initial_state(world_rng, world);
    for (int t = 0; t < model.max_steps() && !model.is_terminal(world); ++t) {
      const ParticleBelief belief = agent.belief();
      const int action = agent.plan({0.0, budgets[0]}, model.max_steps() - t);
      for (int b = 0; b < 2; ++b) {
        LabecopPlanner planner(model, options, derive_seed(seeds.planner, 1000 + t));
        LabecopPlanner twin(model, options, derive_seed(seeds.planner, 5000 + t));
        planner.begin(belief, model.max_steps() - t);
        twin.begin(belief, model.max_steps() - t);
        for (long long e = 0; e < budgets[b]; ++e) planner.sample_episode();
        for (long long e = 0; e < budgets[b]; ++e) twin.sample_episode();
        int root_best = 0;
        for (int a = 1; a < num_actions; ++a)
          if (planner.root_q(a) > planner.root_q(root_best)) root_best = a;
        sums[b].root_twin += planner.root_q(root_best) - twin.root_q(root_best);
        if (root_best == scan) {
          sums[b].root_twin_scan += planner.root_q(root_best) - twin.root_q(root_best);
          ++sums[b].scan_picked;
        }
        for (int a = 0; a < num_actions; ++a) {
          root_q[b][static_cast<std::size_t>(a)] += planner.root_q(a);
          root_w[b][static_cast<std::size_t>(a)] += planner.root_weight(a);
        }
        Rng obs_rng(derive_seed(run_seed, 99 + t));  // the same readings at both budgets
        for (int k = 0; k < num_obs; ++k) {
          const auto i = static_cast<std::size_t>(obs_rng.below(belief.size()));
          model.step(belief.state(i), scan, obs_rng, next, obs);
          const double own_logw = model.obs_log_density(next, scan, obs);
          const int act[1] = {scan};
          const auto entries = planner.extract(act, obs);
          const BeliefStats st = planner.belief_stats(act, obs);
          const BeliefStats tw = twin.belief_stats(act, obs);
          std::vector<double> logw, logw_own;
          std::vector<std::vector<double>> per_action(static_cast<std::size_t>(num_actions));
          for (const auto& [ep, lw] : entries) {
            logw.push_back(lw);
            planner.stored_episode(ep, states, actions);
            if (actions.size() > 1) per_action[static_cast<std::size_t>(actions[1])].push_back(lw);
          }
          if (logw.empty()) continue;
          logw_own = logw;
          logw_own.push_back(own_logw);
          const double m = *std::max_element(logw_own.begin(), logw_own.end());
          double wall = 0.0;
          for (double l : logw) wall += std::exp(l - m);
          const double own = std::exp(own_logw - m);
          double wsum = 0.0, ssum = 0.0, best = -std::numeric_limits<double>::infinity();
          double best_q = best;
          int arg = -1;
          for (int a = 0; a < num_actions; ++a) {
            const auto ia = static_cast<std::size_t>(a);
            wsum += st.wsum[ia];
            ssum += st.ssum[ia];
            if (st.wsum[ia] <= 0.0) continue;
            const double q = st.ssum[ia] / st.wsum[ia];
            if (q > best) best = q, arg = a;
            if (ess_of(per_action[ia]) >= min_ess) best_q = std::max(best_q, q);
          }
          if (arg < 0) continue;
          const double mean = ssum / wsum;
          Sums& s = sums[b];
          const auto iarg = static_cast<std::size_t>(arg);
          if (tw.wsum[iarg] > 0.0) {
            s.twin += best - tw.ssum[iarg] / tw.wsum[iarg];
            ++s.twin_count;
          }
          s.n += static_cast<double>(entries.size());
          s.nplus += static_cast<double>(st.nplus);
          s.ess += ess_of(logw);
          s.ess_own += ess_of(logw_own);
          s.own_share += own / (own + wall);
          s.ess_argmax += ess_of(per_action[static_cast<std::size_t>(arg)]);
          s.share_argmax += st.wsum[static_cast<std::size_t>(arg)] / wsum;
          if (k < num_fresh && (!scan_steps_only || action == scan)) {
            ParticleBelief posterior(model.state_dim());
            for (std::size_t j = 0; j < belief.size(); ++j) {
              model.step(belief.state(j), scan, obs_rng, next, std::span<double>(states_scratch));
              posterior.push_back(next,
                                  belief.log_weight(j) + model.obs_log_density(next, scan, obs));
            }
            LabecopPlanner fresh(model, options, derive_seed(seeds.planner, 9000 + t * 64 + k));
            fresh.begin(posterior, model.max_steps() - t - 1);
            for (long long e = 0; e < budgets[b]; ++e) fresh.sample_episode();
            double root_max = -std::numeric_limits<double>::infinity();
            for (int a = 0; a < num_actions; ++a)
              if (fresh.root_weight(a) > 0.0) root_max = std::max(root_max, fresh.root_q(a));
            s.fresh_tree += best;
            s.fresh_root += root_max;
            ++s.fresh_count;
          }
          s.max += best;
          s.mean += mean;
          s.max_qualified += std::isfinite(best_q) ? best_q : mean;
          ++s.count;
        }
      }
      ++steps;
      const StepResult r = model.step(world, action, world_rng, next, obs);
      world = next;
      agent.update(action, obs, r.terminal);
    }
  }
  for (int b = 0; b < 2; ++b) {
    for (auto& q : root_q[b]) q /= steps;
    for (auto& w : root_w[b]) w /= steps;
  }
  std::printf("seed 2, runs 0..%d, %d steps, backup %s, %d SCAN readings per step\n", runs - 1,
              steps, mc ? "monte_carlo" : "bellman_max", num_obs);
  for (int b = 0; b < 2; ++b) {
    const Sums& s = sums[b];
    const double k = s.count;
    std::printf("%lld episodes: root Q", budgets[b]);
    for (double q : root_q[b]) std::printf(" %7.1f", q);
    std::printf("  weight");
    for (double w : root_w[b]) std::printf(" %6.0f", w);
    std::printf(
        "\n  below SCAN (%d beliefs): entries %.1f  N+ %.1f  ESS %.2f  ESS+own %.2f"
        "  own share %.3f\n",
        s.count, s.n / k, s.nplus / k, s.ess / k, s.ess_own / k, s.own_share / k);
    std::printf(
        "  argmax action: ESS %.2f, weight share %.3f;  max %.1f  mean %.1f  gap %.1f"
        "  max over ESS>=%.0f %.1f\n",
        s.ess_argmax / k, s.share_argmax / k, s.max / k, s.mean / k, (s.max - s.mean) / k, min_ess,
        s.max_qualified / k);
    std::printf(
        "  selection bias (an independent search's Q̂ of the argmax): below SCAN %.1f (%d),"
        " at the root %.1f\n",
        s.twin / s.twin_count, s.twin_count, s.root_twin / steps);
    if (s.scan_picked > 0)
      std::printf("  at the %d steps where the search picks SCAN, its root selection bias %.1f\n",
                  s.scan_picked, s.root_twin_scan / s.scan_picked);
    if (s.fresh_count > 0)
      std::printf(
          "  %d readings: in-tree max below SCAN %.1f, fresh search on the posterior %.1f,"
          " difference %.1f\n",
          s.fresh_count, s.fresh_tree / s.fresh_count, s.fresh_root / s.fresh_count,
          (s.fresh_tree - s.fresh_root) / s.fresh_count);
  }
  return 0;
}
